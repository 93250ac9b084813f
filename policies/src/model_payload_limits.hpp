// Limits the learners' payload readers check every count against before they
// allocate anything for it (docs/hardening.md): a count from a model file is
// bounded by a documented limit and by the bytes left in the payload, since
// every item it announces takes at least a few bytes of text. Without this a
// 10 KB file claiming 10^8 agents allocated 5.4 GB before it failed.
#pragma once

#include <cstddef>
#include <istream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace agvsim::model_payload {

// The same agent limit as kMaxModelAgents of io/model_file.hpp, whose header
// field it bounds (policies do not depend on io, hence the copy).
inline constexpr std::size_t kMaxAgents = 10000;
// An MLP of a model: layers (input and output included) and units per layer.
inline constexpr std::size_t kMaxLayers = 64;
inline constexpr std::size_t kMaxLayerWidth = std::size_t{1} << 20;
// The shortest text of one number with its separator ("0 ").
inline constexpr std::size_t kMinBytesPerNumber = 2;

// Bytes from the stream's position to its end (the payload is a string
// stream or a file); the position is left where it was.
inline std::size_t bytes_left(std::istream& in) {
  const auto here = in.tellg();
  if (here < 0) return 0;
  in.seekg(0, std::ios::end);
  const auto end = in.tellg();
  in.seekg(here);
  return end > here ? static_cast<std::size_t>(end - here) : 0;
}

// Throws std::runtime_error unless `count` items of at least
// `min_bytes_each` bytes of text fit in the rest of the stream and
// `count` <= `limit`.
inline void check_count(std::istream& in, std::size_t count, std::size_t limit, std::size_t min_bytes_each,
                        std::string_view what) {
  if (count > limit) {
    throw std::runtime_error(std::string(what) + " " + std::to_string(count) + " is more than the limit of " +
                             std::to_string(limit));
  }
  const std::size_t left = bytes_left(in);
  if (min_bytes_each != 0 && count > left / min_bytes_each) {
    throw std::runtime_error(std::string(what) + " " + std::to_string(count) + " cannot fit in the " +
                             std::to_string(left) + " bytes left of the payload (each needs at least " +
                             std::to_string(min_bytes_each) + ")");
  }
}

}  // namespace agvsim::model_payload
