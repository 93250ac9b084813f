// `agvsim layout import MODEL.xml` / `layout export --format opentcs` as a
// user runs them: openTCS's sample models imported, validated and rendered;
// the paper warehouse through models 6.0.0 and 7.0.0 (valid against
// openTCS's schemas) and back, simulated the same; a folder's traffic zones
// out as blocks and back, and the LIF export saying it has none; refusals on
// stderr with their element and line.
#include "support/cli_runner.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;

using agvsim::testing::quoted;
using agvsim::testing::read_text;

const std::string kStandards = "/work/shared/standards/opentcs";
const std::string kPaper = std::string(AGVSIM_SOURCE_DIR) + "/data/paper";

std::string sample(const std::string& version) { return kStandards + "/PlantModelV" + version + ".sample.xml"; }

bool contains(const std::string& text, const std::string& phrase) { return text.find(phrase) != std::string::npos; }

// The lines of a simulate report that depend on the layout, not on the clock.
std::string outcome(const std::string& report) {
  std::string kept;
  for (const char* label : {"status", "tasks done", "makespan", "total energy", "conflicts", "deadlocks", "waiting"}) {
    const auto at = report.find(label);
    if (at == std::string::npos) continue;
    kept += report.substr(at, report.find('\n', at) - at) + "\n";
  }
  return kept;
}

class OpenTcsCli : public agvsim::testing::CliTest {};

TEST_F(OpenTcsCli, TheSampleModelsImportValidateAndRender) {
  for (const std::string version : {"6", "7"}) {
    SCOPED_TRACE(version);
    if (!fs::exists(sample(version))) GTEST_SKIP() << "no " << sample(version);
    const auto folder = path("sample-" + version);
    const auto imported = agvsim("layout import " + quoted(sample(version)) + " -o " + quoted(folder));
    ASSERT_EQ(imported.exit_code, 0) << imported.err;
    EXPECT_TRUE(contains(imported.out, "15 nodes (halt 14, park 1), 7 aisles (1 two-way, 6 one-way) from 15 points, "
                                       "7 paths, 2 locations; 3 warnings"))
        << imported.out;
    EXPECT_TRUE(contains(imported.out, "--agvs 1 --low-soc 0.25 --target-soc 0.9")) << imported.out;
    EXPECT_TRUE(contains(imported.err, ".sample.xml:141: warning: <location name=\"Location-0002\">")) << imported.err;
    // Block-0002 has no members: it constrains nothing in openTCS either, so
    // leaving it out loses nothing and is no warning (it was a 4th one).
    EXPECT_FALSE(contains(imported.err, "Block-0002")) << imported.err;
    EXPECT_TRUE(contains(read_text(folder + "/opentcs_blocks.csv"), "Block-0001,SINGLE_VEHICLE_ONLY,Point-0013\n"));
    // The sample is openTCS's parser test, not a plant: its one-way paths
    // lead nowhere, so validate finds nodes no park reaches (exit 1).
    const auto validated = agvsim("layout validate " + quoted(sample(version)));
    EXPECT_EQ(validated.exit_code, 1) << validated.out;
    EXPECT_TRUE(contains(validated.out, "nodes: 15 (waypoint 0, rack 0, halt 14, park 1,")) << validated.out;
    EXPECT_TRUE(contains(validated.out, "aisles: 7 (narrow 7, wide 0; one-way 6, two-way 1)")) << validated.out;
    EXPECT_TRUE(contains(validated.err, ".sample.xml:3: node 'Point-0001' cannot be reached from any park"))
        << validated.err;
    const auto map = path("sample-" + version + ".svg");
    const auto rendered = agvsim("layout render " + quoted(sample(version)) + " -o " + quoted(map));
    ASSERT_EQ(rendered.exit_code, 0) << rendered.err;
    EXPECT_TRUE(contains(read_text(map), "<svg"));
  }
}

TEST_F(OpenTcsCli, TheSampleSimulatesWithKindsGiven) {
  if (!fs::exists(sample("7"))) GTEST_SKIP() << "no " << sample("7");
  const auto kinds = path("kinds.csv");
  std::ofstream(kinds) << "point,location,type,kind\n,,LType-0001,rack\nPoint-0014,,,door\nPoint-0015,,,halt\n";
  const auto folder = path("sample");
  const auto imported = agvsim("layout import " + quoted(sample("7")) + " -o " + quoted(folder) + " --kinds " + quoted(kinds));
  ASSERT_EQ(imported.exit_code, 0) << imported.err;
  EXPECT_TRUE(contains(imported.out, "15 nodes (rack 1, halt 13, door 1)")) << imported.out;
  const auto tasks = path("tasks.csv");
  std::ofstream(tasks) << "id,type,load,unload\nt1,transported,Location-0001,Point-0014\n";
  const auto simulated = agvsim("simulate --layout " + quoted(folder) + " --tasks " + quoted(tasks));
  ASSERT_EQ(simulated.exit_code, 0) << simulated.out << simulated.err;
  EXPECT_TRUE(contains(simulated.out, "tasks done       1 / 1")) << simulated.out;
}

