// `agvsim layout import MODEL.xml -o DIR [--kinds FILE]` and `agvsim layout
// export PATH --format opentcs [--opentcs-version 6.0.0|7.0.0] -o FILE`:
// openTCS plant models (docs/formats.md, "openTCS plant models").
#pragma once

#include <string>

namespace agvsim::cli {

// Imports the model into a layout folder, with the blocks and vehicles (which
// agvsim's engine does not read) beside it as opentcs_blocks.csv and
// opentcs_vehicles.csv; prints what was read. Returns the exit code.
int import_opentcs_layout(const std::string& model_path, const std::string& output_folder,
                          const std::string& kinds_file);

// Writes any layout agvsim reads as a plant model of `version` (6.0.0 or 7.0.0).
int export_opentcs_layout(const std::string& layout_path, const std::string& version,
                          const std::string& output_path);

}  // namespace agvsim::cli
