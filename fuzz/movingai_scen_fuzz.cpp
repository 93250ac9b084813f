// The MovingAI .scen reader (load_movingai_scen) on tests/data/io/tiny.map.
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/task_io.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace agvsim;
  // Read once: the layout is only read by every input, never changed.
  static const Layout layout = load_movingai_map(AGVSIM_SOURCE_DIR "/tests/data/io/tiny.map");
  const auto file = fuzz::write_file(fuzz::scratch_folder() / "grid.scen", fuzz::bytes_of(data, size));
  fuzz::expect_input_error_at_most([&] { load_movingai_scen(file, layout); });
  return 0;
}
