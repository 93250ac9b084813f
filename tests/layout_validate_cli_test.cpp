// `agvsim layout validate`: trap warnings at the file:line of their node or
// aisle, --strict, and the tasks and fleets `simulate` would refuse, refused
// first with the tasks.csv line.
#include "support/cli_runner.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace agvsim::testing {
namespace {

const std::string kPaper = std::string(AGVSIM_SOURCE_DIR) + "/data/paper";

// A wide loop J1-J2-J3-J4 with two park spots and one trap of each kind. The
// blank line 6 shifts the later rows, so the lines cannot be row numbers.
constexpr const char* kTrapNodes =
    "id,kind,x_m,y_m\n"
    "J1,waypoint,5,5\n"          // 2
    "J2,waypoint,35,5\n"         // 3
    "J3,waypoint,35,15\n"        // 4
    "J4,waypoint,5,15\n"         // 5
    "\n"                         // 6
    "PARK1,park,2,5\n"           // 7
    "PARK2,park,38,15\n"         // 8
    "d1,waypoint,38,5\n"         // 9
    "DOOR1,door,40,5\n"          // 10: dead end of a two-node cul-de-sac
    "n1,waypoint,5,20\n"         // 11
    "n2,rack,20,20\n"            // 12
    "n3,waypoint,35,20\n"        // 13
    "s,waypoint,5,2\n"           // 14: on the one-way spur, no way home
    "CHG1,charger,8,2\n";        // 15: the charger at its end
constexpr const char* kTrapEdges =
    "from,to,direction,lanes\n"
    "J1,J2,both,2\n"             // 2
    "J2,J3,both,2\n"             // 3
    "J3,J4,both,2\n"             // 4
    "J4,J1,both,2\n"             // 5
    "J1,PARK1,both,1\n"          // 6
    "J3,PARK2,both,1\n"          // 7
    "J2,d1,both,1\n"             // 8
    "d1,DOOR1,both,1\n"          // 9
    "J4,n1,both,1\n"             // 10: first aisle of a 40 m one-lane run
    "n1,n2,both,1\n"             // 11
    "n2,n3,both,1\n"             // 12
    "n3,J3,both,1\n"             // 13
    "J1,s,forward,1\n"           // 14
    "s,CHG1,forward,1\n";        // 15

class LayoutValidateCli : public CliTest {
 protected:
  std::string trap_layout() const {
    const auto folder = scratch() / "traps";
    std::filesystem::create_directories(folder);
    std::ofstream(folder / "nodes.csv") << kTrapNodes;
    std::ofstream(folder / "edges.csv") << kTrapEdges;
    return folder.string();
  }
  // "FOLDER/FILE:LINE: warning: "
  std::string warning_at(const std::string& folder, const std::string& file, int line) const {
    return (std::filesystem::path(folder) / file).string() + ":" + std::to_string(line) + ": warning: ";
  }
};

bool has_line(const std::string& text, const std::string& prefix, const std::string& phrase) {
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    const std::string line = text.substr(start, end - start);
    if (line.rfind(prefix, 0) == 0 && line.find(phrase) != std::string::npos) return true;
    start = end + 1;
  }
  return false;
}

TEST_F(LayoutValidateCli, ThePaperWarehouseHasNoTrapsAndItsTasksChain) {
  const auto run = agvsim("layout validate " + quoted(kPaper) + " --tasks " + quoted(kPaper + "/tasks.csv"));
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("\ntraps: none found\nvalid\n"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("fleet: 30 AGVs (one per task, as simulate --tasks); every AGV's tasks chain from its "
                         "park spot and back"),
            std::string::npos)
      << run.out;
  EXPECT_TRUE(run.err.empty()) << run.err;
}

TEST_F(LayoutValidateCli, EveryTrapWarningCarriesTheLineOfItsNodeOrAisle) {
  const auto folder = trap_layout();
  const auto run = agvsim("layout validate " + quoted(folder));
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const auto& out = run.out;
  EXPECT_TRUE(has_line(out, warning_at(folder, "nodes.csv", 10),
                       "door 'DOOR1' is the dead end of a one-lane cul-de-sac of 2 nodes")) << out;
  EXPECT_TRUE(has_line(out, warning_at(folder, "nodes.csv", 10), "[dead-end-bay]")) << out;
  EXPECT_TRUE(has_line(out, warning_at(folder, "edges.csv", 10),
                       "one-lane two-way run of 4 aisles (40 m) from 'J4' to 'J3' has no passing place "
                       "over 20 m")) << out;
  EXPECT_TRUE(has_line(out, warning_at(folder, "edges.csv", 10), "[narrow-run]")) << out;
  EXPECT_TRUE(has_line(out, warning_at(folder, "nodes.csv", 15),
                       "charger 'CHG1' is on a one-way spur in: an AGV that drives to it can never get back "
                       "out [park-or-charger-spur]")) << out;
  EXPECT_TRUE(has_line(out, warning_at(folder, "nodes.csv", 14),
                       "no park spot can be reached from waypoint 's'")) << out;
  EXPECT_TRUE(has_line(out, warning_at(folder, "nodes.csv", 15),
                       "no park spot can be reached from charger 'CHG1'")) << out;
  EXPECT_NE(out.find("\ntraps: 5 warnings (dead-end-bay 1, narrow-run 1, no-park-or-charger 2, "
                     "park-or-charger-spur 1)\nvalid with 5 warnings\n"),
            std::string::npos)
      << out;
}

