// The report's energy_per_tight_lb (docs/sql.md, view policy_comparison):
// energy over the tight bound where the runs have one, else the ratio over
// the present bound, labelled, so old runs stay readable.
#include "agvsim/io/result_store.hpp"
#include "support/cli_runner.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <string>

namespace agvsim::testing {
namespace {

const std::string kPaper = std::string(AGVSIM_SOURCE_DIR) + "/data/paper";

using ReportTightRatio = CliTest;

TEST_F(ReportTightRatio, UsesTheTightBoundWhereKnownAndThePresentOneLabelledWhereNot) {
  const std::string db = path("runs.db");
  for (const char* policy : {"shortest", "reserve"}) {
    const CliRun run = agvsim(std::string("simulate --policy ") + policy + " --layout " + quoted(kPaper) +
                              " --tasks " + quoted(kPaper + "/tasks.csv") + " --db " + quoted(db));
    ASSERT_EQ(run.exit_code, 0) << run.err;
  }
  // reserve's run as a store of schema version 7 left it: no tight bound.
  sqlite3* handle = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &handle), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(handle, "UPDATE runs SET energy_lower_bound_tight_j = NULL WHERE policy = 'reserve'", nullptr,
                         nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(handle);

  const ResultStore store(db, StoreAccess::read_only);
  const auto shortest = store.query(
      "SELECT printf('%.3f', total_energy_j / energy_lower_bound_tight_j), printf('%.3f', energy_ratio) "
      "FROM runs WHERE policy = 'shortest'");
  const auto reserve = store.query("SELECT printf('%.3f', energy_ratio) FROM runs WHERE policy = 'reserve'");
  ASSERT_EQ(shortest.size(), 1U);
  ASSERT_EQ(reserve.size(), 1U);
  EXPECT_NE(shortest[0][0], shortest[0][1]);  // the tight bound is tighter: a smaller ratio

  const CliRun report = agvsim("report --db " + quoted(db) +
                               " --section policy_comparison --format csv --columns policy,energy_per_tight_lb");
  ASSERT_EQ(report.exit_code, 0) << report.err;
  EXPECT_NE(report.out.find("shortest," + shortest[0][0] + "\r\n"), std::string::npos) << report.out;
  EXPECT_NE(report.out.find("reserve," + reserve[0][0] + " (present lb)\r\n"), std::string::npos) << report.out;
}

}  // namespace
}  // namespace agvsim::testing
