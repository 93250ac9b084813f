// ResultStore::query_table: rows with their column names, SQL NULL as
// std::nullopt, and a column looked up by a name the statement lacks is an
// error naming it (docs/sql.md "Report views": readers find columns by name).
#include "agvsim/io/result_store.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace agvsim {
namespace {

namespace fs = std::filesystem;
using Cells = std::vector<QueryResult::Cell>;

// A fresh store per test; the pid keeps parallel build trees apart.
class QueryTableTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("agvsim_query_table_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string db_path() const { return (dir_ / "results.db").string(); }

  fs::path dir_;
};

TEST_F(QueryTableTest, NamesTheColumnsAndKeepsNullApartFromEmptyText) {
  const ResultStore store(db_path());
  const QueryResult result =
      store.query_table("SELECT 7 AS count, NULL AS absent, '' AS empty_text, 2.5 AS half, ?1 AS given", {"x"});
  EXPECT_EQ(result.columns, (std::vector<std::string>{"count", "absent", "empty_text", "half", "given"}));
  ASSERT_EQ(result.rows.size(), 1u);
  EXPECT_EQ(result.rows[0], (Cells{"7", std::nullopt, "", "2.5", "x"}));
  EXPECT_EQ(result.column("count"), 0u);
  EXPECT_EQ(result.column("half"), 3u);
  EXPECT_EQ(result.rows[0][result.column("absent")], std::nullopt);
  // query() keeps its own rule: NULL as "".
  EXPECT_EQ(store.query("SELECT NULL"), (std::vector<std::vector<std::string>>{{""}}));
}

TEST_F(QueryTableTest, NamesTheColumnsOfAQueryWithoutRows) {
  const ResultStore store(db_path());
  // An empty store: the view has no rows, yet its columns are known, so a
  // reader finds a renamed column before the first run is stored.
  const QueryResult result = store.query_table("SELECT * FROM policy_comparison");
  EXPECT_TRUE(result.rows.empty());
  ASSERT_GE(result.columns.size(), 2u);
  EXPECT_EQ(result.columns.front(), "policy");
  EXPECT_EQ(result.columns.back(), "energy_ratio_tight_runs");
  EXPECT_NO_THROW(static_cast<void>(result.column("orders_per_hour_runs")));
  // A column of a table is named as the table names it, without its alias.
  const QueryResult runs = store.query_table("SELECT r.run_id, r.policy FROM runs r");
  EXPECT_EQ(runs.columns, (std::vector<std::string>{"run_id", "policy"}));
}

TEST_F(QueryTableTest, AnUnknownColumnThrowsNamingItAndTheQuery) {
  const ResultStore store(db_path());
  const std::string sql = "SELECT 1 AS one";
  const QueryResult result = store.query_table(sql);
  try {
    static_cast<void>(result.column("energy_mean_j"));
    FAIL() << "no error for a missing column";
  } catch (const StoreError& error) {
    const std::string what = error.what();
    EXPECT_NE(what.find("'energy_mean_j'"), std::string::npos) << what;
    EXPECT_NE(what.find(sql), std::string::npos) << what;
    EXPECT_NE(what.find(db_path()), std::string::npos) << what;
  }
}

TEST_F(QueryTableTest, TwoColumnsOfOneNameAreAnErrorNotAGuess) {
  const ResultStore store(db_path());
  const QueryResult result = store.query_table("SELECT 1 AS n, 2 AS n, 3 AS m");
  EXPECT_THROW(static_cast<void>(result.column("n")), StoreError);
  EXPECT_EQ(result.column("m"), 2u);
}

TEST_F(QueryTableTest, RefusesWhatQueryRefuses) {
  const ResultStore store(db_path());
  EXPECT_THROW(store.query_table("DELETE FROM runs"), StoreError);
  EXPECT_THROW(store.query_table("SELECT 1; DELETE FROM runs"), StoreError);
  EXPECT_THROW(store.query_table("SELECT ?1"), StoreError);
  EXPECT_THROW(store.query_table("BEGIN"), StoreError);
  // The refused BEGIN left no transaction open: the store still answers.
  EXPECT_EQ(store.query_table("SELECT 1 AS one").rows, (std::vector<Cells>{{"1"}}));
}

}  // namespace
}  // namespace agvsim
