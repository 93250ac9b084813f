// A generated warehouse of any size, for scaling studies. It follows the
// conventions of the paper's map (data/paper/paper_warehouse.hpp) so that
// everything that runs there runs here: rack slots on two-way one-lane narrow
// aisles, one-way wide aisles forming a circulation loop (a node holds one
// AGV, so AGVs only pass each other where traffic circulates), and every
// stopping place (halt, park, door, charger, repair) on a one-lane spur so an
// AGV standing there leaves the aisle free. Every node reaches every other.
//
// Coordinates: x east, y north, metres, origin at the south-west corner.
// West to east: the west aisle (southbound), narrow aisles 0..C alternating
// with the C rack columns, the east aisle (northbound) with the chargers and
// repair bays on spurs east of it. South to north: door bays, the south main
// aisle (eastbound), the rack blocks separated by cross aisles (alternately
// eastbound and westbound), the north main aisle (westbound), then park lanes
// (westbound) with park spots on both sides, joined to the north aisle by
// one-way connectors. Optionally every n-th narrow aisle is one-way too. Unlike the paper's map, the west
// aisle closes the loop: with hundreds of AGVs the two-way narrow aisles
// alone could not carry the southbound traffic.
//
// Ids: rack faces are lettered like spreadsheet columns (A..Z, AA, AB, ...),
// column c has faces 2c (west) and 2c+1 (east); slot codes are the face and
// the slot number from the south (A01, AB117). As in the paper, a narrow
// aisle node is named by its west face's code with the east face's code as
// alias. Waypoints are lower-case (south-07, cross2-12, aisle03-045,
// lane1-09); PARK01.. (alias "Park", zero-padded to the count's width),
// DOOR1.. ("Door"), CHG1.. ("Charger"), REP1.. ("Repair"). With the
// defaults the rack area has the paper's shape: 13 columns x 3 blocks x 8
// slots, faces A..Z, slots 01..24.
#pragma once

#include "agvsim/graph/layout.hpp"

#include <cstddef>

namespace agvsim {

struct GridWarehouseConfig {
  // Rack area: block_columns double-sided rack columns side by side west to
  // east (block_columns + 1 narrow aisles), each cut north-south into
  // block_rows racks by block_rows - 1 cross aisles.
  int block_rows = 3;             // the paper: 3 racks per row
  int block_columns = 13;         // the paper: 13 rows of racks
  int slots_per_rack = 8;         // slots per face of one rack, south to north
  double slot_pitch_m = 1.5;      // north-south length of one slot
  double rack_depth_m = 2.0;      // east-west extent of a double-sided rack
  // Aisle spacing: narrow aisles repeat every narrow_aisle_width_m + rack_depth_m
  // (5 m by default); main aisles and park lanes carry a node every half of it.
  double narrow_aisle_width_m = 3.0;  // one AGV wide: no passing
  double cross_aisle_width_m = 3.0;
  double main_aisle_gap_m = 4.0;  // rack ends to the centreline of the south / north main aisle

  // Every n-th narrow aisle (aisles n-1, 2n-1, ... from the west) is one-way,
  // alternately northbound and southbound, so traffic crossing the rack area
  // north-south has lanes without oncoming AGVs; 0: all two-way (the paper).
  int one_way_aisle_every = 0;

  // Halt bays per rack segment of every narrow aisle, pockets spread evenly
  // along the segment, alternately east and west of the aisle.
  int halts_per_rack = 1;

  int park_count = 30;    // park spots on the park lanes, two per lane node
  int door_count = 6;     // door bays south of the south main aisle, spread evenly
  int charger_count = 6;  // east of the east aisle, from the south
  int repair_count = 2;   // east of the east aisle, north of the chargers

  double door_spur_m = 4.0;          // south main aisle to a door bay
  double park_spur_m = 3.0;          // park lane to a park spot, either side
  double park_lane_spacing_m = 8.0;  // north aisle to the first park lane, and between lanes
  // One-way north-south connectors join the north aisle and the park lanes
  // at every park_connector_spacing-th node (alternately northbound and
  // southbound, no park spot there), so AGVs enter and leave the park zone
  // near their spot; 0: only through the east and west aisles.
  int park_connector_spacing = 8;
  double facility_spur_m = 4.0;      // east aisle to a charger or repair bay
  double facility_spacing_m = 2.5;   // between charger / repair junctions on the east aisle
  double margin_m = 2.0;             // outline beyond the outermost nodes

  int narrow_lanes = 1;  // narrow aisles and spurs: two-way, one AGV wide
  int wide_lanes = 2;    // main, cross and strip aisles and park lanes: one-way
};

// Throws std::invalid_argument when a count is negative (or the rack area
// empty), a length is not positive, or the doors, chargers and repair bays do
// not fit along their aisles.
Layout make_grid_warehouse(const GridWarehouseConfig& config);

// How grid_warehouse_for_fleet scales the warehouse with the fleet; the
// defaults are the paper's ratios (30 AGVs, 82 x 66 m map).
struct FleetSizing {
  // Paper: 30 AGVs on 434 aisle nodes (330 rack + 104 waypoint). Only the rack
  // area's nodes are counted here, so the generated map is a little emptier.
  double agvs_per_aisle_node = 30.0 / 434.0;
  double park_spots_per_agv = 1.1;  // spare spots: an idle AGV finds a free one nearby
  double agvs_per_charger = 5.0;    // paper: 6 chargers
  double agvs_per_door = 5.0;       // paper: 6 doors (at most one every other main-aisle node)
  double agvs_per_repair = 15.0;    // paper: 2 repair bays
  double width_per_height = 82.0 / 66.0;  // preferred aspect of the outline
  // GridWarehouseConfig::one_way_aisle_every. 1: every narrow aisle one-way,
  // alternating (a unidirectional flow path). With two-way narrow aisles a
  // reactive planner (dstar-lite) wedges AGVs head-on: 300 AGVs on an 8 h
  // shift gridlocked for good after 3 h (2,748 of 10,638 orders done), with
  // every 4th aisle one-way too; all one-way, 10,478 were done.
  int one_way_aisle_every = 1;
};

// A warehouse where `agvs` AGVs fit comfortably: at least one park spot per
// AGV, chargers and doors in the paper's proportion, and as many rack-area
// aisle nodes per AGV as the paper has. Throws std::invalid_argument for 0.
// Large fleets get tall warehouses: the chargers and repair bays line the
// east aisle one facility_spacing_m apart (1,000 AGVs: 267 of them, 838 m),
// and the doors stop at one per other south-aisle node.
GridWarehouseConfig grid_warehouse_for_fleet(std::size_t agvs, const FleetSizing& sizing = {});

// Nodes the AGVs drive through (waypoints and rack slots, not spur stops) in
// the rack area of a make_grid_warehouse(config) layout; what FleetSizing counts.
std::size_t grid_rack_area_aisle_nodes(const GridWarehouseConfig& config);

}  // namespace agvsim
