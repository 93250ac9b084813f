// `agvsim layout import MODEL.xml -o DIR [--kinds FILE]` and `agvsim layout
// export PATH --format opentcs [--opentcs-version 6.0.0|7.0.0] -o FILE`:
// openTCS plant models (docs/formats.md, "openTCS plant models").
#pragma once

#include <string>

namespace agvsim::cli {

// The options of `layout import` that only a LIF file has; given with a
// plant model they are refused (openTCS has one plant per model and no
// vehicle types), not ignored.
struct LifOnlyOptions {
  std::string layout_id, robot_type;
};

// Imports the model into a layout folder, with its blocks as zones.csv (the
// traffic zones the engine enforces) and, as written in the model, as
// opentcs_blocks.csv, its vehicles as opentcs_vehicles.csv; prints what was
// read. Returns the exit code.
int import_opentcs_layout(const std::string& model_path, const std::string& output_folder,
                          const std::string& kinds_file, const LifOnlyOptions& lif_only = {});

// Writes any layout agvsim reads as a plant model of `version` (6.0.0 or 7.0.0).
int export_opentcs_layout(const std::string& layout_path, const std::string& version,
                          const std::string& output_path);

}  // namespace agvsim::cli
