// Every refusal of the LIF importer names the JSON pointer of the value at
// fault and its line (`file:line: /layouts/0/edges/1/startNodeId: unknown
// node 'N9'`), and a file's problems are reported together.
#include "agvsim/io/lif_io.hpp"
#include "lif_test_support.hpp"

#include <gtest/gtest.h>

#include <string>

namespace {

using agvsim::test::diagnostics_of;
using agvsim::test::has_diagnostic;

// A LIF 1.0.0 file: two nodes 5 m apart, one edge each way; the extra text
// goes into edge E1's property, E2 may start elsewhere, N2's x may be anything.
std::string lif_v1(const std::string& edge_property_extra = "", const std::string& second_edge_start = "N2",
                   const std::string& x2 = "4.0") {
  return R"({
  "metaInformation": {"projectIdentification": "t", "creator": "t", "exportTimestamp": "2026-01-01T00:00:00.00Z",
                      "lifVersion": "1.0.0"},
  "layouts": [{
    "layoutId": "L", "layoutVersion": "1",
    "nodes": [
      {"nodeId": "N1", "nodePosition": {"x": 0.0, "y": 0.0}, "vehicleTypeNodeProperties": [{"vehicleTypeId": "T"}]},
      {"nodeId": "N2", "nodePosition": {"x": )" + x2 + R"(, "y": 3.0}, "vehicleTypeNodeProperties": [{"vehicleTypeId": "T"}]}
    ],
    "edges": [
      {"edgeId": "E1", "startNodeId": "N1", "endNodeId": "N2",
       "vehicleTypeEdgeProperties": [{"vehicleTypeId": "T", "rotationAllowed": true)" + edge_property_extra + R"(}]},
      {"edgeId": "E2", "startNodeId": ")" + second_edge_start + R"(", "endNodeId": "N1",
       "vehicleTypeEdgeProperties": [{"vehicleTypeId": "T", "rotationAllowed": true}]}
    ],
    "stations": []
  }]
}
)";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

std::vector<std::string> refusals(const std::string& text, const agvsim::LifImportOptions& options = {}) {
  return diagnostics_of([&] { (void)agvsim::import_lif_text(text, "t.lif.json", options); });
}

TEST(LifRefusal, TheTemplateItselfImports) {
  const auto imported = agvsim::import_lif_text(lif_v1(), "t.lif.json");
  ASSERT_EQ(imported.layout.aisle_count(), 1u);
  EXPECT_DOUBLE_EQ(imported.layout.aisle(0).length_m, 5.0);
}

TEST(LifRefusal, AnUnknownNodeIsNamedByItsPointerAndLine) {
  const auto lines = refusals(lif_v1("", "N9"));
  ASSERT_EQ(lines.size(), 1u);
  // The edge E2 starts on line 13 of the template.
  EXPECT_EQ(lines[0], "t.lif.json:13: /layouts/0/edges/1/startNodeId: unknown node 'N9'");
}

TEST(LifRefusal, NotJsonIsReportedAtItsLine) {
  const auto lines = refusals("{\n  \"metaInformation\": {\n  ]\n}");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_TRUE(has_diagnostic(lines, "t.lif.json:3: ", "not valid JSON")) << lines[0];
}

TEST(LifRefusal, VersionAndTopLevel) {
  EXPECT_TRUE(has_diagnostic(refusals(R"({"metaInformation": {}, "layouts": []})"), "t.lif.json:1: ",
                             "/metaInformation/lifVersion: missing (required)"));
  EXPECT_TRUE(has_diagnostic(refusals(R"({"metaInformation": {"lifVersion": "3.0.0"}, "layouts": []})"),
                             "t.lif.json:1: ", "/metaInformation/lifVersion: LIF version '3.0.0' is not supported"));
  EXPECT_TRUE(has_diagnostic(refusals(R"({"metaInformation": {"lifVersion": "2.0.0"}, "layouts": []})"),
                             "t.lif.json", "/origins: missing (required)"));
  EXPECT_TRUE(has_diagnostic(refusals("[1, 2]"), "t.lif.json", "/: expected an object, got an array"));
  EXPECT_TRUE(has_diagnostic(refusals(R"({"metaInformation": {"lifVersion": "1.0.0"}, "layouts": []})"),
                             "t.lif.json", "/layouts: the file has no layout"));
}

TEST(LifRefusal, EveryProblemOfAFileIsReportedTogether) {
  std::string text = lif_v1(R"(, "maxSpeed": 0)", "N9", "\"four\"");
  const auto lines = refusals(text);
  EXPECT_TRUE(has_diagnostic(lines, "t.lif.json:", "/layouts/0/nodes/1/nodePosition/x: expected a number, got a string"));
  EXPECT_TRUE(has_diagnostic(lines, "t.lif.json:", "/layouts/0/edges/0/vehicleTypeEdgeProperties/0/maxSpeed: must be positive"));
  EXPECT_TRUE(has_diagnostic(lines, "t.lif.json:", "/layouts/0/edges/1/startNodeId: unknown node 'N9'"));
}

