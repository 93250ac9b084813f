// The LIF and LoRR readers refuse a control character (U+0000-U+001F,
// U+007F) in what becomes an id or a printed name, as the CSV readers do
// (issues 16 and 18): named by its JSON pointer, never echoed.
#include "agvsim/io/lif_io.hpp"
#include "agvsim/io/lorr_io.hpp"

#include "io_test_files.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>

namespace agvsim {
namespace {

using test::diagnostics_of;
using test::has_diagnostic;

const std::string kLorr = std::string(AGVSIM_TEST_DATA_DIR) + "/lorr";

// LIF 1.0.0: nodes N1 and N2, edge E1 between them, station S1 at N2; each
// id in JSON text, so a test can put "\u0007" into any of them.
struct LifIds {
  std::string layout = "L", level = "F1", n1 = "N1", n2 = "N2", edge = "E1", start = "N1", end = "N2";
  std::string station = "S1", member = "N2", type = "T";
};

std::string lif_text(const LifIds& id) {
  return R"({
  "metaInformation": {"projectIdentification": "t", "creator": "t", "exportTimestamp": "2026-01-01T00:00:00.00Z",
                      "lifVersion": "1.0.0"},
  "layouts": [{
    "layoutId": ")" + id.layout + R"(", "layoutLevelId": ")" + id.level + R"(", "layoutVersion": "1",
    "nodes": [
      {"nodeId": ")" + id.n1 + R"(", "nodePosition": {"x": 0.0, "y": 0.0}, "vehicleTypeNodeProperties": [{"vehicleTypeId": ")" + id.type + R"("}]},
      {"nodeId": ")" + id.n2 + R"(", "nodePosition": {"x": 4.0, "y": 3.0}, "vehicleTypeNodeProperties": [{"vehicleTypeId": "T"}]}
    ],
    "edges": [
      {"edgeId": ")" + id.edge + R"(", "startNodeId": ")" + id.start + R"(", "endNodeId": ")" + id.end + R"(",
       "vehicleTypeEdgeProperties": [{"vehicleTypeId": "T", "rotationAllowed": true}]}
    ],
    "stations": [{"stationId": ")" + id.station + R"(", "interactionNodeIds": [")" + id.member + R"("]}]
  }]
}
)";
}

std::vector<std::string> lif_refusals(const LifIds& ids) {
  return diagnostics_of([&] { (void)import_lif_text(lif_text(ids), "t.lif.json"); });
}

TEST(LifIdControlCharacters, TheTemplateImports) {
  const auto imported = import_lif_text(lif_text({}), "t.lif.json");
  EXPECT_EQ(imported.layout.node_count(), 2U);
}

TEST(LifIdControlCharacters, ANodeIdIsRefusedAtItsPointerNamingTheCharacter) {
  LifIds ids;
  ids.n2 = "N\\u00072";
  ids.end = ids.n2;
  ids.member = ids.n2;
  const auto lines = lif_refusals(ids);
  EXPECT_TRUE(has_diagnostic(lines, "t.lif.json:8: ",
                             "/layouts/0/nodes/1/nodeId: the id holds a control character (U+0007)"));
  // The edge and the station naming it are refused the same way, not as "unknown node" with the bell in it.
  EXPECT_TRUE(has_diagnostic(lines, "t.lif.json:", "/layouts/0/edges/0/endNodeId: the id holds a control character (U+0007)"));
  EXPECT_TRUE(has_diagnostic(lines, "t.lif.json:",
                             "/layouts/0/stations/0/interactionNodeIds/0: the id holds a control character (U+0007)"));
  for (const auto& line : lines) EXPECT_EQ(line.find('\a'), std::string::npos) << line;
}

TEST(LifIdControlCharacters, EdgeStationLayoutAndRobotTypeIdsAreRefusedToo) {
  const auto refused = [](LifIds ids, const std::string& pointer) {
    return has_diagnostic(lif_refusals(ids), "t.lif.json:", pointer + ": the id holds a control character");
  };
  LifIds edge;
  edge.edge = "E\\u001b[31m";
  EXPECT_TRUE(refused(edge, "/layouts/0/edges/0/edgeId"));
  LifIds station;
  station.station = "S\\u007f";
  EXPECT_TRUE(refused(station, "/layouts/0/stations/0/stationId"));
  LifIds layout;
  layout.layout = "L\\u0000";
  EXPECT_TRUE(refused(layout, "/layouts/0/layoutId"));
  LifIds level;
  level.level = "F\\t1";
  EXPECT_TRUE(refused(level, "/layouts/0/layoutLevelId"));
  LifIds type;
  type.type = "T\\r";
  EXPECT_TRUE(refused(type, "/layouts/0/nodes/0/vehicleTypeNodeProperties/0/vehicleTypeId"));
}

TEST(LifIdControlCharacters, PrintableUnicodeIdsStayValid) {
  LifIds ids;
  ids.n2 = "Ladest\u00e4tte \u2192 2";  // non-ASCII, not control: fine
  ids.end = ids.n2;
  ids.member = ids.n2;
  EXPECT_NO_THROW((void)import_lif_text(lif_text(ids), "t.lif.json"));
}

class LorrControlCharacters : public ::testing::Test {
 protected:
  LorrControlCharacters() {
    for (const char* name : {"small.map", "small.agents", "small.tasks"}) {
      std::ifstream in(kLorr + "/" + name, std::ios::binary);
      dir_.write(name, std::string(std::istreambuf_iterator<char>(in), {}));
    }
  }
  std::vector<std::string> problems(const std::string& json) {
    const std::string path = dir_.write("p.json", json);
    return diagnostics_of([&] { load_lorr_problem(path); });
  }
  test::ScratchFolder dir_;
};

TEST_F(LorrControlCharacters, AFileNameIsRefusedAtItsPointer) {
  const auto lines = problems(R"({"mapFile": "small\u0007.map", "agentFile": "small.agents",
                                  "taskFile": "small.tasks", "teamSize": 3, "numTasksReveal": 1})");
  EXPECT_TRUE(has_diagnostic(lines, dir_.path("p.json") + ": ",
                             "/mapFile: the file name holds a control character (U+0007)"));
  for (const auto& line : lines) EXPECT_EQ(line.find('\a'), std::string::npos) << line;
}

TEST_F(LorrControlCharacters, AFieldOfTheAgentOrTaskFileIsNamedNotEchoed) {
  dir_.write("small.agents", "3\n0\n7\x1b[2J\n39\n");
  dir_.write("small.tasks", "\x07" "2\n16,23\n");
  const std::string good = R"({"mapFile": "small.map", "agentFile": "small.agents", "taskFile": "small.tasks",
                               "teamSize": 3, "numTasksReveal": 1})";
  const auto agents = problems(good);
  EXPECT_TRUE(has_diagnostic(agents, dir_.path("small.agents") + ":3: ",
                             "agent 1: location text holding a control character (U+001B) is not a whole number"));
  for (const auto& line : agents) EXPECT_EQ(line.find('\x1b'), std::string::npos) << line;
  dir_.write("small.agents", "3\n0\n7\n39\n");
  const auto tasks = problems(good);
  EXPECT_TRUE(has_diagnostic(tasks, dir_.path("small.tasks") + ":1: ",
                             "expected the number of tasks, got text holding a control character (U+0007)"));
  for (const auto& line : tasks) EXPECT_EQ(line.find('\a'), std::string::npos) << line;
}

}  // namespace
}  // namespace agvsim
