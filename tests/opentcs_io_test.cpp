// openTCS plant models: the two sample models of openTCS (read from
// /work/shared/standards/opentcs, never copied into the project) import;
// the paper warehouse goes out as 6.0.0 and 7.0.0 (valid against the XSDs)
// and back as the same graph; every refusal names its element and line.
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/opentcs_io.hpp"
#include "io_test_files.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace agvsim {
namespace {

using test::diagnostics_of;
using test::has_diagnostic;

const std::string kStandards = "/work/shared/standards/opentcs";
const std::string kPaper = std::string(AGVSIM_SOURCE_DIR) + "/data/paper";

std::string sample(int version) { return fmt::format("{}/PlantModelV{}.sample.xml", kStandards, version); }

// A model whose body starts on line 3, one element per line.
std::string model(const std::string& body, const std::string& version = "7.0.0") {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<model version=\"" + version + "\" name=\"t\">\n" + body +
         "</model>\n";
}

std::string point(const std::string& name, long x_mm, long y_mm, const std::string& type = "HALT_POSITION") {
  return fmt::format("<point name=\"{}\" positionX=\"{}\" positionY=\"{}\" positionZ=\"0\" type=\"{}\">"
                     "<maxVehicleBoundingBox length=\"1000\" width=\"1000\" height=\"1000\" referenceOffsetX=\"0\" "
                     "referenceOffsetY=\"0\"/></point>\n",
                     name, x_mm, y_mm, type);
}

std::string path(const std::string& name, const std::string& from, const std::string& to, long length_mm,
                 long forward_mmps, long reverse_mmps) {
  return fmt::format("<path name=\"{}\" sourcePoint=\"{}\" destinationPoint=\"{}\" length=\"{}\" maxVelocity=\"{}\" "
                     "maxReverseVelocity=\"{}\" locked=\"false\"/>\n",
                     name, from, to, length_mm, forward_mmps, reverse_mmps);
}

std::vector<std::string> refusals(const std::string& text, const OpenTcsImportOptions& options = {}) {
  return diagnostics_of([&] { import_opentcs_text(text, "plant.xml", options); });
}

void expect_same_graph(const Layout& expected, const Layout& actual) {
  ASSERT_EQ(actual.node_count(), expected.node_count());
  for (NodeIndex n = 0; n < expected.node_count(); ++n) {
    EXPECT_EQ(actual.node(n).id, expected.node(n).id);
    EXPECT_EQ(actual.node(n).kind, expected.node(n).kind) << expected.node(n).id;
    EXPECT_EQ(actual.node(n).position, expected.node(n).position) << expected.node(n).id;
    EXPECT_EQ(actual.node(n).aliases, expected.node(n).aliases) << expected.node(n).id;
  }
  ASSERT_EQ(actual.aisle_count(), expected.aisle_count());
  for (AisleIndex a = 0; a < expected.aisle_count(); ++a) {
    const auto &e = expected.aisle(a), &got = actual.aisle(a);
    EXPECT_EQ(got.from, e.from);
    EXPECT_EQ(got.to, e.to);
    EXPECT_DOUBLE_EQ(got.length_m, e.length_m);
    EXPECT_EQ(got.direction, e.direction);
    EXPECT_EQ(got.max_speed_mps, e.max_speed_mps);
    EXPECT_EQ(got.lanes, e.lanes);
  }
}

TEST(OpenTcsImport, BothSampleModelsImport) {
  for (const int version : {6, 7}) {
    SCOPED_TRACE(version);
    if (!std::filesystem::exists(sample(version))) GTEST_SKIP() << "no " << sample(version);
    const auto imported = import_opentcs_file(sample(version));
    const auto& layout = imported.layout;
    EXPECT_EQ(imported.model_version, fmt::format("{}.0.0", version));
    EXPECT_EQ(layout.node_count(), 15u);
    EXPECT_EQ(layout.aisle_count(), 7u);
    EXPECT_EQ(layout.nodes_of_kind(NodeKind::halt).size(), 14u);
    EXPECT_EQ(layout.nodes_of_kind(NodeKind::park).size(), 1u);
    EXPECT_EQ(layout.node(0).position, (Point{5.0, 5.0}));  // mm -> m
    // maxReverseVelocity 0: one way; the 7071 mm length is the rounded diagonal.
    EXPECT_EQ(layout.aisle(0).direction, AisleDirection::forward);
    EXPECT_DOUBLE_EQ(layout.aisle(0).length_m, std::sqrt(50.0));
    EXPECT_EQ(layout.aisle(0).max_speed_mps, 1.0);
    const auto& both = layout.aisle(6);
    EXPECT_EQ(both.direction, AisleDirection::both);
    EXPECT_EQ(both.length_m, 5.0);
    EXPECT_EQ(both.max_speed_mps, 1.5);
    EXPECT_EQ(layout.node(*layout.find("Point-0013")).aliases, std::vector<std::string>{"Location-0001"});
    ASSERT_EQ(imported.blocks.size(), 2u);
    EXPECT_EQ(imported.blocks[0].type, "SINGLE_VEHICLE_ONLY");
    EXPECT_EQ(imported.blocks[0].members.size(), 3u);
    EXPECT_EQ(imported.fleet.vehicle_count, 1u);
    EXPECT_EQ(imported.fleet.low_soc, 0.25);
    EXPECT_EQ(imported.fleet.target_soc, 0.9);
    ASSERT_EQ(imported.warnings.size(), 3u);
    EXPECT_EQ(imported.warnings[0].line, 108u);  // the locked path, imported all the same
    EXPECT_EQ(imported.warnings[1].line, 133u);  // Location-0001: operation 'v-operation' tells no kind
    EXPECT_EQ(imported.warnings[2].line, 141u);  // Location-0002: no link
    EXPECT_EQ(imported.lines.node_line.at(0), 3u);
    EXPECT_EQ(imported.lines.aisle_line.at(6), 108u);
    // load_layout reads a model as it is.
    EXPECT_EQ(load_layout(sample(version)).node_count(), 15u);
  }
}

TEST(OpenTcsImport, KindsComeFromLocationOperationsAndTheKindsFile) {
  const std::string text = model(
      point("A", -24000, 0) + point("B", 0, 0) + point("C", 31000, 0) + point("D", 0, 5000) + point("E", 0, -5000) +
      point("P", 5000, 5000, "PARK_POSITION") + path("A-B", "A", "B", 0, 1000, 1000) +
      path("B-C", "B", "C", 0, 1000, 1000) + path("B-D", "B", "D", 0, 0, 500) +
      path("D-E", "D", "E", 0, 800, 800) +
      "<locationType name=\"Transfer station\"><allowedOperation name=\"Load cargo\"/>"
      "<allowedOperation name=\"Unload cargo\"/></locationType>\n"
      "<locationType name=\"Recharge station\"><allowedOperation name=\"CHARGE\"/></locationType>\n"
      "<locationType name=\"Working station\"><allowedOperation name=\"Drill\"/></locationType>\n"
      "<location name=\"Storage 1\" positionX=\"-24000\" positionY=\"1000\" positionZ=\"0\" type=\"Transfer station\" "
      "locked=\"false\"><link point=\"A\"/></location>\n"
      "<location name=\"Dock 1\" positionX=\"31000\" positionY=\"1000\" positionZ=\"0\" type=\"Transfer station\" "
      "locked=\"false\"><link point=\"C\"/></location>\n"
      "<location name=\"Charger 1\" positionX=\"0\" positionY=\"6000\" positionZ=\"0\" type=\"Recharge station\" "
      "locked=\"false\"><link point=\"D\"/></location>\n"
      "<location name=\"Drill 1\" positionX=\"0\" positionY=\"-6000\" positionZ=\"0\" type=\"Working station\" "
      "locked=\"false\"><link point=\"E\"/></location>\n");
  const auto imported = import_opentcs_text(text, "plant.xml");
  const auto& layout = imported.layout;
  const auto kind = [&](const char* id) { return layout.node(*layout.find(id)).kind; };
  EXPECT_EQ(kind("A"), NodeKind::rack);
  EXPECT_EQ(kind("C"), NodeKind::door);  // loads at a location named like a dock
  EXPECT_EQ(kind("D"), NodeKind::charger);
  EXPECT_EQ(kind("E"), NodeKind::halt);  // 'Drill' tells no kind: a warning says so
  EXPECT_EQ(kind("P"), NodeKind::park);
  EXPECT_EQ(layout.node(*layout.find("A")).position, (Point{-24.0, 0.0}));  // negative coordinates are fine
  EXPECT_EQ(layout.resolve("Storage 1"), std::vector<NodeIndex>{*layout.find("A")});
  // Reverse only: a one-way aisle from the destination to the source.
  const auto& reverse = layout.aisle(2);
  EXPECT_EQ(layout.node(reverse.from).id, "D");
  EXPECT_EQ(layout.node(reverse.to).id, "B");
  EXPECT_EQ(reverse.direction, AisleDirection::forward);
  EXPECT_EQ(reverse.max_speed_mps, 0.5);
  EXPECT_DOUBLE_EQ(layout.aisle(0).length_m, 24.0);  // no length: from the positions
  ASSERT_EQ(imported.warnings.size(), 1u);
  EXPECT_NE(imported.warnings[0].message.find("'Drill'"), std::string::npos);

  test::ScratchFolder scratch;
  OpenTcsImportOptions options;
  options.kinds_file = scratch.write("kinds.csv", "point,location,type,kind\n,,Working station,repair\nP,,,halt\n");
  const auto mapped = import_opentcs_text(text, "plant.xml", options);
  EXPECT_EQ(mapped.layout.node(*mapped.layout.find("E")).kind, NodeKind::repair);
  EXPECT_EQ(mapped.layout.node(*mapped.layout.find("P")).kind, NodeKind::halt);
  EXPECT_TRUE(mapped.warnings.empty());
}

TEST(OpenTcsImport, UndrivableShortAndParallelPathsAreWarnings) {
  const auto imported = import_opentcs_text(
      model(point("A", 0, 0) + point("B", 3000, 4000) + path("stopped", "A", "B", 5000, 0, 0) +
            path("short", "A", "B", 4000, 1000, 0) + path("back", "B", "A", 5000, 1000, 0) +
            path("again", "A", "B", 6000, 1000, 0)),
      "plant.xml");
  const auto& layout = imported.layout;
  ASSERT_EQ(layout.aisle_count(), 1u);  // 'short' and 'back' alike: one two-way aisle
  EXPECT_EQ(layout.aisle(0).direction, AisleDirection::both);
  EXPECT_EQ(layout.aisle(0).length_m, 5.0);  // 4000 mm is shorter than the 5 m line
  ASSERT_EQ(imported.warnings.size(), 3u);
  EXPECT_EQ(imported.warnings[0].line, 5u);
  EXPECT_NE(imported.warnings[0].message.find("both 0"), std::string::npos);
  EXPECT_EQ(imported.warnings[1].line, 6u);
  EXPECT_NE(imported.warnings[1].message.find("shorter than the straight line"), std::string::npos);
  EXPECT_EQ(imported.warnings[2].line, 8u);
  EXPECT_NE(imported.warnings[2].message.find("a second path"), std::string::npos);
}

TEST(OpenTcsImport, EveryRefusalNamesItsElementAndLine) {
  const auto lines = refusals(model(
      point("A", 0, 0) + point("A", 1000, 0) + point("B", 0, 0, "REPORT_POSITION") +
      "<point name=\"C\" positionX=\"abc\" positionY=\"0\" positionZ=\"0\" type=\"HALT_POSITION\"/>\n" +
      point("D", 0, 2000) + point("E", 0, 2000) + path("P12", "Point-0099", "A", 1000, 1000, 0) +
      path("loop", "A", "A", 1000, 1000, 0) + path("neg", "A", "D", -5, 1000, 0) + path("same", "D", "E", 0, 1000, 0) +
      "<location name=\"L1\" positionX=\"0\" positionY=\"0\" positionZ=\"0\" type=\"Nope\" locked=\"false\"/>\n"
      "<locationType name=\"T\"/>\n"
      "<location name=\"L2\" positionX=\"0\" positionY=\"0\" positionZ=\"0\" type=\"T\" locked=\"false\">"
      "<link point=\"Z\"/></location>\n"
      "<block name=\"B1\" type=\"ANY\"><member name=\"ghost\"/></block>\n"
      "<vehicle name=\"V\" energyLevelCritical=\"130\" maxVelocity=\"1000\" maxReverseVelocity=\"0\"/>\n"));
  EXPECT_TRUE(has_diagnostic(lines, "plant.xml:4: ", "<point name=\"A\">: duplicate point name 'A' (first on line 3)"));
  EXPECT_TRUE(has_diagnostic(lines, "plant.xml:5: ", "<point name=\"B\">: type 'REPORT_POSITION' is neither"));
  EXPECT_TRUE(has_diagnostic(lines, "plant.xml:6: ", "<point name=\"C\">: positionX 'abc' is not a finite number"));
  EXPECT_TRUE(has_diagnostic(lines, "plant.xml:9: ",
                             "<path name=\"P12\">: sourcePoint 'Point-0099' is not a point of the model"));
  EXPECT_TRUE(has_diagnostic(lines, "plant.xml:10: ", "<path name=\"loop\">: sourcePoint and destinationPoint are both 'A'"));
  EXPECT_TRUE(has_diagnostic(lines, "plant.xml:11: ", "<path name=\"neg\">: length must not be negative, got -5"));
  EXPECT_TRUE(has_diagnostic(lines, "plant.xml:12: ", "<path name=\"same\">: points 'D' and 'E' are at the same position"));
  EXPECT_TRUE(has_diagnostic(lines, "plant.xml:13: ", "<location name=\"L1\">: type 'Nope' is not a location type"));
  EXPECT_TRUE(has_diagnostic(lines, "plant.xml:15: ", "<location name=\"L2\">: <link point=\"Z\">: 'Z' is not a point"));
  EXPECT_TRUE(has_diagnostic(lines, "plant.xml:16: ", "<block name=\"B1\">: type 'ANY' is neither"));
  EXPECT_TRUE(has_diagnostic(lines, "plant.xml:16: ", "<block name=\"B1\">: member 'ghost' is no point, path or location"));
  EXPECT_TRUE(has_diagnostic(lines, "plant.xml:17: ", "<vehicle name=\"V\">: energyLevelCritical 130 is not a percentage"));
  EXPECT_EQ(lines.size(), 12u);
}

TEST(OpenTcsImport, TheFileAsAWholeIsRefusedAtItsLine) {
  EXPECT_TRUE(has_diagnostic(refusals("<?xml version=\"1.0\"?>\n<model version=\"7.0.0\">\n<point name=\"A\">\n</model>\n"),
                             "plant.xml:4: ", "not valid XML"));
  EXPECT_TRUE(has_diagnostic(refusals("<?xml version=\"1.0\"?>\n<layout/>\n"), "plant.xml:2: ",
                             "the root element is <layout>, not <model>"));
  EXPECT_TRUE(has_diagnostic(refusals(model("", "5.0.0")), "plant.xml:2: ",
                             "<model name=\"t\">: model version '5.0.0' is not supported (6.0.0 and 7.0.0 are)"));
  test::ScratchFolder scratch;
  OpenTcsImportOptions options;
  options.kinds_file = scratch.write("kinds.csv", "point,location,type,kind\nA,,,shelf\n,,,rack\n");
  const auto lines = refusals(model(point("A", 0, 0)), options);
  EXPECT_TRUE(has_diagnostic(lines, options.kinds_file + ":2: ", "unknown node kind 'shelf'"));
  EXPECT_TRUE(has_diagnostic(lines, options.kinds_file + ":3: ", "give exactly one of point, location and type"));
}

// The XSD check runs when xmllint (Debian libxml2-utils) is installed.
bool xmllint_accepts(const std::string& file, const std::string& xsd) {
  const std::string command = "xmllint --noout --schema '" + xsd + "' '" + file + "' >/dev/null 2>&1";
  return std::system(command.c_str()) == 0;
}

TEST(OpenTcsExport, ThePaperWarehouseGoesOutValidAndComesBackTheSame) {
  const auto paper = load_layout_folder(kPaper);
  test::ScratchFolder scratch;
  const bool have_xmllint = std::system("command -v xmllint >/dev/null 2>&1") == 0;
  for (const auto version : {OpenTcsVersion::v6_0_0, OpenTcsVersion::v7_0_0}) {
    SCOPED_TRACE(std::string(to_string(version)));
    const auto text = export_opentcs(paper, {version, "paper"});
    const auto file = scratch.write(fmt::format("paper-{}.xml", to_string(version)), text);
    const auto xsd = fmt::format("{}/model-{}.xsd", kStandards, to_string(version));
    if (have_xmllint && std::filesystem::exists(xsd)) {
      EXPECT_TRUE(xmllint_accepts(file, xsd)) << file;
    }
    const auto imported = import_opentcs_file(file);
    EXPECT_EQ(imported.model_version, to_string(version));
    expect_same_graph(paper, imported.layout);
    EXPECT_TRUE(imported.warnings.empty()) << format_diagnostic(imported.warnings.front());
  }
}

TEST(OpenTcsExport, SpeedLimitsLanesAndEveryKindComeBack) {
  Layout layout;
  const NodeKind kinds[] = {NodeKind::waypoint, NodeKind::rack, NodeKind::halt, NodeKind::park,
                            NodeKind::door,     NodeKind::charger, NodeKind::repair};
  for (int k = 0; k < kNodeKindCount; ++k) {
    Node node{fmt::format("n{}", k), kinds[k], {-24.0 + 3.0 * k, -1.5}, {}};
    if (k == 1 || k == 3) node.aliases = {"Home"};  // a rack slot and a park spot share a name
    layout.add_node(node);
  }
  layout.add_aisle({0, 1, 3.0, AisleDirection::both, 0.8, 1});
  layout.add_aisle({1, 2, 4.25, AisleDirection::forward, kNoSpeedLimit, 3});
  layout.add_aisle({2, 3, 3.0, AisleDirection::both, kNoSpeedLimit, 2});
  layout.add_aisle({4, 3, 3.0, AisleDirection::forward, 1.25, 1});
  layout.add_aisle({5, 6, 3.0, AisleDirection::both, kNoSpeedLimit, 1});
  for (const auto version : {OpenTcsVersion::v6_0_0, OpenTcsVersion::v7_0_0}) {
    SCOPED_TRACE(std::string(to_string(version)));
    const auto imported = import_opentcs_text(export_opentcs(layout, {version, "kinds"}), "kinds.xml");
    expect_same_graph(layout, imported.layout);
  }
}

}  // namespace
}  // namespace agvsim
