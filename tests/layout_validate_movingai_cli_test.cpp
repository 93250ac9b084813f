// `agvsim layout validate MAP.map --tasks MAP.scen` with a MAP.map.kinds.csv
// sidecar that makes a few cells parks: a MovingAI run starts its AGVs at
// their .scen start cells (SimulationConfig::start_nodes), never at the
// parks, so validate checks what simulate would run, not a park per AGV.
#include "support/cli_runner.hpp"

#include <gtest/gtest.h>

#include <string>

namespace agvsim::testing {
namespace {

// 8 wide, 6 high: two rack rows with a gap, open aisles round them.
constexpr const char* kSmallMap =
    "type octile\nheight 6\nwidth 8\nmap\n"
    "........\n"
    ".@@.@@@.\n"
    "........\n"
    "........\n"
    ".@@@.@@.\n"
    "........\n";
// Four agents from the corners across the racks: start x/y, goal x/y.
constexpr const char* kFourAgents =
    "version 1\n"
    "0\tsmall.map\t8\t6\t0\t0\t7\t3\t10\n"
    "0\tsmall.map\t8\t6\t7\t0\t0\t2\t9\n"
    "0\tsmall.map\t8\t6\t0\t5\t7\t2\t10\n"
    "0\tsmall.map\t8\t6\t7\t5\t3\t0\t9\n";

class LayoutValidateMovingAi : public CliTest {
 protected:
  LayoutValidateMovingAi() {
    write("small.map", kSmallMap);
    // One park spot for a fleet of four: a park per AGV is not what the run needs.
    write("small.map.kinds.csv", "x,y,kind\n3,1,park\n4,4,door\n");
  }
  CliRun validate(const std::string& scen) const {
    return agvsim("layout validate " + quoted(path("small.map")) + " --tasks " + quoted(write("small.scen", scen)));
  }
};

TEST_F(LayoutValidateMovingAi, AFleetLargerThanTheParksIsValidWhenItStartsAtTheScenCells) {
  const auto run = validate(kFourAgents);
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("the AGVs start at their .scen start cells, not at parks"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("fleet: 4 AGVs (one per task, as simulate --tasks); every AGV's tasks chain from its .scen "
                         "start cell and back"),
            std::string::npos)
      << run.out;
  EXPECT_EQ(run.err.find("park spots"), std::string::npos) << run.err;
}

TEST_F(LayoutValidateMovingAi, TwoAgentsOnOneStartCellAreRefusedAsSimulateRefusesThem) {
  const auto run = validate(std::string(kFourAgents) + "0\tsmall.map\t8\t6\t0\t0\t3\t3\t4\n");
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  EXPECT_NE((run.out + run.err).find("two AGVs would start at node 'r0c0'"), std::string::npos) << run.out << run.err;
}

TEST_F(LayoutValidateMovingAi, WithoutAScenTheParksAreStillTheHomes) {
  const auto run = agvsim("layout validate " + quoted(path("small.map")) + " --agvs 2");
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  EXPECT_NE((run.out + run.err).find("park spots"), std::string::npos) << run.out << run.err;
}

}  // namespace
}  // namespace agvsim::testing