TEST_F(LayoutValidateCli, NamesEveryNodeNoParkReachesAtItsLine) {
  const auto folder = scratch() / "island";
  std::filesystem::create_directories(folder);
  std::ofstream(folder / "nodes.csv") << kTrapNodes << "o,waypoint,1,1\n";  // line 16
  std::ofstream(folder / "edges.csv") << kTrapEdges << "o,J1,forward,1\n";
  const auto run = agvsim("layout validate " + quoted(folder.string()));
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  EXPECT_NE(run.err.find((folder / "nodes.csv").string() + ":16: node 'o' cannot be reached from any park"),
            std::string::npos)
      << run.err;
  EXPECT_NE(run.out.find("\nINVALID\n"), std::string::npos) << run.out;
}

TEST_F(LayoutValidateCli, StrictMakesTrapWarningsAnInvalidLayout) {
  const auto folder = trap_layout();
  const auto run = agvsim("layout validate --strict " + quoted(folder));
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  EXPECT_NE(run.out.find("\nINVALID\n"), std::string::npos) << run.out;
  EXPECT_NE(run.err.find("--strict: 5 trap warnings count as errors"), std::string::npos) << run.err;
  EXPECT_EQ(agvsim("layout validate --strict " + quoted(kPaper)).exit_code, 0);
}

TEST_F(LayoutValidateCli, RefusesAnUnloadFromWhichTheAgvCannotGetHomeWithItsLine) {
  const auto folder = trap_layout();
  const auto tasks = write("tasks.csv", "id,type,load,unload\n1,delivered,DOOR1,n2\n2,delivered,n2,s\n");
  const auto run = agvsim("layout validate " + quoted(folder) + " --tasks " + quoted(tasks));
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  EXPECT_NE(run.err.find(tasks + ":3: AGV 2 cannot get back to its park spot 'PARK2' after task '2': no route "
                                 "from unload 's'"),
            std::string::npos)
      << run.err;
  EXPECT_NE(run.out.find("fleet: 2 AGVs (one per task, as simulate --tasks); 1 problem simulate would refuse"),
            std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("\nINVALID\n"), std::string::npos) << run.out;
  // What validate refused, simulate refuses too.
  EXPECT_EQ(agvsim("simulate --layout " + quoted(folder) + " --tasks " + quoted(tasks)).exit_code, 1);
}

TEST_F(LayoutValidateCli, RefusesAnAgvColumnBeyondTheFleetWithItsLine) {
  const auto tasks = write("tasks.csv", "id,type,load,unload,agv\n01,delivered,Door,A24,1\n02,delivered,Door,A17,2\n");
  const auto run = agvsim("layout validate " + quoted(kPaper) + " --tasks " + quoted(tasks) + " --agvs 1");
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  EXPECT_NE(run.err.find(tasks + ":3: task '02' is fixed to AGV 2 but the fleet has 1"), std::string::npos)
      << run.err;
  EXPECT_EQ(agvsim("layout validate " + quoted(kPaper) + " --tasks " + quoted(tasks)).exit_code, 0);
}

TEST_F(LayoutValidateCli, RefusesAnAgvColumnBeyondTheParkSpotsWithItsLine) {
  const auto tasks = write("tasks.csv", "id,type,load,unload,agv\n01,delivered,Door,A24,1\n02,delivered,Door,A17,31\n");
  const auto run = agvsim("layout validate " + quoted(kPaper) + " --tasks " + quoted(tasks));
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  EXPECT_NE(run.err.find(tasks + ":3: task '02' needs AGV 31 (its agv column), but the layout has 30 park spots"),
            std::string::npos)
      << run.err;
}

TEST_F(LayoutValidateCli, RefusesAFleetLargerThanTheParkSpots) {
  const auto run = agvsim("layout validate " + quoted(kPaper) + " --agvs 31");
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  EXPECT_NE(run.err.find("nodes.csv: the fleet of 31 AGVs needs as many park spots; the layout has 30"),
            std::string::npos)
      << run.err;
}

TEST_F(LayoutValidateCli, AGeneratedWarehouseHasNoTraps) {
  const auto folder = path("grid100");
  ASSERT_EQ(agvsim("layout generate --agvs 100 -o " + quoted(folder)).exit_code, 0);
  const auto run = agvsim("layout validate --strict " + quoted(folder));
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("\ntraps: none found\nvalid\n"), std::string::npos) << run.out;
}

// A comb: two open rows joined by 31 one-cell corridors of 24 m each.
std::string comb_map() {
  std::string map = "type octile\nheight 25\nwidth 61\nmap\n";
  map += std::string(61, '.') + "\n";
  for (int row = 1; row < 24; ++row) {
    for (int col = 0; col < 61; ++col) map += col % 2 == 0 ? '.' : '@';
    map += "\n";
  }
  map += std::string(61, '.') + "\n";
  return map;
}

TEST_F(LayoutValidateCli, AMovingAiGridListsTwentyWarningsPerKindAndCountsTheRest) {
  const auto map = write("comb.map", comb_map());
  const auto run = agvsim("layout validate " + quoted(map));
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  // Every corridor's first aisle leaves the first grid row, on line 5.
  EXPECT_TRUE(has_line(run.out, map + ":5: warning: ", "one-lane two-way run of 24 aisles (24 m)")) << run.out;
  std::size_t listed = 0;
  for (std::size_t at = run.out.find(": warning: "); at != std::string::npos; at = run.out.find(": warning: ", at + 1)) {
    ++listed;
  }
  EXPECT_EQ(listed, 20u) << run.out;
  EXPECT_NE(run.out.find("... and 11 more narrow-run warnings not listed\n"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("traps: 31 warnings (narrow-run 31)\nvalid with 31 warnings\n"), std::string::npos)
      << run.out;
}

}  // namespace
}  // namespace agvsim::testing
