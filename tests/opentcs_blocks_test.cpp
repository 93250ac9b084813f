// openTCS blocks as traffic zones: a model's blocks become the zones the
// safety layer enforces (a point as its node, a path as its aisle, a
// location as its linked points), a run on the model keeps them; zones.csv
// carries them in a layout folder (round trip, refusals at their line);
// openTCS names with control characters are refused; `layout import` of a
// model writes zones.csv and refuses the LIF-only options; zones go out as
// blocks (valid against the XSDs) and come back the same.
#include "io_test_files.hpp"
#include "support/cli_runner.hpp"
#include "support/scenario_builder.hpp"

#include "agvsim/core/trace_check.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/opentcs_io.hpp"
#include "agvsim/io/zones_io.hpp"
#include "agvsim/policies/shortest_policy.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace agvsim {
namespace {

using test::diagnostics_of;
using test::has_diagnostic;
using test::ScratchFolder;

const std::string kStandards = "/work/shared/standards/opentcs";

std::string model(const std::string& body) {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<model version=\"7.0.0\" name=\"t\">\n" + body + "</model>\n";
}

std::string point(const std::string& name, long x_mm, long y_mm, const std::string& type = "HALT_POSITION") {
  return fmt::format("<point name=\"{}\" positionX=\"{}\" positionY=\"{}\" positionZ=\"0\" type=\"{}\"/>\n", name, x_mm,
                     y_mm, type);
}

// A path both ways, named as the openTCS editor names them.
std::string path(const std::string& from, const std::string& to) {
  return fmt::format("<path name=\"{0} --- {1}\" sourcePoint=\"{0}\" destinationPoint=\"{1}\" maxVelocity=\"1000\" "
                     "maxReverseVelocity=\"1000\"/>\n",
                     from, to);
}

// A crossing at c of a west-east and a south-north way, park spots at the
// west and south ends; the block holds the crossing and its four neighbours.
std::string crossing_model(const std::string& block_type) {
  std::string body = point("c", 0, 0);
  std::string paths;
  for (const auto& [arm, dx, dy] : {std::tuple{"w", -1, 0}, std::tuple{"e", 1, 0}, std::tuple{"s", 0, -1},
                                    std::tuple{"n", 0, 1}}) {
    const std::string a = arm;
    body += point(a + "1", 2000L * dx, 2000L * dy) + point(a + "2", 4000L * dx, 4000L * dy);
    paths += path("c", a + "1") + path(a + "1", a + "2");
  }
  body += point("P1", -6000, 0, "PARK_POSITION") + point("P2", 0, -6000, "PARK_POSITION");
  paths += path("P1", "w2") + path("P2", "s2");
  std::string block = fmt::format("<block name=\"X\" type=\"{}\">", block_type);
  for (const char* member : {"c", "w1", "e1", "s1", "n1"}) block += fmt::format("<member name=\"{}\"/>", member);
  return model(body + paths + block + "</block>\n");
}

TEST(OpenTcsBlocks, PointsPathsAndLocationsBecomeTheZoneMembers) {
  const std::string text = model(
      point("A", 0, 0) + point("B", 2000, 0) + point("C", 4000, 0) + point("D", 6000, 0) + path("A", "B") +
      path("B", "C") + path("C", "D") +
      "<locationType name=\"T\"/>\n"
      "<location name=\"L\" positionX=\"4000\" positionY=\"1000\" positionZ=\"0\" type=\"T\"><link point=\"C\"/>"
      "</location>\n"
      "<block name=\"one\" type=\"SINGLE_VEHICLE_ONLY\"><member name=\"B\"/><member name=\"A --- B\"/>"
      "<member name=\"L\"/><member name=\"C\"/></block>\n"
      "<block name=\"way\" type=\"SAME_DIRECTION_ONLY\"><member name=\"C --- D\"/></block>\n"
      "<block name=\"empty\" type=\"SAME_DIRECTION_ONLY\"/>\n");
  const auto imported = import_opentcs_text(text, "plant.xml");
  const Layout& layout = imported.layout;
  ASSERT_EQ(imported.zones.size(), 2u) << "a block without members gives no zone";
  const TrafficZone& one = imported.zones[0];
  EXPECT_EQ(one.id, "one");
  EXPECT_EQ(one.rule, ZoneRule::single_vehicle);
  EXPECT_EQ(one.nodes, (std::vector<NodeIndex>{*layout.find("B"), *layout.find("C")})) << "L is C's location: once";
  ASSERT_EQ(one.aisles.size(), 1u);
  EXPECT_EQ(one.aisles[0], layout.arc_between(*layout.find("A"), *layout.find("B"))->aisle);
  const TrafficZone& way = imported.zones[1];
  EXPECT_EQ(way.rule, ZoneRule::same_direction);
  EXPECT_TRUE(way.nodes.empty());
  EXPECT_EQ(way.aisles, std::vector<AisleIndex>{layout.arc_between(*layout.find("C"), *layout.find("D"))->aisle});
  EXPECT_TRUE(imported.warnings.empty()) << imported.warnings.front().message;
}

TEST(OpenTcsBlocks, TheSampleModelsSingleVehicleBlockIsAZone) {
  const std::string sample = kStandards + "/PlantModelV7.sample.xml";
  if (!std::filesystem::exists(sample)) GTEST_SKIP() << "no " << sample;
  const auto imported = import_opentcs_file(sample);
  const Layout& layout = imported.layout;
  ASSERT_EQ(imported.zones.size(), 1u) << "Block-0002 has no members";
  const TrafficZone& zone = imported.zones[0];
  EXPECT_EQ(zone.id, "Block-0001");
  EXPECT_EQ(zone.nodes, std::vector<NodeIndex>{*layout.find("Point-0013")}) << "Location-0001 links Point-0013";
  ASSERT_EQ(zone.aisles.size(), 1u);
  EXPECT_EQ(zone.aisles[0], layout.arc_between(*layout.find("Point-0013"), *layout.find("Point-0014"))->aisle);
}

TEST(OpenTcsBlocks, ARunOnTheModelKeepsItsSingleVehicleBlock) {
  const auto imported = import_opentcs_text(crossing_model("SINGLE_VEHICLE_ONLY"), "plant.xml");
  testing::ScenarioBuilder s;
  s.layout = imported.layout;
  s.task("w2", "e2").task("s2", "n2");
  SimulationConfig config;
  config.zones = imported.zones;
  ShortestPolicy policy(s.layout);
  const auto zoned = testing::run_scenario(s, policy, config);
  EXPECT_EQ(zoned.result.status, RunStatus::completed);
  EXPECT_EQ(zoned.result.tasks_completed, 2u);
  const auto violations = validate(s.layout, zoned.trace, imported.zones);
  EXPECT_TRUE(violations.empty()) << violations.front().what;
  ShortestPolicy free_policy(s.layout);
  const auto free = testing::run_scenario(s, free_policy);
  EXPECT_FALSE(validate(s.layout, free.trace, imported.zones).empty()) << "without the block both cross at once";
}

TEST(OpenTcsBlocks, NamesWithControlCharactersAreRefusedAtTheirElement) {
  const std::string text = model(point("P&#7;1", 0, 0) + point("Q", 2000, 0) +
                                 "<path name=\"Q\x01R\" sourcePoint=\"Q\" destinationPoint=\"Q\" maxVelocity=\"1\" "
                                 "maxReverseVelocity=\"0\"/>\n"
                                 "<vehicle name=\"V&#127;\"/>\n"
                                 "<block name=\"B&#27;\" type=\"SINGLE_VEHICLE_ONLY\"/>\n");
  const auto lines = diagnostics_of([&] { import_opentcs_text(text, "plant.xml"); });
  EXPECT_TRUE(has_diagnostic(lines, "plant.xml:3: ",
                             "<point name=\"P\\u00071\">: the name holds a control character (U+0007)"));
  EXPECT_TRUE(has_diagnostic(lines, "plant.xml:5: ",
                             "<path name=\"Q\\u0001R\">: the name holds a control character (U+0001)"));
  EXPECT_TRUE(has_diagnostic(lines, "plant.xml:6: ",
                             "<vehicle name=\"V\\u007F\">: the name holds a control character (U+007F)"));
  EXPECT_TRUE(has_diagnostic(lines, "plant.xml:7: ",
                             "<block name=\"B\\u001B\">: the name holds a control character (U+001B)"));
  for (const auto& line : lines) {
    for (const char c : line) EXPECT_FALSE(static_cast<unsigned char>(c) < 0x20 || c == 0x7F) << line;
  }
}

// A line A - B - C - D with the zones of every kind of member.
Layout line_layout() {
  Layout layout;
  for (int i = 0; i < 4; ++i) layout.add_node(Node{std::string(1, static_cast<char>('A' + i)), NodeKind::waypoint, {2.0 * i, 0.0}, {}});
  for (NodeIndex i = 0; i + 1 < 4; ++i) layout.add_aisle(Aisle{i, i + 1, 2.0, AisleDirection::both, kNoSpeedLimit, 1});
  layout.add_aisle(Aisle{3, 0, 6.0, AisleDirection::forward, kNoSpeedLimit, 1});  // one way back, D to A
  return layout;
}

TEST(ZonesCsv, WrittenZonesReadBackTheSame) {
  ScratchFolder dir;
  const Layout layout = line_layout();
  const std::vector<TrafficZone> zones = {TrafficZone{"one, with a comma", ZoneRule::single_vehicle, {1, 2}, {0}},
                                          TrafficZone{"way", ZoneRule::same_direction, {}, {3, 2}}};
  write_layout_folder(layout, dir.path());
  write_zones_file(layout, zones, dir.path());
  const auto read = read_zones_file(dir.path(kZonesFileName), layout);
  ASSERT_EQ(read.size(), zones.size());
  for (std::size_t z = 0; z < zones.size(); ++z) {
    EXPECT_EQ(read[z].id, zones[z].id);
    EXPECT_EQ(read[z].rule, zones[z].rule);
    EXPECT_EQ(read[z].nodes, zones[z].nodes);
    EXPECT_EQ(read[z].aisles, zones[z].aisles);
  }
  std::vector<TrafficZone> loaded;
  load_layout_with_zones(dir.path(), loaded);
  EXPECT_EQ(loaded.size(), 2u);
  write_zones_file(layout, {}, dir.path());
  EXPECT_FALSE(std::filesystem::exists(dir.path(kZonesFileName))) << "no zones: a stale file goes";
  load_layout_with_zones(dir.path(), loaded);
  EXPECT_TRUE(loaded.empty());
}

TEST(ZonesCsv, EveryRefusalNamesItsLine) {
  ScratchFolder dir;
  const Layout layout = line_layout();
  write_layout_folder(layout, dir.path());
  const std::string file = dir.write(kZonesFileName,
                                     "zone,rule,node,from,to\n"
                                     "Z,single_vehicle,B,,\n"       // 2: fine
                                     "Z,one_at_a_time,C,,\n"        // 3
                                     "Z,same_direction,C,,\n"       // 4
                                     "Z,single_vehicle,nowhere,,\n" // 5
                                     "Z,single_vehicle,C,A,B\n"     // 6
                                     "Z,single_vehicle,,,\n"        // 7
                                     "Z,single_vehicle,,A,C\n"      // 8
                                     "Z,single_vehicle,B,,\n"       // 9
                                     "Z,single_vehicle,,A,\n"       // 10
                                     "Z\x07,single_vehicle,B,,\n"   // 11
                                     "W,same_direction,,A,D\n");    // 12: fine, against the one-way aisle
  const auto lines = diagnostics_of([&] { read_zones_file(file, layout); });
  const std::string at = file + ":";
  EXPECT_TRUE(has_diagnostic(lines, at + "3: ", "rule 'one_at_a_time' is neither single_vehicle nor same_direction"));
  EXPECT_TRUE(has_diagnostic(lines, at + "4: ", "zone 'Z' is single_vehicle (line 2), not same_direction"));
  EXPECT_TRUE(has_diagnostic(lines, at + "5: ", "node names an unknown node 'nowhere'"));
  EXPECT_TRUE(has_diagnostic(lines, at + "6: ", "a row names a node or an aisle (from,to), not both"));
  EXPECT_TRUE(has_diagnostic(lines, at + "7: ", "a row names a member"));
  EXPECT_TRUE(has_diagnostic(lines, at + "8: ", "no aisle joins 'A' and 'C'"));
  EXPECT_TRUE(has_diagnostic(lines, at + "9: ", "node 'B' is in zone 'Z' already (line 2)"));
  EXPECT_TRUE(has_diagnostic(lines, at + "10: ", "to"));
  EXPECT_TRUE(has_diagnostic(lines, at + "11: ", "zone holds control character 0x07"));
  EXPECT_EQ(lines.size(), 9u);
  // The folder with it is refused as a whole, like one with a bad edges.csv.
  EXPECT_FALSE(diagnostics_of([&] { load_layout(dir.path()); }).empty());
}

// A zone by what names it in any layout: its rule, node ids and aisle ends.
struct ZoneByNames {
  std::string id;
  ZoneRule rule;
  std::set<std::string> nodes;
  std::set<std::pair<std::string, std::string>> aisles;
  bool operator==(const ZoneByNames&) const = default;
};

std::vector<ZoneByNames> by_names(const Layout& layout, const std::vector<TrafficZone>& zones) {
  std::vector<ZoneByNames> out;
  for (const TrafficZone& zone : zones) {
    ZoneByNames named{zone.id, zone.rule, {}, {}};
    for (NodeIndex n : zone.nodes) named.nodes.insert(layout.node(n).id);
    for (AisleIndex a : zone.aisles) {
      named.aisles.emplace(layout.node(layout.aisle(a).from).id, layout.node(layout.aisle(a).to).id);
    }
    out.push_back(std::move(named));
  }
  return out;
}

bool xmllint_accepts(const std::string& file, const std::string& xsd) {
  return std::system(("xmllint --noout --schema '" + xsd + "' '" + file + "' >/dev/null 2>&1").c_str()) == 0;
}

TEST(OpenTcsBlocks, ZonesGoOutAsValidBlocksAndComeBackTheSame) {
  // Every kind of member: points, a two-way path, a location (its point),
  // and a one-way path.
  const std::string text = model(
      point("A", 0, 0) + point("B", 2000, 0) + point("C", 4000, 0) + point("D", 6000, 0) + path("A", "B") +
      path("B", "C") + path("C", "D") +
      "<path name=\"back\" sourcePoint=\"D\" destinationPoint=\"A\" maxVelocity=\"1000\" "
      "maxReverseVelocity=\"0\"/>\n"
      "<locationType name=\"T\"/>\n"
      "<location name=\"L\" positionX=\"4000\" positionY=\"1000\" positionZ=\"0\" type=\"T\"><link point=\"C\"/>"
      "</location>\n"
      "<block name=\"one\" type=\"SINGLE_VEHICLE_ONLY\"><member name=\"B\"/><member name=\"A --- B\"/>"
      "<member name=\"L\"/></block>\n"
      "<block name=\"way\" type=\"SAME_DIRECTION_ONLY\"><member name=\"C --- D\"/><member name=\"back\"/>"
      "<member name=\"D\"/></block>\n");
  const auto first = import_opentcs_text(text, "plant.xml");
  ASSERT_EQ(first.zones.size(), 2u);
  const auto expected = by_names(first.layout, first.zones);
  ScratchFolder scratch;
  const bool have_xmllint = std::system("command -v xmllint >/dev/null 2>&1") == 0;
  for (const auto version : {OpenTcsVersion::v6_0_0, OpenTcsVersion::v7_0_0}) {
    SCOPED_TRACE(std::string(to_string(version)));
    OpenTcsExportOptions options{version, "zoned", first.zones};
    const auto exported = export_opentcs(first.layout, options);
    EXPECT_NE(exported.find("<block name=\"one\" type=\"SINGLE_VEHICLE_ONLY\">"), std::string::npos) << exported;
    EXPECT_NE(exported.find("<block name=\"way\" type=\"SAME_DIRECTION_ONLY\">"), std::string::npos) << exported;
    const auto file = scratch.write(fmt::format("zoned-{}.xml", to_string(version)), exported);
    const auto xsd = fmt::format("{}/model-{}.xsd", kStandards, to_string(version));
    if (have_xmllint && std::filesystem::exists(xsd)) {
      EXPECT_TRUE(xmllint_accepts(file, xsd)) << file;
    }
    const auto again = import_opentcs_file(file);
    EXPECT_TRUE(again.warnings.empty()) << again.warnings.front().message;
    EXPECT_EQ(by_names(again.layout, again.zones), expected);
  }
  EXPECT_EQ(export_opentcs(first.layout).find("<block"), std::string::npos) << "no zones, no blocks";
}

TEST(OpenTcsBlocks, AZoneNamedLikeAPointGetsANameOfItsOwn) {
  // openTCS names are unique across all elements of a model.
  const Layout layout = line_layout();
  OpenTcsExportOptions options;
  options.zones = {TrafficZone{"B", ZoneRule::single_vehicle, {1}, {}}};
  const auto imported = import_opentcs_text(export_opentcs(layout, options), "plant.xml");
  ASSERT_EQ(imported.zones.size(), 1u);
  EXPECT_EQ(imported.zones[0].id, "B (2)");
  EXPECT_EQ(imported.zones[0].nodes, std::vector<NodeIndex>{*imported.layout.find("B")});
}

class OpenTcsBlocksCli : public testing::CliTest {};

TEST_F(OpenTcsBlocksCli, ImportWritesZonesCsvAndSimulateKeepsTheBlock) {
  const auto model_file = write("crossing.xml", crossing_model("SINGLE_VEHICLE_ONLY"));
  const auto folder = path("crossing");
  const auto imported = agvsim("layout import " + testing::quoted(model_file) + " -o " + testing::quoted(folder));
  ASSERT_EQ(imported.exit_code, 0) << imported.err;
  EXPECT_NE(imported.out.find("as 1 traffic zone in zones.csv (1 single_vehicle, 0 same_direction)"),
            std::string::npos)
      << imported.out;
  EXPECT_EQ(testing::read_text(folder + "/zones.csv"),
            "zone,rule,node,from,to\nX,single_vehicle,c,,\nX,single_vehicle,w1,,\nX,single_vehicle,e1,,\n"
            "X,single_vehicle,s1,,\nX,single_vehicle,n1,,\n");
  const auto tasks = write("tasks.csv", "id,type,load,unload,release_s,agv\n1,delivered,w2,e2,0,1\n2,delivered,s2,n2,0,2\n");
  for (const std::string& layout : {folder, model_file}) {
    SCOPED_TRACE(layout);
    const auto run = agvsim("simulate --layout " + testing::quoted(layout) + " --tasks " + testing::quoted(tasks) +
                            " --policy shortest");
    EXPECT_EQ(run.exit_code, 0) << run.err;
    EXPECT_NE(run.out.find("no collisions"), std::string::npos) << run.out;
  }
}

TEST_F(OpenTcsBlocksCli, LifOnlyOptionsAreRefusedWithAPlantModel) {
  const auto model_file = write("crossing.xml", crossing_model("SAME_DIRECTION_ONLY"));
  for (const std::string option : {"--layout-id L1", "--robot-type acme.one"}) {
    SCOPED_TRACE(option);
    const auto run = agvsim("layout import " + testing::quoted(model_file) + " -o " + testing::quoted(path("out")) +
                            " " + option);
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_NE(run.err.find("applies to LIF files only"), std::string::npos) << run.err;
    EXPECT_FALSE(std::filesystem::exists(path("out")));
  }
}

}  // namespace
}  // namespace agvsim
