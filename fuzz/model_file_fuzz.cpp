// The model-file reader (header and payload) as `agvsim simulate --model`
// uses it: read_model_file, then load_learner for the header's policy on the
// tests' two-AGV layout. A header for another layout stops at the
// fingerprint; model_payload_fuzz.cpp reaches the payload readers directly.
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/model_file.hpp"
#include "agvsim/runner/model_files.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace agvsim;
  static const Layout layout = load_layout_folder(AGVSIM_SOURCE_DIR "/tests/data/train/tiny");
  const auto file = fuzz::write_file(fuzz::scratch_folder() / "fuzz.model", fuzz::bytes_of(data, size));
  fuzz::expect_input_error_at_most([&] {
    const ModelFile model = read_model_file(file);
    const std::string& policy = model.header.policy;
    if (policy != "qlearning" && policy != "maddpg" && policy != "eps-maddpg") return;
    (void)load_learner(file, policy, layout, model.header.agents, 1);
  });
  return 0;
}
