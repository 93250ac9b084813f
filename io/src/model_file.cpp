// Trained-model files (model_file.hpp). The header is plain text, one
// "key value" per line, so `head model.agvsim` tells what a file is for:
//
//   agvsim-model 2
//   policy qlearning
//   layout_fingerprint 9f0c...  (16 hex digits)
//   agents 30
//   payload_bytes 12345
//   payload_xxh64 5e1f...       (16 hex digits; version 2 only)
//   <payload bytes, exactly payload_bytes of them>
//
// The fingerprint is FNV-1a 64 (Fowler, Noll, Vo) over the layout's content;
// the payload digest is XXH64 (model_digest.cpp).
#include "agvsim/io/model_file.hpp"

#include "agvsim/io/atomic_file.hpp"
#include "agvsim/io/input_error.hpp"
#include "agvsim/io/text_file.hpp"

#include <fmt/format.h>

#include <bit>
#include <charconv>
#include <string_view>

namespace agvsim {
namespace {

constexpr std::string_view kMagic = "agvsim-model";

class Fnv1a64 {
 public:
  void bytes(const void* data, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) {
      hash_ ^= p[i];
      hash_ *= kPrime;
    }
  }
  void u64(std::uint64_t value) {
    // Little-endian byte order whatever the machine's, so fingerprints travel.
    unsigned char b[8];
    for (int i = 0; i < 8; ++i) b[i] = static_cast<unsigned char>(value >> (8 * i));
    bytes(b, sizeof b);
  }
  void real(double value) { u64(std::bit_cast<std::uint64_t>(value == 0.0 ? 0.0 : value)); }
  void text(std::string_view s) {
    u64(s.size());
    bytes(s.data(), s.size());
  }
  std::uint64_t value() const { return hash_; }

 private:
  static constexpr std::uint64_t kOffsetBasis = 14695981039346656037ULL;
  static constexpr std::uint64_t kPrime = 1099511628211ULL;
  std::uint64_t hash_ = kOffsetBasis;
};

[[noreturn]] void fail(const std::string& path, const std::string& message) {
  throw InputError(path, 0, message);
}

// Splits off the next '\n'-terminated line of `text` starting at `pos`.
std::string_view next_line(std::string_view text, std::size_t& pos, std::size_t& line_number) {
  const std::size_t end = text.find('\n', pos);
  if (end == std::string_view::npos) {
    pos = text.size();
    return {};
  }
  std::string_view line = text.substr(pos, end - pos);
  pos = end + 1;
  ++line_number;
  return line;
}

template <class T>
bool parse_number(std::string_view s, T& value, int base = 10) {
  const auto* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, value, base);
  return ec == std::errc{} && ptr == end && !s.empty();
}

// Reads "key value" and returns value; InputError naming the line otherwise.
std::string_view field(const std::string& path, std::string_view text, std::size_t& pos,
                       std::size_t& line_number, std::string_view key) {
  const std::string_view line = next_line(text, pos, line_number);
  if (line.size() <= key.size() || line.substr(0, key.size()) != key || line[key.size()] != ' ') {
    throw InputError(path, line_number + (line.empty() && pos == text.size() ? 1 : 0),
                     fmt::format("expected '{} <value>' in the model header", key));
  }
  return line.substr(key.size() + 1);
}

}  // namespace

std::uint64_t layout_fingerprint(const Layout& layout) {
  Fnv1a64 h;
  h.u64(layout.node_count());
  for (const Node& node : layout.nodes()) {
    h.text(node.id);
    h.u64(static_cast<std::uint64_t>(node.kind));
    h.real(node.position.x_m);
    h.real(node.position.y_m);
  }
  h.u64(layout.aisle_count());
  for (const Aisle& aisle : layout.aisles()) {
    h.u64(aisle.from);
    h.u64(aisle.to);
    h.real(aisle.length_m);
    h.u64(static_cast<std::uint64_t>(aisle.direction));
    h.real(aisle.max_speed_mps);
    h.u64(static_cast<std::uint64_t>(aisle.lanes));
  }
  return h.value();
}

