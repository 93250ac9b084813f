// The stock.csv reader (load_rack_stock) on the paper's warehouse.
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/stock_io.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace agvsim;
  // Read once: the layout is only read by every input, never changed.
  static const Layout layout = load_layout_folder(AGVSIM_SOURCE_DIR "/data/paper");
  const auto file = fuzz::write_file(fuzz::scratch_folder() / "stock.csv", fuzz::bytes_of(data, size));
  fuzz::expect_input_error_at_most([&] { load_rack_stock(file, layout); });
  return 0;
}
