// VDA LIF import and export (io/lif_io.hpp): the specification's own
// examples, hand-made 2.0.0 files (origins, robot types, trajectories,
// charging), the round trip agvsim -> LIF -> agvsim in both versions.
// The refusals, each named by its JSON pointer, are in lif_refusal_test.cpp.
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/lif_io.hpp"
#include "lif_test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

namespace {

using agvsim::AisleDirection;
using agvsim::import_lif_text;
using agvsim::LifImportOptions;
using agvsim::NodeKind;
using agvsim::test::aisle_between;
using agvsim::test::expect_same_graph;
using agvsim::test::lif_example;
using agvsim::test::mentions;

const std::string kHall = std::string(AGVSIM_TEST_DATA_DIR) + "/lif/two_halls.lif.json";
const std::string kHallKinds = std::string(AGVSIM_TEST_DATA_DIR) + "/lif/two_halls_kinds.csv";

struct ExampleCase {
  const char* section;
  const char* layout_id;
  const char* robot_type;
  std::size_t nodes, aisles, two_way, warnings;
};

// What each example of LIF.md section 10 becomes, for one robot type.
const ExampleCase kExamples[] = {
    {"10.1", "", "", 2, 1, 0, 0},
    {"10.2", "", "", 2, 1, 1, 0},
    {"10.3", "", "", 2, 1, 1, 0},
    {"10.4", "", "", 2, 1, 1, 0},
    {"10.5", "Layout_Upper_Level", "", 2, 1, 0, 0},
    {"10.6", "", "", 2, 1, 1, 0},
    {"10.7", "", "", 5, 6, 0, 0},
    {"10.8", "", "Vehicle_Type_2", 2, 1, 1, 0},
    {"10.9", "", "", 4, 2, 0, 1},  // the rotation edge between two nodes at one place is left out
    {"10.10", "", "Vehicle_Type_3", 2, 1, 1, 0},
    {"10.11", "", "", 5, 4, 4, 0},
    {"10.12", "", "", 3, 2, 0, 1},  // the second edge N1 -> N0 is left out
    {"10.13", "", "", 2, 1, 1, 0},
    {"10.14", "0", "", 2, 1, 0, 1},  // by level; the edge to the upper level is left out
    {"10.15", "", "", 2, 1, 1, 0},
    {"10.16", "", "", 4, 3, 2, 1},  // edge 'NB-N2' starts at NA (a typo in the example)
    {"10.17", "", "", 2, 1, 1, 2},  // its trajectories miss the nodes by 5 and 11.4 m
    {"10.18", "", "", 2, 1, 1, 0},
    {"10.19", "", "Vehicle_Type_1", 2, 1, 0, 0},
};

TEST(LifImport, EveryExampleOfTheSpecificationImports) {
  for (const auto& example : kExamples) {
    const auto text = lif_example(example.section);
    if (!text) GTEST_SKIP() << "LIF.md not found (../shared/standards/lif)";
    LifImportOptions options;
    options.layout_id = example.layout_id;
    options.robot_type = example.robot_type;
    const auto imported = import_lif_text(*text, std::string("example ") + example.section, options);
    std::size_t two_way = 0;
    for (const auto& aisle : imported.layout.aisles()) two_way += aisle.direction == AisleDirection::both ? 1 : 0;
    EXPECT_EQ(imported.layout.node_count(), example.nodes) << example.section;
    EXPECT_EQ(imported.layout.aisle_count(), example.aisles) << example.section;
    EXPECT_EQ(two_way, example.two_way) << example.section;
    EXPECT_EQ(imported.warnings.size(), example.warnings) << example.section;
    EXPECT_EQ(imported.lif_version, "0.11.0") << example.section;
  }
}

TEST(LifImport, ExamplesGiveKindsByTheirActionsAndAliasesByTheirStations) {
  const auto charging = lif_example("10.13");
  if (!charging) GTEST_SKIP() << "LIF.md not found";
  const auto charger = import_lif_text(*charging, "10.13").layout;
  EXPECT_EQ(charger.node(*charger.find("N_CHARGER")).kind, NodeKind::charger);
  EXPECT_EQ(charger.node(*charger.find("N1")).kind, NodeKind::waypoint);
  // A station named after its node adds no alias.
  EXPECT_TRUE(charger.node(*charger.find("N_CHARGER")).aliases.empty());

  const auto two_nodes = import_lif_text(*lif_example("10.7"), "10.7").layout;
  EXPECT_EQ(two_nodes.nodes_of_kind(NodeKind::rack).size(), 2u);
  EXPECT_EQ(two_nodes.resolve("S01").size(), 2u);  // a task may name the station

  const auto levels = import_lif_text(*lif_example("10.15"), "10.15").layout;
  const auto& shelf = levels.node(*levels.find("N1"));
  EXPECT_EQ(shelf.kind, NodeKind::rack);
  EXPECT_EQ(shelf.aliases, (std::vector<std::string>{"S01_Level_A", "S01_Level_B", "S01_Level_2"}));

  const auto speeds = import_lif_text(*lif_example("10.12"), "10.12").layout;
  const auto back = aisle_between(speeds, "N1", "N0", true);
  ASSERT_TRUE(back);
  EXPECT_DOUBLE_EQ(back->max_speed_mps, 0.8);  // the first of the two parallel edges
  EXPECT_EQ(back->direction, AisleDirection::forward);
}

agvsim::LifImport import_hall(const std::string& layout_id, const std::string& robot_type) {
  LifImportOptions options;
  options.layout_id = layout_id;
  options.robot_type = robot_type;
  options.kinds_file = kHallKinds;
  return agvsim::import_lif_file(kHall, options);
}

TEST(LifImport, ALevelOfOneOriginImportsAsOneLayoutWithItsNegativeCoordinates) {
  const auto imported = import_hall("ground", "Acme.Runner");
  EXPECT_EQ(imported.lif_version, "2.0.0");
  EXPECT_EQ(imported.layout_ids, (std::vector<std::string>{"A-main", "A-east"}));
  const auto& layout = imported.layout;
  EXPECT_EQ(layout.node_count(), 9u);
  EXPECT_EQ(layout.aisle_count(), 9u);
  EXPECT_EQ(layout.node(*layout.find("J1")).position, (agvsim::Point{-10, -5}));
  // The edges between the two layouts of the floor are one aisle.
  const auto east = aisle_between(layout, "D1", "E1");
  ASSERT_TRUE(east);
  EXPECT_EQ(east->direction, AisleDirection::both);
  EXPECT_DOUBLE_EQ(east->length_m, 6.0);
  // The edge up to the mezzanine leads out of the imported level.
  ASSERT_EQ(imported.warnings.size(), 1u);
  EXPECT_TRUE(mentions(imported.warnings[0].message, "/origins/0/layouts/0/edges/15/endNodeId: edge 'J3-M1'"))
      << imported.warnings[0].message;
  EXPECT_GT(imported.warnings[0].line, 0u);
  // Lines of the nodes and aisles, for layout validate's warnings.
  ASSERT_EQ(imported.lines.node_line.size(), 9u);
  EXPECT_GT(imported.lines.node_line[1], imported.lines.node_line[0]);
}

TEST(LifImport, KindsComeFromActionsStationTypesAndTheKindsFile) {
  const auto layout = import_hall("ground", "Acme.Runner").layout;
  EXPECT_EQ(layout.node(*layout.find("CH1")).kind, NodeKind::charger);  // startCharging
  EXPECT_EQ(layout.node(*layout.find("R1")).kind, NodeKind::rack);      // pick/drop at a "shelf"
  EXPECT_EQ(layout.node(*layout.find("D1")).kind, NodeKind::door);      // its station's stationType
  EXPECT_EQ(layout.node(*layout.find("P1")).kind, NodeKind::park);      // the kinds file: station Parking
  EXPECT_EQ(layout.node(*layout.find("J1")).kind, NodeKind::waypoint);
  EXPECT_EQ(layout.resolve("Dock").size(), 1u);
  EXPECT_EQ(layout.resolve("Parking").size(), 1u);
}

TEST(LifImport, EachRobotTypeGetsItsOwnSpeedsAndActions) {
  const auto runner = import_hall("A-main", "Acme.Runner").layout;
  const auto lifter = import_hall("A-main", "Acme.Lifter").layout;
  EXPECT_DOUBLE_EQ(aisle_between(runner, "J1", "J2")->max_speed_mps, 2.0);
  EXPECT_DOUBLE_EQ(aisle_between(lifter, "J1", "J2")->max_speed_mps, 0.8);
  // The lifter may not pick or drop at R1 (forbiddenActionTypes): a waypoint for it.
  EXPECT_EQ(lifter.node(*lifter.find("R1")).kind, NodeKind::waypoint);
  EXPECT_EQ(runner.node(*runner.find("R1")).kind, NodeKind::rack);
  EXPECT_EQ(runner.node(*runner.find("J1")).kind, NodeKind::waypoint);
}

TEST(LifImport, ATrajectoryGivesItsArcLength) {
  const auto layout = import_hall("A-main", "Acme.Runner").layout;
  const auto arc = aisle_between(layout, "J2", "J3");
  ASSERT_TRUE(arc);
  // A rational quadratic semicircle of radius 5 m.
  EXPECT_NEAR(arc->length_m, 5.0 * std::numbers::pi, 1e-6);
  EXPECT_EQ(arc->direction, AisleDirection::forward);
  EXPECT_DOUBLE_EQ(arc->max_speed_mps, 1.0);
}

TEST(LifImport, AnotherOriginsLayoutIsImportedByItsId) {
  const auto imported = import_hall("B-main", "");  // only Acme.Runner uses hall B
  EXPECT_EQ(imported.robot_type, "Acme.Runner");
  EXPECT_EQ(imported.layout.node_count(), 2u);
  EXPECT_EQ(imported.layout.aisle_count(), 1u);
}

TEST(LifImport, LoadLayoutReadsALifFileWithOneLayout) {
  const auto text = lif_example("10.13");
  if (!text) GTEST_SKIP() << "LIF.md not found";
  agvsim::test::ScratchFolder dir;
  const auto path = dir.write("charging.lif.json", *text);
  agvsim::LayoutSourceLines lines;
  const auto layout = agvsim::load_layout(path, {}, &lines);
  EXPECT_EQ(layout.node_count(), 2u);
  EXPECT_EQ(lines.nodes_file, path);
  EXPECT_EQ(lines.aisle_line.size(), 1u);
}

void expect_round_trip(const agvsim::Layout& layout, agvsim::LifVersion version) {
  agvsim::LifExportOptions options;
  options.version = version;
  const auto text = agvsim::export_lif(layout, options);
  const auto again = import_lif_text(text, "exported");
  EXPECT_TRUE(again.warnings.empty()) << again.warnings.front().message;
  expect_same_graph(layout, again.layout);
}

TEST(LifExport, TheHallComesBackTheSameInBothVersions) {
  for (const auto version : {agvsim::LifVersion::v1_0_0, agvsim::LifVersion::v2_0_0}) {
    SCOPED_TRACE(std::string(agvsim::to_string(version)));
    expect_round_trip(import_hall("ground", "Acme.Runner").layout, version);
    expect_round_trip(import_hall("A-main", "Acme.Lifter").layout, version);
  }
}

TEST(LifExport, ThePaperWarehouseComesBackTheSameInBothVersions) {
  const auto paper = agvsim::load_layout_folder(std::string(AGVSIM_SOURCE_DIR) + "/data/paper");
  expect_round_trip(paper, agvsim::LifVersion::v1_0_0);
  expect_round_trip(paper, agvsim::LifVersion::v2_0_0);
}

TEST(LifExport, EveryKindLanesCurvesAndCoincidentNodesComeBack) {
  agvsim::Layout layout;
  const NodeKind kinds[] = {NodeKind::waypoint, NodeKind::rack,    NodeKind::halt,  NodeKind::park,
                            NodeKind::door,     NodeKind::charger, NodeKind::repair};
  for (int k = 0; k < 7; ++k) {
    layout.add_node({"n" + std::to_string(k), kinds[k], {k * 2.0, k % 2 == 0 ? 0.0 : -1.5},
                     k % 3 == 0 ? std::vector<std::string>{"Group"} : std::vector<std::string>{}});
  }
  layout.add_node({"twin", NodeKind::halt, {12.0, 0.0}, {}});  // where n6 is
  layout.add_aisle({0, 1, 7.25, AisleDirection::both, 1.5, 3});           // a curve longer than the line
  layout.add_aisle({1, 2, 2.5, AisleDirection::forward, agvsim::kNoSpeedLimit, 2});
  layout.add_aisle({2, 3, 2.5, AisleDirection::both, agvsim::kNoSpeedLimit, 1});
  layout.add_aisle({3, 4, 2.5, AisleDirection::forward, 0.5, 1});
  layout.add_aisle({4, 5, 30.0, AisleDirection::forward, agvsim::kNoSpeedLimit, 1});
  layout.add_aisle({5, 6, 2.5, AisleDirection::both, agvsim::kNoSpeedLimit, 1});
  layout.add_aisle({6, 7, 0.75, AisleDirection::both, agvsim::kNoSpeedLimit, 1});  // nodes at one place
  expect_round_trip(layout, agvsim::LifVersion::v1_0_0);
  expect_round_trip(layout, agvsim::LifVersion::v2_0_0);
}

}  // namespace