void write_model_file(const std::string& path, const ModelHeader& header, const std::string& payload) {
  std::string text =
      fmt::format("{} {}\npolicy {}\nlayout_fingerprint {:016x}\nagents {}\npayload_bytes {}\npayload_xxh64 {:016x}\n",
                  kMagic, kModelFormatVersion, header.policy, header.layout_fingerprint, header.agents,
                  payload.size(), model_payload_digest(payload));
  text += payload;
  try {
    write_file_atomically(path, text);
  } catch (const OutputFileError& error) {
    fail(path, fmt::format("cannot write the model: {}", error.reason()));
  }
}

ModelFile read_model_file(const std::string& path) {
  std::string text = read_text_file(path, kMaxModelFileBytes);
  std::size_t pos = 0, line_number = 0;

  const std::string_view first = next_line(text, pos, line_number);
  const auto space = first.find(' ');
  if (space == std::string_view::npos || first.substr(0, space) != kMagic) {
    fail(path, fmt::format("not an agvsim model file (it does not start with '{}')", kMagic));
  }
  ModelFile model;
  if (!parse_number(first.substr(space + 1), model.header.format_version) ||
      model.header.format_version < kOldestModelFormatVersion) {
    throw InputError(path, 1, fmt::format("bad model format version '{}'", first.substr(space + 1)));
  }
  if (model.header.format_version > kModelFormatVersion) {
    throw InputError(path, 1,
                     fmt::format("model format version {} is newer than this agvsim reads (version {}); "
                                 "use a newer agvsim",
                                 model.header.format_version, kModelFormatVersion));
  }
  model.header.policy = std::string(field(path, text, pos, line_number, "policy"));
  if (!parse_number(field(path, text, pos, line_number, "layout_fingerprint"),
                    model.header.layout_fingerprint, 16)) {
    throw InputError(path, line_number, "layout_fingerprint is not a hexadecimal number");
  }
  if (!parse_number(field(path, text, pos, line_number, "agents"), model.header.agents)) {
    throw InputError(path, line_number, "agents is not a count");
  }
  if (model.header.agents > kMaxModelAgents) {
    throw InputError(path, line_number, fmt::format("agents {} is more than the limit of {}", model.header.agents,
                                                    kMaxModelAgents));
  }
  std::size_t payload_bytes = 0;
  if (!parse_number(field(path, text, pos, line_number, "payload_bytes"), payload_bytes)) {
    throw InputError(path, line_number, "payload_bytes is not a count");
  }
  std::uint64_t digest = 0;
  const bool has_digest = model.header.format_version >= 2;
  if (has_digest && !parse_number(field(path, text, pos, line_number, "payload_xxh64"), digest, 16)) {
    throw InputError(path, line_number, "payload_xxh64 is not a hexadecimal number");
  }
  if (text.size() - pos != payload_bytes) {
    fail(path, fmt::format("the header announces {} payload bytes but the file holds {}; "
                           "the file is truncated or was edited",
                           payload_bytes, text.size() - pos));
  }
  if (has_digest) {
    if (const std::uint64_t here = model_payload_digest(std::string_view(text).substr(pos)); here != digest) {
      fail(path, fmt::format("the payload's digest is {:016x}, the header says {:016x}: the payload was "
                             "damaged or edited after it was saved",
                             here, digest));
    }
  }
  // The payload is most of the file (tens of MB for a MADDPG fleet): moved, not copied.
  text.erase(0, pos);
  model.payload = std::move(text);
  return model;
}

void check_model_fits(const ModelFile& model, const std::string& path, const std::string& policy,
                      const Layout& layout, std::size_t agents) {
  const ModelHeader& h = model.header;
  if (h.policy != policy) {
    fail(path, fmt::format("the model was trained by policy '{}', not '{}'", h.policy, policy));
  }
  // A portable model (egocentric observations, parameters shared by the
  // fleet) names no layout and no fleet size: 0 in both fields.
  if (const std::uint64_t here = layout_fingerprint(layout); h.layout_fingerprint != 0 && h.layout_fingerprint != here) {
    fail(path, fmt::format("the model was trained on another layout (fingerprint {:016x}, this layout has "
                           "{:016x})",
                           h.layout_fingerprint, here));
  }
  if (h.agents != 0 && h.agents != agents) {
    fail(path, fmt::format("the model was trained for {} AGVs, this scenario has {}", h.agents, agents));
  }
}

}  // namespace agvsim
