// The layout folder reader (load_layout_folder). An input is the folder's
// files separated by NUL bytes: nodes.csv, edges.csv, then optionally
// obstacles.csv and layout.csv; a file missing from the input is absent.
#include "agvsim/io/layout_io.hpp"
#include "fuzz_support.hpp"

#include <array>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace agvsim;
  const auto parts = fuzz::split_at_nul(fuzz::bytes_of(data, size), 4);
  const auto folder = fuzz::scratch_folder() / "layout";
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  const std::array<const char*, 4> names = {"nodes.csv", "edges.csv", "obstacles.csv", "layout.csv"};
  for (std::size_t i = 0; i < parts.size(); ++i) fuzz::write_file(folder / names[i], parts[i]);
  fuzz::expect_input_error_at_most([&] { load_layout_folder(folder.string()); });
  return 0;
}
