// `agvsim report` end to end on a small hand-made store: the terminal
// table, Markdown and CSV, files written by --out, and refused stores.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "agvsim/io/result_store.hpp"
#include "support/cli_runner.hpp"
#include "support/report_store.hpp"

namespace agvsim {
namespace {

using testing::CliTest;
using testing::hand_run;
using testing::quoted;
using testing::read_text;
using testing::write_hand_run;
using testing::write_hand_training;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The lines of the text table under `title`: header, rule, rows.
std::vector<std::string> table_lines(const std::string& out, const std::string& title) {
  const auto lines = lines_of(out);
  std::vector<std::string> table;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i] != title) continue;
    for (std::size_t j = i + 1; j < lines.size() && !lines[j].empty(); ++j) table.push_back(lines[j]);
  }
  return table;
}

class CliReportTest : public CliTest {
 protected:
  // Policies A and "say "hi", ok" on seeds 1 and 2, and one training run.
  std::string small_store() const {
    const std::string db = path("results.db");
    ResultStore store(db);
    write_hand_run(store, hand_run("A", 1, 10000.0, 2));
    write_hand_run(store, hand_run("A", 2, 14000.0, 2));
    write_hand_run(store, hand_run("say \"hi\", ok", 1, 9000.0, 2));
    write_hand_run(store, hand_run("say \"hi\", ok", 2, 11000.0, 2));
    write_hand_training(store, "qlearning", 1, {1.0, 2.0, 3.0});
    return db;
  }
};

constexpr const char* kPolicyTitle = "Policies compared (mean, sample sd, 95% CI half-width over runs)";

TEST_F(CliReportTest, PrintsAlignedTablesOnTheTerminal) {
  const std::string db = small_store();
  const auto run = agvsim("report --db " + quoted(db));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto table = table_lines(run.out, kPolicyTitle);
  ASSERT_EQ(table.size(), 4U) << run.out;  // header, rule, A, say "hi", ok
  EXPECT_EQ(table[1].find_first_not_of('-'), std::string::npos);
  // The last column is numeric, so right-aligned: every line ends where the rule does.
  for (const auto& line : table) EXPECT_EQ(line.size(), table[1].size()) << line;
  // Numbers end under their column name: A's mean energy 12 kJ.
  const auto column_end = table[0].find("energy_kj") + std::string("energy_kj").size();
  EXPECT_EQ(table[2].rfind("12.00", column_end) + 5, column_end) << table[2];
  EXPECT_EQ(table[2].rfind("A", 0), 0U);
  EXPECT_NE(run.out.find("Paired differences"), std::string::npos);
  EXPECT_NE(run.out.find("Training runs"), std::string::npos);
  EXPECT_EQ(run.out.find("Shift KPIs"), std::string::npos);  // no run had a shift
}

