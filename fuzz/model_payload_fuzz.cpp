// The learners' payload readers behind a valid header: the first byte picks
// the policy (qlearning, maddpg, eps-maddpg), the rest is the payload of a
// model for the tests' two-AGV layout. With fuzz/run.sh's -rss_limit_mb=512,
// a count used for allocation before it is checked (issue 18: a 10 KB file
// took 5.4 GB) is an out-of-memory finding. write_model_file gives the
// payload its digest, so binary payloads (format version 2) reach their
// block reader (seeds: fuzz/corpus/model_payload/*_v2, from
// fuzz/make_model_seeds.py).
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/model_file.hpp"
#include "agvsim/runner/model_files.hpp"
#include "fuzz_support.hpp"

#include <array>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace agvsim;
  static const Layout layout = load_layout_folder(AGVSIM_SOURCE_DIR "/tests/data/train/tiny");
  if (size == 0) return 0;
  constexpr std::array<const char*, 3> kPolicies{"qlearning", "maddpg", "eps-maddpg"};
  const std::string policy = kPolicies[data[0] % kPolicies.size()];
  ModelHeader header;
  header.policy = policy;
  header.layout_fingerprint = layout_fingerprint(layout);
  header.agents = 2;
  const std::string file = (fuzz::scratch_folder() / "payload.model").string();
  write_model_file(file, header, std::string(fuzz::bytes_of(data + 1, size - 1)));
  fuzz::expect_input_error_at_most([&] { (void)load_learner(file, policy, layout, 2, 1); });
  return 0;
}
