// The MovingAI .map reader (load_movingai_map).
#include "agvsim/io/layout_io.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace agvsim;
  const auto file = fuzz::write_file(fuzz::scratch_folder() / "grid.map", fuzz::bytes_of(data, size));
  fuzz::expect_input_error_at_most([&] { load_movingai_map(file); });
  return 0;
}
