// Issue 18, finding 7: hostile strings. Control characters in ids are
// refused at their line; whatever a store holds is escaped in Markdown, in
// the terminal and in SVG.
#include "support/cli_runner.hpp"

#include "agvsim/reports/table.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;

using agvsim::testing::quoted;
using agvsim::testing::read_text;

const std::string kSource = AGVSIM_SOURCE_DIR;
const std::string kPaper = kSource + "/data/paper";
// A policy name as an attacker would store it: a control character, HTML and
// a terminal escape that turns the text red.
const std::string kHostile = "evil\x01<b>x</b>\x1b[31m";

std::string program() {
  const char* other = std::getenv("AGVSIM_CLI_UNDER_TEST");
  // The time limit keeps an older build that hangs (a FIFO nobody writes, a
  // NaN time limit) from hanging the test.
  return "timeout 120 " + quoted(other != nullptr ? other : AGVSIM_CLI_PATH);
}

bool has_control_character_but_newline(const std::string& text) {
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if ((byte < 0x20U && c != '\n' && c != '\r') || byte == 0x7FU) return true;
  }
  return false;
}

class HardeningInputs : public agvsim::testing::CliTest {
 protected:
  agvsim::testing::CliRun run(const std::string& arguments) const { return shell(program() + " " + arguments); }
  fs::path two_node_layout(const std::string& first_id) const {
    const fs::path folder = scratch() / "layout";
    fs::create_directories(folder);
    std::ofstream(folder / "nodes.csv", std::ios::binary) << "id,kind,x_m,y_m\n" << first_id << ",park,0,0\nB,park,1,0\n";
    std::ofstream(folder / "edges.csv", std::ios::binary) << "from,to,length_m\nB," << first_id << ",1\n";
    return folder;
  }
};

TEST_F(HardeningInputs, ANodeIdWithAControlCharacterIsRefusedAtItsLine) {
  for (const std::string& id : {std::string("A\x01"), std::string("A\x1b[2J"), std::string("A\tB"), std::string("A\x7f")}) {
    const auto checked = run("layout validate " + quoted(two_node_layout(id).string()));
    EXPECT_EQ(checked.exit_code, 1) << checked.out;
    EXPECT_NE(checked.err.find("nodes.csv:2: id holds control character"), std::string::npos) << checked.err;
    EXPECT_FALSE(has_control_character_but_newline(checked.err)) << "the message repeats the raw id";
  }
}

TEST_F(HardeningInputs, ATaskIdOrEndpointWithAControlCharacterIsRefusedAtItsLine) {
  const fs::path tasks = scratch() / "tasks.csv";
  std::ofstream(tasks, std::ios::binary) << "id,type,load,unload\nt\x1b[31m,delivered,Door,A01\n1,delivered,Door\x02,A01\n";
  const auto checked = run("layout validate " + quoted(kPaper) + " --tasks " + quoted(tasks.string()));
  EXPECT_EQ(checked.exit_code, 1) << checked.out;
  EXPECT_NE(checked.err.find("tasks.csv:2: id holds control character 0x1B"), std::string::npos) << checked.err;
  EXPECT_NE(checked.err.find("tasks.csv:3: load holds control character 0x02"), std::string::npos) << checked.err;
}

TEST(HardeningTables, MarkdownAndTerminalTablesShowControlCharactersAsPictures) {
  agvsim::Table table;
  table.title = "runs";
  table.header = {"policy"};
  table.rows = {{kHostile}};
  const std::string markdown = agvsim::render_markdown(table);
  const std::string text = agvsim::render_text(table);
  EXPECT_FALSE(has_control_character_but_newline(markdown)) << markdown;
  EXPECT_FALSE(has_control_character_but_newline(text)) << text;
  EXPECT_NE(markdown.find("\\<b>"), std::string::npos) << markdown;
  EXPECT_NE(markdown.find("\xE2\x90\x81"), std::string::npos) << "U+2401 for 0x01: " << markdown;
  EXPECT_NE(text.find("\xE2\x90\x9B"), std::string::npos) << "U+241B for ESC: " << text;
  EXPECT_EQ(agvsim::markdown_text("policies <script>"), "policies \\<script>");
}

TEST_F(HardeningInputs, AReportOfAHostilePolicyNameIsEscapedEverywhere) {
  const fs::path db = scratch() / "r.sqlite";
  ASSERT_EQ(run("simulate --trace --db " + quoted(db.string())).exit_code, 0);
  // Only SQL can store such a name: simulate takes registered policies only.
  const auto renamed =
      shell("python3 -c " + quoted("import sqlite3,sys; c=sqlite3.connect(sys.argv[1]); "
                                   "c.execute(\"UPDATE runs SET policy=?\", (sys.argv[2],)); c.commit()") +
            " " + quoted(db.string()) + " \"$(printf 'evil\\001<b>x</b>\\033[31m')\"");
  ASSERT_EQ(renamed.exit_code, 0) << renamed.err;
  const fs::path out = scratch() / "report";
  const auto reported = run("report --db " + quoted(db.string()) + " --format markdown --run-figures --out " +
                            quoted(out.string()) + " --policy \"$(printf 'evil\\001<b>x</b>\\033[31m')\"");
  ASSERT_EQ(reported.exit_code, 0) << reported.err;
  const std::string markdown = read_text(out / "report.md");
  EXPECT_FALSE(has_control_character_but_newline(markdown)) << markdown;
  EXPECT_EQ(markdown.find("<b>"), markdown.find("\\<b>") + 1) << "raw HTML in report.md:\n" << markdown;
  EXPECT_FALSE(has_control_character_but_newline(reported.out)) << reported.out;
  for (const auto& entry : fs::directory_iterator(out)) {
    if (entry.path().extension() != ".svg") continue;
    const auto parsed = shell("xmllint --noout " + quoted(entry.path().string()));
    EXPECT_EQ(parsed.exit_code, 0) << entry.path() << ": " << parsed.err;
  }
  const auto terminal = run("report --db " + quoted(db.string()));
  EXPECT_FALSE(has_control_character_but_newline(terminal.out)) << terminal.out;
}

}  // namespace