TEST(LifRefusal, NodesAndEdges) {
  const auto duplicate = replaced(lif_v1(), R"("nodeId": "N2")", R"("nodeId": "N1")");
  EXPECT_TRUE(has_diagnostic(refusals(duplicate), "t.lif.json:8: ",
                             "/layouts/0/nodes/1/nodeId: duplicate node id 'N1' (first at /layouts/0/nodes/0)"));
  const auto unknown_end = replaced(lif_v1(), R"("endNodeId": "N2")", R"("endNodeId": "N7")");
  EXPECT_TRUE(has_diagnostic(refusals(unknown_end), "t.lif.json:", "/layouts/0/edges/0/endNodeId: unknown node 'N7'"));
  const auto no_position = replaced(lif_v1(), R"("nodePosition": {"x": 0.0, "y": 0.0}, )", "");
  EXPECT_TRUE(has_diagnostic(refusals(no_position), "t.lif.json:", "/layouts/0/nodes/0/nodePosition: missing (required)"));
  const auto no_properties = replaced(lif_v1(), R"("vehicleTypeEdgeProperties": [{"vehicleTypeId": "T", "rotationAllowed": true}]})",
                                      R"("vehicleTypeEdgeProperties": []})");
  EXPECT_TRUE(has_diagnostic(refusals(no_properties), "t.lif.json:", "/layouts/0/edges/0/vehicleTypeEdgeProperties: must not be empty"));
  EXPECT_TRUE(has_diagnostic(
      refusals(lif_v1(R"(}, {"vehicleTypeId": "T", "rotationAllowed": false)")), "t.lif.json:12: ",
      "/layouts/0/edges/0/vehicleTypeEdgeProperties/1: a second property for robot type 'T' (the first is "
      "/layouts/0/edges/0/vehicleTypeEdgeProperties/0)"));
  EXPECT_TRUE(has_diagnostic(refusals(lif_v1(R"(, "maxSpeed": "fast")")), "t.lif.json:",
                             "/layouts/0/edges/0/vehicleTypeEdgeProperties/0/maxSpeed: expected a number, got a string"));
}

TEST(LifRefusal, Trajectories) {
  const std::string at = "/layouts/0/edges/0/vehicleTypeEdgeProperties/0/trajectory";
  const auto with = [](const std::string& trajectory) { return lif_v1(R"(, "trajectory": )" + trajectory); };
  EXPECT_TRUE(has_diagnostic(
      refusals(with(R"({"degree": 1, "knotVector": [0, 0, 1, 1, 1], "controlPoints": [{"x": 0, "y": 0}, {"x": 4, "y": 3}]})")),
      "t.lif.json:", at + ": knotVector has 5 values, expected 4 (control points + degree + 1)"));
  EXPECT_TRUE(has_diagnostic(
      refusals(with(R"({"knotVector": [0, 0, 1.5, 1], "controlPoints": [{"x": 0, "y": 0}, {"x": 4, "y": 3}]})")),
      "t.lif.json:", at + "/knotVector/2: expected a number from 0 to 1"));
  EXPECT_TRUE(has_diagnostic(
      refusals(with(R"({"knotVector": [0, 0, 1, 1], "controlPoints": [{"x": 0, "y": 0}, {"x": 4, "y": 3, "weight": 0}]})")),
      "t.lif.json:", at + "/controlPoints/1/weight: must be positive"));
  EXPECT_TRUE(has_diagnostic(
      refusals(with(R"({"degree": 1.5, "knotVector": [0, 0, 1, 1], "controlPoints": [{"x": 0, "y": 0}, {"x": 4, "y": 3}]})")),
      "t.lif.json:", at + "/degree: must be a whole number from 1 to 32, got 1.5"));
  EXPECT_TRUE(has_diagnostic(
      refusals(with(R"({"knotVector": [0, 1, 0, 1], "controlPoints": [{"x": 0, "y": 0}, {"x": 4, "y": 3}]})")),
      "t.lif.json:", at + ": knotVector is not non-decreasing"));
  EXPECT_TRUE(has_diagnostic(refusals(with(R"({"knotVector": [0, 0, 1, 1]})")), "t.lif.json:",
                             at + "/controlPoints: missing (required)"));
  // Well formed: a straight cubic B-spline is as long as the line, a
  // trajectory that misses its node is a warning, not a refusal.
  const auto cubic = agvsim::import_lif_text(
      with(R"({"degree": 3, "knotVector": [0, 0, 0, 0, 1, 1, 1, 1], "controlPoints": [{"x": 0, "y": 0}, )"
           R"({"x": 1, "y": 0.75}, {"x": 2, "y": 1.5}, {"x": 4, "y": 3}]})"),
      "t.lif.json");
  EXPECT_NEAR(cubic.layout.aisle(0).length_m, 5.0, 1e-9);
  // As long as the straight way back, so the two edges are one two-way aisle.
  EXPECT_EQ(cubic.layout.aisle(0).direction, agvsim::AisleDirection::both);
  const auto missed = agvsim::import_lif_text(
      with(R"({"knotVector": [0, 0, 1, 1], "controlPoints": [{"x": 1, "y": 0}, {"x": 4, "y": 3}]})"), "t.lif.json");
  ASSERT_EQ(missed.warnings.size(), 1u);
  EXPECT_TRUE(agvsim::test::mentions(missed.warnings[0].message, at + ": the trajectory starts at (1, 0), 1.000 m"));
}

