// The model-file reader (header and payload) as `agvsim simulate --model`
// uses it: read_model_file, then load_learner for the header's policy on the
// tests' two-AGV layout. A header for another layout stops at the
// fingerprint; model_payload_fuzz.cpp reaches the payload readers directly.
// A mutated payload almost never matches its digest, so a version 2 header's
// payload_xxh64 is set to the payload's own before reading: the binary
// blocks behind it are fuzzed, not only the digest check (which
// tests/model_file_test.cpp covers).
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/model_file.hpp"
#include "agvsim/runner/model_files.hpp"
#include "fuzz_support.hpp"

#include <fmt/format.h>

#include <string>

namespace {

std::string with_matching_digest(std::string bytes) {
  constexpr std::string_view kField = "\npayload_xxh64 ";
  const std::size_t field = bytes.find(kField);
  if (field == std::string::npos) return bytes;
  const std::size_t value = field + kField.size();
  const std::size_t line_end = bytes.find('\n', value);
  if (line_end == std::string::npos) return bytes;
  const std::string digest =
      fmt::format("{:016x}", agvsim::model_payload_digest(std::string_view(bytes).substr(line_end + 1)));
  return bytes.replace(value, line_end - value, digest);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace agvsim;
  static const Layout layout = load_layout_folder(AGVSIM_SOURCE_DIR "/tests/data/train/tiny");
  const auto file = fuzz::write_file(fuzz::scratch_folder() / "fuzz.model",
                                     with_matching_digest(std::string(fuzz::bytes_of(data, size))));
  fuzz::expect_input_error_at_most([&] {
    const ModelFile model = read_model_file(file);
    const std::string& policy = model.header.policy;
    if (policy != "qlearning" && policy != "maddpg" && policy != "eps-maddpg") return;
    (void)load_learner(file, policy, layout, model.header.agents, 1);
  });
  return 0;
}