TEST_F(CliReportTest, PolicyFilterKeepsOnlyThatPolicy) {
  const std::string db = small_store();
  const auto run = agvsim("report --db " + quoted(db) + " --policy " + quoted("say \"hi\", ok"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto table = table_lines(run.out, kPolicyTitle);
  ASSERT_EQ(table.size(), 3U) << run.out;
  EXPECT_EQ(table[2].rfind("say \"hi\", ok", 0), 0U);
  EXPECT_EQ(run.out.find("Paired differences"), std::string::npos);  // one policy: no pair
}

// The hand runs' scenario as reports name it: "paper" and its fingerprint's first digits.
std::string scenario_label(const std::string& db) {
  const auto key = ResultStore(db).query("SELECT substr(scenario_key, 1, 8) FROM runs LIMIT 1");
  return "paper [" + key.at(0).at(0) + "]";
}

TEST_F(CliReportTest, MarkdownReportGoesToReportMd) {
  const std::string db = small_store();
  const std::string out = path("report");
  const auto run = agvsim("report --db " + quoted(db) + " --format markdown --out " + quoted(out));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string md = read_text(std::filesystem::path(out) / "report.md");
  EXPECT_NE(md.find("# agvsim report"), std::string::npos);
  EXPECT_NE(md.find("## " + std::string(kPolicyTitle)), std::string::npos);
  EXPECT_NE(md.find("| policy | scenario | dispatcher | runs |"), std::string::npos);
  EXPECT_NE(md.find("| A | " + scenario_label(db) + " | fixed | 2 | 2 | 2.0 | 12.00 |"), std::string::npos) << md;
  EXPECT_NE(run.out.find("wrote " + (std::filesystem::path(out) / "report.md").string()), std::string::npos);
  EXPECT_EQ(run.out.find("report.md"), run.out.rfind("report.md"));  // listed once
}

TEST_F(CliReportTest, CsvWritesOneQuotedFilePerTable) {
  const std::string db = small_store();
  const std::filesystem::path out = path("csv");
  const auto run = agvsim("report --db " + quoted(db) + " --format csv --out " + quoted(out.string()));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  for (const char* name : {"policy_comparison.csv", "paired_comparison.csv", "training_runs.csv"}) {
    EXPECT_TRUE(std::filesystem::exists(out / name)) << name;
    EXPECT_NE(run.out.find("wrote " + (out / name).string()), std::string::npos) << name;
  }
  EXPECT_FALSE(std::filesystem::exists(out / "shift_kpis.csv"));
  const auto lines = lines_of(read_text(out / "policy_comparison.csv"));
  ASSERT_EQ(lines.size(), 3U);
  EXPECT_EQ(lines[0].rfind("policy,scenario,dispatcher,runs,seeds,tasks,energy_kj,", 0), 0U);
  EXPECT_EQ(lines[0].back(), '\r');  // RFC 4180 line ends
  EXPECT_EQ(lines[2].rfind("\"say \"\"hi\"\", ok\"," + scenario_label(db) + ",fixed,2,2,2.0,10.00,", 0), 0U)
      << lines[2];
}

TEST_F(CliReportTest, TableFormatWritesReportTxt) {
  const std::string db = small_store();
  const std::filesystem::path out = path("txt");
  const auto run = agvsim("report --db " + quoted(db) + " --out " + quoted(out.string()));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string text = read_text(out / "report.txt");
  EXPECT_EQ(table_lines(text, kPolicyTitle), table_lines(run.out, kPolicyTitle));
}

TEST_F(CliReportTest, EmptySelectionSaysSo) {
  const std::string db = small_store();
  const auto run = agvsim("report --db " + quoted(db) + " --policy nobody");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("match the selection"), std::string::npos) << run.out;
  EXPECT_EQ(run.out.find(kPolicyTitle), std::string::npos);
}

TEST_F(CliReportTest, MissingStoreIsAnErrorAndIsNotCreated) {
  const std::string db = path("nowhere.db");
  const auto run = agvsim("report --db " + quoted(db));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find(db), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(db));
}

TEST_F(CliReportTest, AFileThatIsNotAStoreIsAnError) {
  const std::string text = path("notes.txt");
  { std::ofstream(text) << "not a database, just notes\n"; }
  const auto run = agvsim("report --db " + quoted(text));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find(text), std::string::npos) << run.err;
  EXPECT_EQ(read_text(text), "not a database, just notes\n");
}

// Pipes of `line` that separate cells (not escaped with a backslash).
std::size_t cell_separators(const std::string& line) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < line.size(); ++i) n += line[i] == '|' && (i == 0 || line[i - 1] != '\\');
  return n;
}

TEST_F(CliReportTest, MarkdownEscapesWhatGithubWouldRenderAndKeepsEveryRowAsWideAsItsHeader) {
  const std::string db = path("results.db");
  {
    ResultStore store(db);
    write_hand_run(store, hand_run("a|b *x* <y> _z_ `c`", 1, 10000.0, 2));
    write_hand_run(store, hand_run("plain_name", 1, 12000.0, 2));
  }
  const auto run = agvsim("report --db " + quoted(db) + " --format markdown --section policy_comparison");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("| a\\|b \\*x\\* \\<y> \\_z\\_ \\`c\\` |"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("| plain_name |"), std::string::npos) << "an _ inside a word stays bare";
  EXPECT_NE(run.out.find("| policy | scenario | dispatcher | runs | seeds | tasks | energy_kj |"), std::string::npos);
  std::vector<std::string> table;
  for (const auto& line : lines_of(run.out)) {
    if (line.rfind("|", 0) == 0) table.push_back(line);
  }
  ASSERT_EQ(table.size(), 4U) << run.out;  // header, rule, two rows
  for (const auto& line : table) EXPECT_EQ(cell_separators(line), cell_separators(table[0])) << line;
  EXPECT_EQ(table[1].find_first_not_of("|-: "), std::string::npos) << table[1];
}

TEST_F(CliReportTest, SectionPrintsOnlyTheTablesAskedForWithoutTheDocumentHeading) {
  const std::string db = small_store();
  const auto paired = agvsim("report --db " + quoted(db) + " --format markdown --section paired_comparison");
  ASSERT_EQ(paired.exit_code, 0) << paired.err;
  EXPECT_EQ(paired.out.rfind("## Paired differences", 0), 0U) << paired.out;
  EXPECT_EQ(paired.out.find("# agvsim report"), std::string::npos);
  EXPECT_EQ(paired.out.find(kPolicyTitle), std::string::npos);
  EXPECT_EQ(paired.out.find("Training runs"), std::string::npos);

  // Repeated: both tables, in the report's order whatever the order asked.
  const auto two =
      agvsim("report --db " + quoted(db) + " --section training_runs --section policy_comparison");
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_EQ(two.out.rfind(kPolicyTitle, 0), 0U) << two.out;
  EXPECT_NE(two.out.find("Training runs"), std::string::npos);
  EXPECT_EQ(two.out.find("Paired differences"), std::string::npos);

  EXPECT_EQ(agvsim("report --db " + quoted(db) + " --section nonsense").exit_code, 2);

  // No run had a shift: nothing to print, and the message names the section.
  const auto none = agvsim("report --db " + quoted(db) + " --section shift_kpis");
  EXPECT_EQ(none.exit_code, 0) << none.err;
  EXPECT_NE(none.out.find("no rows in " + db + " for shift_kpis"), std::string::npos) << none.out;
}

