// Sweep files (io/sweep_file.hpp): the columns, the params overrides, paths
// relative to the file, and every error with its file:line.
#include "agvsim/io/sweep_file.hpp"

#include "agvsim/io/input_error.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>
#include <vector>

namespace agvsim {
namespace {

// The diagnostics of parsing `text` as "sweeps/s.csv", each as file:line: message.
std::vector<std::string> errors_of(const std::string& text) {
  try {
    (void)parse_sweep(text, "sweeps/s.csv");
  } catch (const InputError& e) {
    std::vector<std::string> out;
    for (const auto& d : e.diagnostics()) out.push_back(format_diagnostic(d));
    return out;
  }
  return {};
}

TEST(SweepFile, ReadsEveryColumnAndResolvesPathsAgainstTheFilesFolder) {
  const auto jobs = parse_sweep(
      "job,layout,tasks,orders,policy,dispatcher,seed,episodes,params\n"
      "a,../paper,../paper/tasks.csv,,shortest,,1,,\n"
      "b,/abs/layout,,shift.csv,qlearning,fifo-nearest,7,20,agvs=5;hours=2;energy=physical;max_sim_time=900;"
      "battery_kwh=1.5;mtbf_h=8;epsilon=0.05;motion=grid\n",
      "data/sweeps/s.csv");
  ASSERT_EQ(jobs.size(), 2U);
  EXPECT_EQ(jobs[0].line, 2U);
  EXPECT_EQ(jobs[0].id, "a");
  EXPECT_EQ(jobs[0].layout, "data/paper");
  EXPECT_EQ(jobs[0].tasks, "data/paper/tasks.csv");
  EXPECT_EQ(jobs[0].orders, "");
  EXPECT_EQ(jobs[0].policy, "shortest");
  EXPECT_EQ(jobs[0].seed, 1U);
  EXPECT_FALSE(jobs[0].episodes);
  EXPECT_FALSE(jobs[0].params.agvs);
  EXPECT_FALSE(jobs[0].params.epsilon);
  EXPECT_FALSE(jobs[0].params.motion);

  const SweepJob& b = jobs[1];
  EXPECT_EQ(b.line, 3U);
  EXPECT_EQ(b.layout, "/abs/layout");
  EXPECT_EQ(b.orders, "data/sweeps/shift.csv");
  EXPECT_EQ(b.tasks, "");
  EXPECT_EQ(b.dispatcher, "fifo-nearest");
  EXPECT_EQ(b.seed, 7U);
  EXPECT_EQ(b.episodes, 20U);
  EXPECT_EQ(b.params.agvs, 5U);
  EXPECT_EQ(b.params.hours, 2.0);
  EXPECT_EQ(b.params.energy, "physical");
  EXPECT_EQ(b.params.max_sim_time_s, 900.0);
  EXPECT_EQ(b.params.battery_kwh, 1.5);
  EXPECT_EQ(b.params.mtbf_h, 8.0);
  EXPECT_EQ(b.params.epsilon, 0.05);
  EXPECT_EQ(b.params.motion, "grid");
}

TEST(SweepFile, OptionalColumnsMayBeLeftOutAndColumnsComeInAnyOrder) {
  const auto jobs = parse_sweep("seed,policy,orders,layout,job\n3,reserve,o.csv,lay,x\n\n4,shortest,o.csv,lay,y\n",
                                "s.csv");
  ASSERT_EQ(jobs.size(), 2U);
  EXPECT_EQ(jobs[1].id, "y");
  EXPECT_EQ(jobs[1].line, 4U);
  EXPECT_EQ(jobs[1].orders, "o.csv");
  EXPECT_EQ(jobs[1].dispatcher, "");
}

TEST(SweepFile, HeaderErrorsNameLineOne) {
  EXPECT_EQ(errors_of("job,layout,tasks,policy,seed,colour\n"),
            (std::vector<std::string>{"sweeps/s.csv:1: unknown column 'colour'"}));
  EXPECT_EQ(errors_of("job,layout,tasks,policy,seed,seed\nj,l,t,p,1,1\n"),
            (std::vector<std::string>{"sweeps/s.csv:1: column 'seed' given twice"}));
  EXPECT_EQ(errors_of("job,tasks,policy\n"),
            (std::vector<std::string>{"sweeps/s.csv:1: missing column 'layout'",
                                      "sweeps/s.csv:1: missing column 'seed'"}));
  EXPECT_EQ(errors_of("job,layout,policy,seed\n"),
            (std::vector<std::string>{"sweeps/s.csv:1: missing column 'tasks' or 'orders'"}));
  EXPECT_EQ(errors_of("job,layout,tasks,policy,seed\n"),
            (std::vector<std::string>{"sweeps/s.csv:1: no jobs: the sweep file holds only its header"}));
  EXPECT_EQ(errors_of(""), (std::vector<std::string>{"sweeps/s.csv: empty sweep file: expected a header row"}));
}

TEST(SweepFile, RowErrorsNameTheirLineAndAreAllReported) {
  const std::string header = "job,layout,tasks,orders,policy,seed,episodes,params\n";
  EXPECT_EQ(errors_of(header +
                      "a,l,t,,shortest,1,,\n"       // line 2: fine
                      "a,l,t,,shortest,2,,\n"       // line 3: duplicate id
                      ",l,t,,shortest,1,,\n"        // line 4: empty job
                      "b,l,,,shortest,1,,\n"        // line 5: neither tasks nor orders
                      "c,l,t,o,shortest,1,,\n"      // line 6: both
                      "d,l,t,,shortest,-1,,\n"      // line 7: negative seed
                      "e,l,t,,qlearning,x,0,\n"     // line 8: bad seed, bad episodes
                      "f,l,t,,shortest,1\n"),       // line 9: too few fields
            (std::vector<std::string>{
                "sweeps/s.csv:3: job 'a' already on line 2",
                "sweeps/s.csv:4: job is empty",
                "sweeps/s.csv:5: give exactly one of tasks, orders and params orders_per_seed=RATE:HOURS",
                "sweeps/s.csv:6: give exactly one of tasks, orders and params orders_per_seed=RATE:HOURS",
                "sweeps/s.csv:7: seed '-1' is not an integer >= 0",
                "sweeps/s.csv:8: seed 'x' is not an integer >= 0",
                "sweeps/s.csv:8: episodes '0' is not a positive integer",
                "sweeps/s.csv:9: 6 fields, the header has 8",
            }));
}

TEST(SweepFile, ParamsErrorsNameTheirLineKeyAndValue) {
  const std::string header = "job,layout,tasks,policy,seed,params\n";
  EXPECT_EQ(errors_of(header + "a,l,t,p,1,agvs=0\n"),
            (std::vector<std::string>{"sweeps/s.csv:2: params: agvs='0' is not a positive integer"}));
  EXPECT_EQ(errors_of(header + "a,l,t,p,1,agvs=2;speed=3\n"),
            (std::vector<std::string>{"sweeps/s.csv:2: params: unknown key 'speed' (known: agvs, hours, energy, "
                                      "motion, max_sim_time, battery_kwh, mtbf_h, epsilon, orders_per_seed, "
                                      "time_weight, plan_budget)"}));
  EXPECT_EQ(errors_of(header + "a,l,t,p,1,motion=fast\n"),
            (std::vector<std::string>{"sweeps/s.csv:2: params: motion='fast' is not paper or grid"}));
  EXPECT_EQ(errors_of(header + "a,l,t,p,1,hours\n"),
            (std::vector<std::string>{"sweeps/s.csv:2: params: 'hours' is not key=value"}));
  EXPECT_EQ(errors_of(header + "a,l,t,p,1,hours=1;hours=2\n"),
            (std::vector<std::string>{"sweeps/s.csv:2: params: key 'hours' given twice"}));
  EXPECT_EQ(errors_of(header + "a,l,t,p,1,energy=solar\n"),
            (std::vector<std::string>{"sweeps/s.csv:2: params: energy='solar' is not paper or physical"}));
  EXPECT_EQ(errors_of(header + "a,l,t,p,1,epsilon=1.5\n"),
            (std::vector<std::string>{"sweeps/s.csv:2: params: epsilon='1.5' is not a number in [0, 1]"}));
  EXPECT_EQ(errors_of(header + "a,l,t,p,1,mtbf_h=-1\n"),
            (std::vector<std::string>{"sweeps/s.csv:2: params: mtbf_h='-1' is not a number >= 0 (0: no breakdowns)"}));
  EXPECT_EQ(errors_of(header + "a,l,t,p,1,battery_kwh=0;max_sim_time=abc;hours=-2\n"),
            (std::vector<std::string>{"sweeps/s.csv:2: params: battery_kwh='0' is not a positive number",
                                      "sweeps/s.csv:2: params: max_sim_time='abc' is not a positive number",
                                      "sweeps/s.csv:2: params: hours='-2' is not a positive number"}));
  // Spaces around items and an empty item (a trailing ';') are allowed.
  EXPECT_EQ(errors_of(header + "a,l,t,p,1,\"agvs=3 ; hours=1;\"\n"), std::vector<std::string>{});
}

TEST(SweepFile, TheShippedSampleReadsAndNamesFilesThatExist) {
  const auto jobs = read_sweep_file(std::string(AGVSIM_SOURCE_DIR) + "/data/sweeps/sample.csv");
  ASSERT_GE(jobs.size(), 16U);
  std::set<std::string> policies;
  for (const SweepJob& job : jobs) {
    policies.insert(job.policy);
    EXPECT_TRUE(std::filesystem::is_directory(job.layout)) << job.layout;
    if (job.params.orders_per_seed) {
      EXPECT_TRUE(job.tasks.empty() && job.orders.empty()) << job.id;
    } else {
      EXPECT_TRUE(std::filesystem::is_regular_file(job.tasks.empty() ? job.orders : job.tasks)) << job.id;
    }
    if (job.policy == "qlearning") {
      EXPECT_EQ(job.episodes, 20U);
    }
    if (job.policy == "maddpg") {
      EXPECT_EQ(job.episodes, 1U);
    }
  }
  EXPECT_EQ(policies, (std::set<std::string>{"shortest", "dstar-lite", "reserve", "qlearning", "maddpg"}));
}

TEST(SweepFile, AMissingFileNamesItself) {
  EXPECT_THROW((void)read_sweep_file("/nonexistent/sweep.csv"), InputError);
}

}  // namespace
}  // namespace agvsim
