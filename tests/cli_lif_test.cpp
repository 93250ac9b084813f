// `agvsim layout import` / `layout export --format lif` as a user runs them:
// the paper warehouse through LIF 1.0.0 (valid against the specification's
// schema) and 2.0.0 and back, simulated the same; imported files validated
// and rendered; refusals on stderr with their JSON pointers.
#include "lif_test_support.hpp"
#include "support/cli_runner.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace {

namespace fs = std::filesystem;

using agvsim::testing::quoted;
using agvsim::testing::read_text;

const std::string kSource = AGVSIM_SOURCE_DIR;
const std::string kPaper = kSource + "/data/paper";
const std::string kHall = std::string(AGVSIM_TEST_DATA_DIR) + "/lif/two_halls.lif.json";
const std::string kHallKinds = std::string(AGVSIM_TEST_DATA_DIR) + "/lif/two_halls_kinds.csv";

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

class LifCli : public agvsim::testing::CliTest {};

TEST_F(LifCli, ThePaperWarehouseGoesThroughBothVersionsAndSimulatesTheSame) {
  const auto baseline = agvsim("simulate --layout " + quoted(kPaper) + " --tasks " + quoted(kPaper + "/tasks.csv"));
  ASSERT_EQ(baseline.exit_code, 0) << baseline.err;
  for (const std::string version : {"1.0.0", "2.0.0"}) {
    SCOPED_TRACE(version);
    const auto file = path("paper-" + version + ".lif.json");
    const auto exported =
        agvsim("layout export " + quoted(kPaper) + " --format lif --lif-version " + version + " -o " + quoted(file));
    ASSERT_EQ(exported.exit_code, 0) << exported.err;
    EXPECT_NE(exported.out.find("520 nodes, 1027 edges from 561 aisles"), std::string::npos) << exported.out;
    EXPECT_NE(exported.out.find("40 obstacles and the outline not exported"), std::string::npos) << exported.out;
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

TEST_F(LifCli, TheVersion1ExportIsValidAgainstTheSpecificationsSchema) {
  const std::string schema = agvsim::test::lif_spec_folder() + "/LIF.schema";
  if (!fs::exists(schema)) GTEST_SKIP() << "no " << schema;
  if (std::system("python3 -c 'import jsonschema' >/dev/null 2>&1") != 0) GTEST_SKIP() << "no python3 jsonschema";
  const auto validate = [&](const std::string& file) {
    return shell("python3 -c " +
                 quoted("import jsonschema, json, sys; jsonschema.validate(json.load(open(sys.argv[1])), "
                        "json.load(open(sys.argv[2])))") +
                 " " + quoted(file) + " " + quoted(schema));
  };
  ASSERT_EQ(agvsim("layout export " + quoted(kPaper) + " --format lif -o " + quoted(path("paper.lif.json"))).exit_code, 0);
  const auto paper = validate(path("paper.lif.json"));
  EXPECT_EQ(paper.exit_code, 0) << paper.err;
  // Curves (trajectories), speed limits and lanes too: the hall, imported and exported again.
  ASSERT_EQ(agvsim("layout import " + quoted(kHall) + " --layout-id ground --robot-type Acme.Runner --kinds " +
                   quoted(kHallKinds) + " -o " + quoted(path("hall")))
                .exit_code,
            0);
  ASSERT_EQ(agvsim("layout export " + quoted(path("hall")) + " --format lif -o " + quoted(path("hall.lif.json"))).exit_code, 0);
  const auto hall = validate(path("hall.lif.json"));
  EXPECT_EQ(hall.exit_code, 0) << hall.err;
}

TEST_F(LifCli, AnImportedLayoutValidatesAndRenders) {
  const auto imported = agvsim("layout import " + quoted(kHall) + " --layout-id ground --robot-type Acme.Runner --kinds " +
                               quoted(kHallKinds) + " -o " + quoted(path("hall")));
  ASSERT_EQ(imported.exit_code, 0) << imported.err;
  EXPECT_NE(imported.out.find("(LIF 2.0.0, layout 'A-main', 'A-east', robot type 'Acme.Runner'): 9 nodes"),
            std::string::npos)
      << imported.out;
  // The edge to the mezzanine is left out, said on stderr at its line.
  EXPECT_NE(imported.err.find("warning: /origins/0/layouts/0/edges/15/endNodeId: edge 'J3-M1'"), std::string::npos)
      << imported.err;
  const auto validated = agvsim("layout validate " + quoted(path("hall")));
  EXPECT_EQ(validated.exit_code, 0) << validated.out << validated.err;
  const auto rendered = agvsim("layout render " + quoted(path("hall")) + " -o " + quoted(path("hall.svg")));
  EXPECT_EQ(rendered.exit_code, 0) << rendered.err;
  EXPECT_NE(read_text(path("hall.svg")).find("<svg"), std::string::npos);
}

TEST_F(LifCli, ALifFileIsALayoutPathWhereverOneIsRead) {
  const auto example = agvsim::test::lif_example("10.13");
  if (!example) GTEST_SKIP() << "LIF.md not found";
  const auto file = write("charging.lif.json", *example);
  const auto validated = agvsim("layout validate " + quoted(file));
  EXPECT_EQ(validated.exit_code, 0) << validated.out << validated.err;
  EXPECT_NE(validated.out.find("nodes: 2 ("), std::string::npos) << validated.out;
  EXPECT_NE(validated.out.find("charger 1"), std::string::npos) << validated.out;
  EXPECT_EQ(agvsim("layout render " + quoted(file) + " -o " + quoted(path("charging.svg"))).exit_code, 0);
}

TEST_F(LifCli, RefusalsNameTheJsonPointerAndLeaveNothingBehind) {
  const auto several = agvsim("layout import " + quoted(kHall) + " -o " + quoted(path("out")));
  EXPECT_EQ(several.exit_code, 1);
  EXPECT_NE(several.err.find("/origins: 4 layouts: 'A-main' (level 'ground', origin 'hall-A')"), std::string::npos)
      << several.err;
  EXPECT_FALSE(fs::exists(path("out")));
  const auto typeless = agvsim("layout import " + quoted(kHall) + " --layout-id A-main -o " + quoted(path("out")));
  EXPECT_EQ(typeless.exit_code, 1);
  EXPECT_NE(typeless.err.find("2 robot types: 'Acme.Runner', 'Acme.Lifter'; choose one with --robot-type"),
            std::string::npos)
      << typeless.err;
  const auto bad = write("bad.lif.json", R"({"metaInformation": {"lifVersion": "1.0.0"}, "layouts": [
  {"layoutId": "L", "nodes": [], "edges": [{"edgeId": "E", "startNodeId": "N9", "endNodeId": "N9",
    "vehicleTypeEdgeProperties": [{"vehicleTypeId": "T", "rotationAllowed": true}]}]}]}
)");
  const auto refused = agvsim("layout validate " + quoted(bad));
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.err.find(bad + ":2: /layouts/0/edges/0/startNodeId: unknown node 'N9'"), std::string::npos)
      << refused.err;
  EXPECT_EQ(agvsim("layout export " + quoted(kPaper) + " --format svg -o " + quoted(path("x"))).exit_code, 2);
  EXPECT_EQ(agvsim("layout export " + quoted(kPaper) + " --format lif --lif-version 1.1.0 -o " + quoted(path("x"))).exit_code, 2);
  EXPECT_FALSE(fs::exists(path("x")));
}

}  // namespace
