// The sweep file reader (read_sweep_file, docs/sweeps.md): columns, quoting,
// params, seeds and episodes; the paths it names are not opened here.
#include "agvsim/io/sweep_file.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace agvsim;
  const auto file = fuzz::write_file(fuzz::scratch_folder() / "sweep.csv", fuzz::bytes_of(data, size));
  fuzz::expect_input_error_at_most([&] { (void)read_sweep_file(file); });
  return 0;
}