TEST_F(OpenTcsCli, ThePaperWarehouseGoesThroughBothVersionsAndSimulatesTheSame) {
  const auto baseline = agvsim("simulate --layout " + quoted(kPaper) + " --tasks " + quoted(kPaper + "/tasks.csv"));
  ASSERT_EQ(baseline.exit_code, 0) << baseline.err;
  const bool have_xmllint = std::system("command -v xmllint >/dev/null 2>&1") == 0;
  for (const std::string version : {"6.0.0", "7.0.0"}) {
    SCOPED_TRACE(version);
    const auto file = path("paper-" + version + ".xml");
    const auto exported = agvsim("layout export " + quoted(kPaper) + " --format opentcs --opentcs-version " + version +
                                 " -o " + quoted(file));
    ASSERT_EQ(exported.exit_code, 0) << exported.err;
    EXPECT_TRUE(contains(exported.out, "520 points, 561 paths, 344 locations")) << exported.out;
    EXPECT_TRUE(contains(exported.out, "40 obstacles and the outline not exported")) << exported.out;
    const auto xsd = kStandards + "/model-" + version + ".xsd";
    if (have_xmllint && fs::exists(xsd)) {
      EXPECT_EQ(shell("xmllint --noout --schema " + quoted(xsd) + " " + quoted(file)).exit_code, 0);
    }
    const auto folder = path("paper-" + version);
    const auto imported = agvsim("layout import " + quoted(file) + " -o " + quoted(folder));
    ASSERT_EQ(imported.exit_code, 0) << imported.err;
    EXPECT_TRUE(imported.err.empty()) << imported.err;
    EXPECT_EQ(read_text(folder + "/nodes.csv"), read_text(kPaper + "/nodes.csv"));
    EXPECT_EQ(read_text(folder + "/edges.csv"), read_text(kPaper + "/edges.csv"));
    const auto simulated = agvsim("simulate --layout " + quoted(file) + " --tasks " + quoted(kPaper + "/tasks.csv"));
    ASSERT_EQ(simulated.exit_code, 0) << simulated.err;
    EXPECT_EQ(outcome(simulated.out), outcome(baseline.out));
    EXPECT_FALSE(outcome(simulated.out).empty());
  }
}

// A corridor a - b - c - d with a park spot at each end; a zone of each rule.
const char* const kZonedModel =
    "<?xml version=\"1.0\"?>\n<model version=\"7.0.0\" name=\"t\">\n"
    "<point name=\"P1\" positionX=\"-2000\" positionY=\"0\" positionZ=\"0\" type=\"PARK_POSITION\"/>\n"
    "<point name=\"a\" positionX=\"0\" positionY=\"0\" positionZ=\"0\" type=\"HALT_POSITION\"/>\n"
    "<point name=\"b\" positionX=\"2000\" positionY=\"0\" positionZ=\"0\" type=\"HALT_POSITION\"/>\n"
    "<point name=\"c\" positionX=\"4000\" positionY=\"0\" positionZ=\"0\" type=\"HALT_POSITION\"/>\n"
    "<point name=\"d\" positionX=\"6000\" positionY=\"0\" positionZ=\"0\" type=\"HALT_POSITION\"/>\n"
    "<point name=\"P2\" positionX=\"8000\" positionY=\"0\" positionZ=\"0\" type=\"PARK_POSITION\"/>\n"
    "<path name=\"p1\" sourcePoint=\"P1\" destinationPoint=\"a\" maxVelocity=\"1000\" maxReverseVelocity=\"1000\"/>\n"
    "<path name=\"ab\" sourcePoint=\"a\" destinationPoint=\"b\" maxVelocity=\"1000\" maxReverseVelocity=\"1000\"/>\n"
    "<path name=\"bc\" sourcePoint=\"b\" destinationPoint=\"c\" maxVelocity=\"1000\" maxReverseVelocity=\"1000\"/>\n"
    "<path name=\"cd\" sourcePoint=\"c\" destinationPoint=\"d\" maxVelocity=\"1000\" maxReverseVelocity=\"1000\"/>\n"
    "<path name=\"p2\" sourcePoint=\"d\" destinationPoint=\"P2\" maxVelocity=\"1000\" maxReverseVelocity=\"1000\"/>\n"
    "<block name=\"mid\" type=\"SINGLE_VEHICLE_ONLY\"><member name=\"b\"/><member name=\"bc\"/></block>\n"
    "<block name=\"end\" type=\"SAME_DIRECTION_ONLY\"><member name=\"cd\"/><member name=\"d\"/></block>\n"
    "</model>\n";

