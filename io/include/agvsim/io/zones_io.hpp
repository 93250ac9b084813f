// Traffic zones on file: a layout folder's optional zones.csv (columns
// zone,rule,node,from,to; docs/formats.md, "zones.csv"), and the zones that
// come with a layout however it is given (an openTCS model's blocks).
#pragma once

#include "agvsim/core/traffic_zone.hpp"
#include "agvsim/graph/layout.hpp"
#include "agvsim/io/layout_io.hpp"

#include <string>
#include <vector>

namespace agvsim {

inline constexpr const char* kZonesFileName = "zones.csv";

// Reads zones.csv against the layout it belongs to; throws InputError with
// every problem found, each at its line.
std::vector<TrafficZone> read_zones_file(const std::string& file, const Layout& layout, const CsvLimits& limits = {});
// The text of zones.csv: one row per member, a zone's nodes before its aisles.
std::string zones_csv(const Layout& layout, const std::vector<TrafficZone>& zones);
// Writes folder/zones.csv; with no zones, removes a stale one instead.
void write_zones_file(const Layout& layout, const std::vector<TrafficZone>& zones, const std::string& folder);

// load_layout, and the layout's traffic zones with it: a folder's zones.csv
// (none without one), an openTCS model's blocks (opentcs_io.hpp); a LIF
// file or a MovingAI map has none.
Layout load_layout_with_zones(const std::string& path, std::vector<TrafficZone>& zones,
                              const LayoutLimits& limits = {});

}  // namespace agvsim
