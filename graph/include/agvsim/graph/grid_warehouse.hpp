// A generated warehouse of any size, for scaling studies. It follows the
// conventions of the paper's map (data/paper/paper_warehouse.hpp) so that
// everything that runs there runs here: rack slots along narrow aisles,
// one-way wide aisles forming a circulation loop (a node holds one AGV, so
// AGVs only pass each other where traffic circulates), and every stopping
// place (halt, park, door, charger, repair) off the aisles so an AGV standing
// there leaves them free. Every node reaches every other.
//
// Coordinates: x east, y north, metres, origin at the south-west corner.
// West to east: the west aisle (southbound), narrow aisles 0..C alternating
// with the C rack columns, the east aisle (northbound) with the chargers and
// repair bays east of it. South to north: door bays, the south main aisle
// (eastbound), the rack blocks separated by cross aisles (alternately
// eastbound and westbound), the north main aisle (westbound), then park lanes
// (westbound) with park spots on both sides, joined to the north aisle by
// one-way connectors. Optionally every n-th narrow aisle is one-way too.
// Unlike the paper's map, the west aisle closes the loop: with hundreds of
// AGVs the two-way narrow aisles alone could not carry the southbound traffic.
//
// Two styles. The compact one (GridWarehouseConfig's defaults, the paper's
// shape) has every door, charger and repair bay at the end of a one-lane spur
// and the rack slots on the narrow aisles themselves. The drive-through one
// (grid_warehouse_for_fleet's default, drive_through_bays and rack_pockets)
// is what a large fleet needs: at 1,000 AGVs every gridlock of the compact
// layout was two AGVs swapping at a door spur (one in the bay, one on its
// mouth). There a door is a loop off its main aisle, entered through a queue
// node and left to the next main-aisle node downstream, so nobody ever meets
// head-on at a door; doors line the south side of the south main aisle and
// the north side of the north one; chargers and repair bays are
// drive-through too (in from one side-aisle node, out to the next one) and
// line both the east and the west aisle; and every rack face slot is a
// pocket beside its narrow aisle, so an AGV loading at a rack leaves the
// aisle free (Bartholdi & Hackman, Warehouse & Distribution Science, ch. 4
// and 5: forward-pick slots off the travel aisle, cross-docking doors on
// opposite walls). For large fleets two more things: the park spots are
// pockets beside the narrow aisles too, spread over the whole rack area
// (park lanes north of everything made every AGV leave and come back
// through the north main aisle, which 1,000 AGVs jammed), and every few
// block rows a cross aisle is a door band, two one-way lanes with doors
// between them that double as ways across.
//
// Ids: rack faces are lettered like spreadsheet columns (A..Z, AA, AB, ...),
// column c has faces 2c (west) and 2c+1 (east); slot codes are the face and
// the slot number from the south (A01, AB117). As in the paper, a narrow
// aisle node is named by its west face's code with the east face's code as
// alias (with pockets: each pocket by its face's code, the aisle node
// aisleKK-SS). Waypoints are lower-case (south-07, cross2-12, aisle03-045,
// lane1-09, door3-queue; a door band's lower lane keeps its cross aisle's
// name, its upper one is band4-013); PARK01.. (alias "Park", zero-padded to
// the count's width; beside the narrow aisles, numbered one per rack segment
// from the south-west first, so any fleet's homes spread over the area),
// DOOR1.. ("Door": south, north, then the bands'), CHG1.. ("Charger"),
// REP1.. ("Repair"). With the
// defaults the rack area has the paper's shape: 13 columns x 3 blocks x 8
// slots, faces A..Z, slots 01..24.
#pragma once

#include "agvsim/graph/layout.hpp"

#include <algorithm>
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
  int north_door_count = 0;  // door bays north of the north main aisle (needs drive_through_bays)
  int charger_count = 6;  // east of the east aisle, from the south (drive-through: east and west)
  int repair_count = 2;   // east of the east aisle, north of the chargers (drive-through: both)

  // Doors, chargers and repair bays as drive-through loops instead of spurs:
  // a door is entered from its main aisle through a queue node (where the
  // next AGV for it waits off the aisle) and left to the main-aisle node two
  // places downstream (doors are 4 main-aisle steps apart); a charger or
  // repair bay is entered from one side-aisle node and left to the next, and
  // they are shared between the east aisle (east of it) and the west aisle
  // (west of it). false: the paper's spurs, everything on the east aisle.
  bool drive_through_bays = false;
  // Every rack face slot a one-node pocket beside its narrow aisle (the halt
  // bays take the place of one pocket each), the aisle itself waypoints only;
  // false: the slots are the narrow aisle's nodes, as in the paper.
  bool rack_pockets = false;
  // Park spots as pockets beside the narrow aisles (needs rack_pockets),
  // spread over the rack segments, instead of park lanes north of
  // everything: the fleet starts and rests all over the rack area, so it
  // neither leaves nor comes back through one main aisle.
  bool parks_in_rack_area = false;

  // Door bands (needs drive_through_bays): one cross aisle in every
  // band_every_rows block rows, spread evenly, is a highway instead, a pair of one-way
  // lanes band_lane_gap_m apart, both running as the cross aisle would
  // (not opposite: see grid_warehouse.cpp), that the narrow aisles cross, with
  // band_door_count doors in each band between the lanes. A band door is
  // entered from one lane through its queue node and left to the other
  // lane, alternately northbound and southbound: a drive-through door that
  // is also a way across the band. Doors inside the rack area shorten the
  // trips to and from them and spread the door traffic over more aisles
  // than the two main ones; 0: no band (every cross aisle a single lane).
  int band_every_rows = 0;
  int band_door_count = 0;
  double band_lane_gap_m = 6.0;
  // Cross aisle c runs east when c is even (the paper's loops: the first one
  // east like the south main aisle); true: when c is odd, so directions
  // alternate from the south aisle on and every section between door bands
  // has lanes both ways (with bands and the first cross aisle east, the
  // southern section's only westbound lane locked up at 1,000 AGVs).
  bool first_cross_westbound = false;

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