TEST(LifRefusal, LayoutsAndRobotTypesToChooseFrom) {
  const auto two = replaced(lif_v1(), R"("vehicleTypeNodeProperties": [{"vehicleTypeId": "T"}])",
                            R"("vehicleTypeNodeProperties": [{"vehicleTypeId": "T"}, {"vehicleTypeId": "U"}])");
  EXPECT_TRUE(has_diagnostic(refusals(two), "t.lif.json:4: ",
                             "/layouts/0: 2 robot types: 'T', 'U'; choose one with --robot-type"));
  agvsim::LifImportOptions options;
  options.robot_type = "V";
  EXPECT_TRUE(has_diagnostic(refusals(lif_v1(), options), "t.lif.json:4: ",
                             "/layouts/0: no properties for robot type 'V'; the layout names 'T'"));
  options = {};
  options.layout_id = "Nowhere";
  EXPECT_TRUE(has_diagnostic(refusals(lif_v1(), options), "t.lif.json:4: ",
                             "/layouts: no layout or level 'Nowhere'; the file has 'L'"));
}

TEST(LifRefusal, StationsActionsAndLengths) {
  const auto station = replaced(
      lif_v1(), R"("stations": [])",
      R"("stations": [{"stationId": "S", "interactionNodeIds": ["N1", "X"]}, {"stationId": "S2", "interactionNodeIds": []}])");
  const auto lines = refusals(station);
  EXPECT_TRUE(has_diagnostic(lines, "t.lif.json:", "/layouts/0/stations/0/interactionNodeIds/1: unknown node 'X'"));
  EXPECT_TRUE(has_diagnostic(lines, "t.lif.json:", "/layouts/0/stations/1/interactionNodeIds: must not be empty"));
  EXPECT_TRUE(has_diagnostic(
      refusals(lif_v1(R"(, "actions": [{"actionType": "agvsimLanes", "blockingType": "NONE"}])")), "t.lif.json:",
      "/layouts/0/edges/0/vehicleTypeEdgeProperties/0/actions/0: an agvsimLanes action needs a parameter 'lanes'"));
  EXPECT_TRUE(has_diagnostic(refusals(lif_v1(R"(, "actions": [{"blockingType": "NONE"}])")), "t.lif.json:",
                             "/layouts/0/edges/0/vehicleTypeEdgeProperties/0/actions/0/actionType: missing (required)"));
}

TEST(LifRefusal, LoadRestrictions) {
  EXPECT_TRUE(has_diagnostic(refusals(lif_v1(R"(, "loadRestriction": {"loaded": "yes", "unloaded": true})")),
                             "t.lif.json:12: ",
                             "/layouts/0/edges/0/vehicleTypeEdgeProperties/0/loadRestriction/loaded: expected true or "
                             "false, got a string"));
  // Nobody may use it: left out, with a warning; the way back stays.
  const auto closed =
      agvsim::import_lif_text(lif_v1(R"(, "loadRestriction": {"loaded": false, "unloaded": false})"), "t.lif.json");
  ASSERT_EQ(closed.warnings.size(), 1u);
  EXPECT_TRUE(agvsim::test::mentions(closed.warnings[0].message, "may be used neither loaded nor unloaded"));
  ASSERT_EQ(closed.layout.aisle_count(), 1u);
  EXPECT_EQ(closed.layout.node(closed.layout.aisle(0).from).id, "N2");
}