TEST_F(OpenTcsCli, AFoldersZonesGoOutAsBlocksAndComeBackTheSame) {
  const auto model = path("zoned.xml");
  std::ofstream(model) << kZonedModel;
  const auto folder = path("zoned");
  ASSERT_EQ(agvsim("layout import " + quoted(model) + " -o " + quoted(folder)).exit_code, 0);
  const auto zones = read_text(folder + "/zones.csv");
  ASSERT_TRUE(contains(zones, "mid,single_vehicle,b,,\n")) << zones;
  const bool have_xmllint = std::system("command -v xmllint >/dev/null 2>&1") == 0;
  for (const std::string version : {"6.0.0", "7.0.0"}) {
    SCOPED_TRACE(version);
    const auto file = path("zoned-" + version + ".xml");
    const auto exported = agvsim("layout export " + quoted(folder) + " --format opentcs --opentcs-version " + version +
                                 " -o " + quoted(file));
    ASSERT_EQ(exported.exit_code, 0) << exported.err;
    EXPECT_TRUE(contains(exported.out, "traffic zones: 2 as blocks")) << exported.out;
    EXPECT_TRUE(contains(read_text(file), "<block name=\"mid\" type=\"SINGLE_VEHICLE_ONLY\">")) << read_text(file);
    const auto xsd = kStandards + "/model-" + version + ".xsd";
    if (have_xmllint && fs::exists(xsd)) {
      EXPECT_EQ(shell("xmllint --noout --schema " + quoted(xsd) + " " + quoted(file)).exit_code, 0);
    }
    const auto again = path("again-" + version);
    const auto imported = agvsim("layout import " + quoted(file) + " -o " + quoted(again));
    ASSERT_EQ(imported.exit_code, 0) << imported.err;
    EXPECT_TRUE(imported.err.empty()) << imported.err;
    // The exported paths are named "b --- c": the same aisles, written by their ends.
    EXPECT_EQ(read_text(again + "/zones.csv"), zones);
  }
}

TEST_F(OpenTcsCli, LifExportSaysItLeavesTheZonesOut) {
  const auto model = path("zoned.xml");
  std::ofstream(model) << kZonedModel;
  const auto folder = path("zoned");
  ASSERT_EQ(agvsim("layout import " + quoted(model) + " -o " + quoted(folder)).exit_code, 0);
  const auto exported = agvsim("layout export " + quoted(folder) + " --format lif -o " + quoted(path("z.lif.json")));
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  EXPECT_TRUE(contains(exported.err, "note: LIF has no traffic zones: 2 zones of")) << exported.err;
  const auto plain = agvsim("layout export " + quoted(kPaper) + " --format lif -o " + quoted(path("p.lif.json")));
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_FALSE(contains(plain.err, "traffic zones")) << plain.err;
}

TEST_F(OpenTcsCli, RefusalsNameTheElementAndLine) {
  const auto model = path("plant.xml");
  std::ofstream(model) << "<?xml version=\"1.0\"?>\n<model version=\"7.0.0\" name=\"t\">\n"
                          "<point name=\"A\" positionX=\"0\" positionY=\"0\" positionZ=\"0\" type=\"HALT_POSITION\"/>\n"
                          "<path name=\"P12\" sourcePoint=\"Point-0099\" destinationPoint=\"A\" length=\"1000\" "
                          "maxVelocity=\"1000\" maxReverseVelocity=\"0\" locked=\"false\"/>\n</model>\n";
  const auto imported = agvsim("layout import " + quoted(model) + " -o " + quoted(path("out")));
  EXPECT_EQ(imported.exit_code, 1);
  EXPECT_TRUE(contains(imported.err, model + ":4: <path name=\"P12\">: sourcePoint 'Point-0099' is not a point of the model"))
      << imported.err;
  EXPECT_FALSE(fs::exists(path("out/nodes.csv")));
  const auto usage = agvsim("layout export " + quoted(kPaper) + " --format opentcs --opentcs-version 8.0.0 -o " +
                            quoted(path("x.xml")));
  EXPECT_EQ(usage.exit_code, 2);
  EXPECT_FALSE(fs::exists(path("x.xml")));
}

}  // namespace