// How grid_warehouse_for_fleet scales the warehouse with the fleet. The
// defaults size the drive-through style for a rate of orders; the compact
// style (the generator before issue 19) is compact_fleet_sizing().
enum class GridStyle { compact, drive_through };

struct FleetSizing {
  GridStyle style = GridStyle::drive_through;
  // Paper: 30 AGVs on 434 aisle nodes (330 rack + 104 waypoint). Only the rack
  // area's nodes are counted here, so the generated map is a little emptier;
  // with rack pockets the pockets count too (an AGV at a rack stands in one).
  double agvs_per_aisle_node = 30.0 / 434.0;
  // Drive-through style: a fleet of N gets 1 + N / fleet_doubling_nodes
  // times the nodes per AGV above. A larger layout has longer trips, so a
  // larger share of its fleet drives at once: 1,000 AGVs at the paper's
  // density stood blocked 29 % of a 1-hour shift and served 3,582 of 4,455
  // orders, at 1.5 times the nodes 6 % and 4,068. 0: the paper's density.
  double fleet_doubling_nodes = 2000.0;
  double park_spots_per_agv = 1.1;  // spare spots: an idle AGV finds a free one nearby
  double agvs_per_charger = 5.0;    // paper: 6 chargers
  double agvs_per_door = 5.0;       // compact style only: paper's 6 doors (at most one every other main-aisle node)
  double agvs_per_repair = 15.0;    // paper: 2 repair bays
  double width_per_height = 82.0 / 66.0;  // preferred aspect of the outline
  // Drive-through style: the outline's longer side at most this many times
  // its shorter one (facilities on both side aisles make that possible).
  double max_aspect = 2.0;

  // Drive-through style: the rate of orders the warehouse is sized for and
  // what one door and one narrow aisle carry (grid_warehouse_capacity).
  // 35 orders per AGV per 8-hour shift, the scaling series' work (the paper:
  // 125 orders/h for 30 AGVs, 4.2 per AGV).
  double orders_per_agv_hour = 35.0 / 8.0;
  // Door and rack visits per order of the default mix 12:12:6 (delivered
  // door -> rack, transported rack -> door, relocated rack -> rack).
  double door_visits_per_order = 24.0 / 30.0;
  double rack_visits_per_order = 36.0 / 30.0;
  // A door visit holds the door about 20 s (in, 10 s to load or unload, out):
  // at 60 visits/h it is busy a third of the time, so the next AGV mostly
  // finds it free and the queue node holds it when it does not.
  double door_visits_per_hour = 60.0;
  // A rack visit holds a pocket's mouth a few seconds on a one-way narrow
  // aisle: 150 visits/h keep an aisle's traffic flowing.
  double aisle_visits_per_hour = 150.0;
  // GridWarehouseConfig::one_way_aisle_every. 1: every narrow aisle one-way,
  // alternating (a unidirectional flow path). With two-way narrow aisles a
  // reactive planner (dstar-lite) wedges AGVs head-on: 300 AGVs on an 8 h
  // shift gridlocked for good after 3 h (2,748 of 10,638 orders done), with
  // every 4th aisle one-way too; all one-way, 10,478 were done.
  int one_way_aisle_every = 1;
  // Drive-through style: a door band every rows_per_band block rows
  // (GridWarehouseConfig::band_every_rows), the doors shared evenly between
  // the main aisles and the bands; 0: doors on the main aisles only.
  int rows_per_band = 4;
};

// The sizing of the generator before issue 19: compact style, doors in the
// paper's proportion on the south main aisle only, all facilities on the
// east aisle (1,000 AGVs: 174 x 827 m, 34 doors).
FleetSizing compact_fleet_sizing();

// A warehouse where `agvs` AGVs fit comfortably: at least one park spot per
// AGV, chargers in the paper's proportion, and as many rack-area aisle nodes
// per AGV as the paper has. Drive-through style: (1 + agvs /
// fleet_doubling_nodes) times those nodes, the park spots beside the narrow
// aisles, as many doors as door capacity needs for agvs * orders_per_agv_hour
// orders/h shared between both main aisles and a door band every
// rows_per_band block rows, narrow aisles enough for the rack visits, and
// among the shapes that hold all that, the one nearest width_per_height
// within max_aspect. Throws
// std::invalid_argument for 0 or a ratio that is not positive.
GridWarehouseConfig grid_warehouse_for_fleet(std::size_t agvs, const FleetSizing& sizing = {});

// What a generated warehouse carries, by FleetSizing's per-door and
// per-aisle rates: orders/h limited by the doors and by the narrow aisles.
struct GridCapacity {
  int doors = 0;
  int narrow_aisles = 0;
  double door_orders_per_hour = 0.0;  // doors * door_visits_per_hour / door_visits_per_order
  double rack_orders_per_hour = 0.0;  // aisles * aisle_visits_per_hour / rack_visits_per_order
  double orders_per_hour() const { return std::min(door_orders_per_hour, rack_orders_per_hour); }
};
GridCapacity grid_warehouse_capacity(const GridWarehouseConfig& config, const FleetSizing& sizing = {});

// Nodes the AGVs drive through (waypoints and rack slots on the aisles, not
// pockets or spur stops) in the rack area of a make_grid_warehouse(config)
// layout; what FleetSizing counts.
std::size_t grid_rack_area_aisle_nodes(const GridWarehouseConfig& config);

}  // namespace agvsim