TEST(LifRefusal, AKindsFileIsCheckedAtItsLines) {
  agvsim::test::ScratchFolder dir;
  agvsim::LifImportOptions options;
  options.kinds_file = dir.write("kinds.csv", "node,station,kind\n,S,shelf\n,,rack\nN2,S,rack\nN1,,park\nN1,,rack\n");
  const auto lines = refusals(lif_v1(), options);
  const std::string file = options.kinds_file;
  EXPECT_TRUE(has_diagnostic(lines, file + ":2: ", "unknown node kind 'shelf'"));
  EXPECT_TRUE(has_diagnostic(lines, file + ":3: ", "give exactly one of node, station and action"));
  EXPECT_TRUE(has_diagnostic(lines, file + ":4: ", "give exactly one of node, station and action"));
  EXPECT_TRUE(has_diagnostic(lines, file + ":6: ", "node 'N1' is listed twice"));
}

// LIF 2.0.0: layouts under origins, robot types as manufacturer + series.
std::string lif_v2(const std::string& second_origin_level, const std::string& node_property) {
  return R"({"metaInformation": {"lifId": "f", "creator": "t", "exportTimestamp": "2026-01-01T00:00:00.00Z", "lifVersion": "2.0.0"},
 "origins": [
  {"originId": "A", "layouts": [{"layoutId": "LA", "layoutVersion": "1", "layoutLevelId": "ground",
    "nodes": [{"nodeId": "A1", "mapId": "m", "nodePosition": {"x": -1, "y": -1}, "mobileRobotTypeNodeProperties": [)" +
         node_property + R"(]},
              {"nodeId": "A2", "mapId": "m", "nodePosition": {"x": 2, "y": 3}, "mobileRobotTypeNodeProperties": [{"mobileRobotTypes": [{"manufacturer": "M", "seriesName": "S"}]}]}],
    "edges": [{"edgeId": "e", "startNodeId": "A1", "endNodeId": "B1", "mobileRobotTypeEdgeProperties": [{"mobileRobotTypes": [{"manufacturer": "M", "seriesName": "S"}]}]},
              {"edgeId": "f", "startNodeId": "A1", "endNodeId": "A2", "mobileRobotTypeEdgeProperties": [{"mobileRobotTypes": [{"manufacturer": "M", "seriesName": "S"}], "maximumSpeed": -1}]}]}]},
  {"originId": "B", "layouts": [{"layoutId": "LB", "layoutVersion": "1", "layoutLevelId": ")" +
         second_origin_level + R"(",
    "nodes": [{"nodeId": "B1", "mapId": "n", "nodePosition": {"x": 0, "y": 0}, "mobileRobotTypeNodeProperties": [{"mobileRobotTypes": [{"manufacturer": "M", "seriesName": "S"}]}]}],
    "edges": [{"edgeId": "g", "startNodeId": "A2", "endNodeId": "B1", "mobileRobotTypeEdgeProperties": [{"mobileRobotTypes": [{"manufacturer": "M", "seriesName": "S"}]}]}]}]}
 ]}
)";
}

const std::string kTypeMS = R"({"mobileRobotTypes": [{"manufacturer": "M", "seriesName": "S"}]})";

TEST(LifRefusal, Version2PointersRunThroughOrigins) {
  agvsim::LifImportOptions options;
  options.layout_id = "LA";
  const auto lines = refusals(lif_v2("upper", kTypeMS), options);
  EXPECT_TRUE(has_diagnostic(lines, "t.lif.json:7: ",
                             "/origins/0/layouts/0/edges/1/mobileRobotTypeEdgeProperties/0/maximumSpeed: must be positive, got -1"));
  options.layout_id = "LB";
  EXPECT_TRUE(has_diagnostic(refusals(lif_v2("upper", kTypeMS), options), "t.lif.json:10: ",
                             "/origins/1/layouts/0/edges/0/startNodeId: node 'A2' is in layout 'LA': an edge starts in its own layout"));
  options.layout_id = "ground";
  EXPECT_TRUE(has_diagnostic(refusals(lif_v2("ground", kTypeMS), options), "t.lif.json:8: ",
                             "/origins/1/layouts/0: level 'ground' has layouts under origins 'A' and 'B'"));
  options.layout_id = "LA";
  EXPECT_TRUE(has_diagnostic(refusals(lif_v2("upper", R"({"theta": 0})"), options), "t.lif.json:",
                             "/origins/0/layouts/0/nodes/0/mobileRobotTypeNodeProperties/0/mobileRobotTypes: missing (required)"));
  EXPECT_TRUE(has_diagnostic(
      refusals(lif_v2("upper", R"({"mobileRobotTypes": [{"manufacturer": "M"}]})"), options), "t.lif.json:",
      "/origins/0/layouts/0/nodes/0/mobileRobotTypeNodeProperties/0/mobileRobotTypes/0/seriesName: missing (required)"));
  EXPECT_TRUE(has_diagnostic(refusals(lif_v2("upper", kTypeMS)), "t.lif.json:",
                             "/origins: 2 layouts: 'LA' (level 'ground', origin 'A'), 'LB' (level 'upper', origin 'B'); "
                             "choose one with --layout-id"));
}

}  // namespace
