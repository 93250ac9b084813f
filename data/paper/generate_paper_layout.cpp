// Writes the paper's warehouse (paper_warehouse.hpp) and its Table 1 tasks as a
// layout folder. Usage: generate_paper_layout [OUTPUT_FOLDER] (default data/paper).
#include "paper_tasks.hpp"
#include "paper_warehouse.hpp"

#include "agvsim/io/layout_io.hpp"

#include <fmt/format.h>

#include <exception>
#include <filesystem>
#include <fstream>

int main(int argc, char** argv) {
  const std::filesystem::path folder = argc > 1 ? argv[1] : AGVSIM_PAPER_DATA_DIR;
  try {
    std::filesystem::create_directories(folder);
    const auto layout = agvsim::paper::build_paper_warehouse();
    agvsim::write_layout_folder(layout, folder.string());
    std::ofstream tasks(folder / "tasks.csv", std::ios::binary);
    tasks << agvsim::paper::table1_tasks_csv();
    if (!tasks.flush()) throw std::runtime_error("cannot write tasks.csv");
    fmt::print("wrote {} nodes, {} aisles, {} obstacles and {} tasks to {}\n",
               layout.node_count(), layout.aisle_count(), layout.obstacles().size(),
               agvsim::paper::kTable1Tasks.size(), folder.string());
  } catch (const std::exception& e) {
    fmt::print(stderr, "generate_paper_layout: {}\n", e.what());
    return 1;
  }
  return 0;
}