TEST_F(CliReportTest, AnIntervalReadingOneOutcomeStaysAlignedWithTheNumbersOfItsColumn) {
  const std::string db = path("results.db");
  {
    ResultStore store(db);
    for (const std::uint64_t seed : {1U, 2U}) write_hand_run(store, hand_run("same", seed, 10000.0, 2));
    write_hand_run(store, hand_run("varies", 1, 10000.0, 2));
    write_hand_run(store, hand_run("varies", 2, 14000.0, 2));
  }
  const auto md = agvsim("report --db " + quoted(db) + " --format markdown --section policy_comparison");
  ASSERT_EQ(md.exit_code, 0) << md.err;
  EXPECT_NE(md.out.find("| 0.00 | 1 outcome |"), std::string::npos) << md.out;
  // The rule's ninth column (energy_ci95_kj) is right-aligned like the energies beside it.
  std::vector<std::string> rule;
  for (const auto& line : lines_of(md.out)) {
    if (line.rfind("| ---", 0) == 0) rule.push_back(line);
  }
  ASSERT_EQ(rule.size(), 1U) << md.out;
  std::vector<std::string> cells;
  std::istringstream in(rule[0].substr(1));
  for (std::string cell; std::getline(in, cell, '|');) cells.push_back(cell);
  ASSERT_GT(cells.size(), 8U);
  EXPECT_EQ(cells[8], " ---: ") << rule[0];
}

TEST_F(CliReportTest, OutWritesOneComparisonChartPerScenario) {
  const std::string db = small_store();
  const std::filesystem::path out = path("charts");
  const auto run = agvsim("report --db " + quoted(db) + " --out " + quoted(out.string()));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string key = ResultStore(db).query("SELECT substr(scenario_key, 1, 8) FROM runs LIMIT 1").at(0).at(0);
  const auto chart = out / ("comparison_paper_" + key + ".svg");
  EXPECT_TRUE(std::filesystem::exists(chart)) << run.out;
  EXPECT_NE(run.out.find("wrote " + chart.string()), std::string::npos) << run.out;
}

TEST_F(CliReportTest, UnknownFormatIsAUsageError) {
  const std::string db = small_store();
  EXPECT_EQ(agvsim("report --db " + quoted(db) + " --format html").exit_code, 2);
}

}  // namespace
}  // namespace agvsim

namespace agvsim {
namespace {

TEST_F(CliReportTest, ColumnsKeepsTheNamedColumnsInTheirOrderAndRefusesUnknownOnes) {
  const std::string db = small_store();
  const auto run = agvsim("report --db " + quoted(db) +
                          " --section policy_comparison --columns energy_kj,policy,runs --format csv");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("energy_kj,policy,runs\r\n12.00,A,2\r\n"), std::string::npos) << run.out;
  const auto wrong = agvsim("report --db " + quoted(db) + " --section policy_comparison --columns policy,speed");
  EXPECT_EQ(wrong.exit_code, 2);
  EXPECT_NE(wrong.err.find("has no column speed (it has: policy, scenario,"), std::string::npos) << wrong.err;
}

TEST_F(CliReportTest, LayoutKeepsRunsOfThatLayoutByItsPathOrItsLastParts) {
  const std::string db = small_store();
  const std::string layout = ResultStore(db).query("SELECT DISTINCT layout FROM runs").at(0).at(0);
  const std::string last = layout.substr(layout.find_last_of('/') + 1);
  for (const std::string& given : {layout, last}) {
    const auto run = agvsim("report --db " + quoted(db) + " --layout " + quoted(given));
    ASSERT_EQ(run.exit_code, 0) << run.err;
    EXPECT_EQ(table_lines(run.out, kPolicyTitle).size(), 4U) << given << "\n" << run.out;
  }
  const auto none = agvsim("report --db " + quoted(db) + " --layout elsewhere");
  ASSERT_EQ(none.exit_code, 0) << none.err;
  EXPECT_NE(none.out.find("match the selection (layouts elsewhere)"), std::string::npos) << none.out;
}

}  // namespace
}  // namespace agvsim
