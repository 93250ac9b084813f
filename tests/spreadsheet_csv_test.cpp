// Files as spreadsheets save them: separated by ';' or tabs, UTF-16, Latin-1,
// with a UTF-8 byte-order mark. Each mistake is ONE line saying what the file
// is and what to do, not a cascade; a misspelt header column names the
// column meant and keeps edges.csv from repeating it for every edge.
#include "agvsim/io/csv.hpp"
#include "agvsim/io/input_error.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/task_io.hpp"
#include "io_test_files.hpp"

#include <gtest/gtest.h>

namespace agvsim {
namespace {

using test::diagnostics_of;
using test::has_diagnostic;

constexpr const char* kEdges = "from,to\nP1,A\nA,B\nB,C\n";

// UTF-16 little-endian of ASCII text, as Excel's "Unicode text" writes it.
std::string utf16le(const std::string& ascii, bool with_bom) {
  std::string out = with_bom ? std::string("\xFF\xFE", 2) : std::string();
  for (const char c : ascii) {
    out += c;
    out += '\0';
  }
  return out;
}

// 50 nodes in a row and the 49 aisles joining them: enough for a cascade.
std::string many_nodes(const std::string& header) {
  std::string text = header + "\n";
  for (int i = 0; i < 50; ++i) text += "N" + std::to_string(i) + (i == 0 ? ",park," : ",waypoint,") + std::to_string(i) + ",0\n";
  return text;
}
std::string many_edges() {
  std::string text = "from,to\n";
  for (int i = 0; i + 1 < 50; ++i) text += "N" + std::to_string(i) + ",N" + std::to_string(i + 1) + "\n";
  return text;
}

class SpreadsheetFiles : public ::testing::Test {
 protected:
  std::vector<std::string> layout_problems(const std::string& nodes, const std::string& edges = kEdges) {
    dir_.write("nodes.csv", nodes);
    dir_.write("edges.csv", edges);
    return diagnostics_of([&] { load_layout_folder(dir_.path()); });
  }
  std::string at(const std::string& name, std::size_t line) const {
    return dir_.path(name) + ":" + std::to_string(line) + ": ";
  }
  std::string whole(const std::string& name) const { return dir_.path(name) + ": "; }
  // The problems of nodes.csv alone (edges.csv's one note aside).
  static std::size_t count_in(const std::vector<std::string>& lines, const std::string& prefix) {
    std::size_t n = 0;
    for (const auto& line : lines) n += line.rfind(prefix, 0) == 0 ? 1 : 0;
    return n;
  }
  test::ScratchFolder dir_;
};

TEST_F(SpreadsheetFiles, ASemicolonSeparatedFileIsOneLine) {
  const auto lines = layout_problems("id;kind;x_m;y_m\nP1;park;0;0\nA;waypoint;1,5;0\n");
  EXPECT_EQ(count_in(lines, dir_.path("nodes.csv")), 1u);
  EXPECT_TRUE(has_diagnostic(lines, at("nodes.csv", 1),
                             "the file is separated by ';' (as spreadsheets in many locales write CSV): save it "
                             "comma-separated"));
}

TEST_F(SpreadsheetFiles, ATabSeparatedFileIsOneLine) {
  const auto lines = layout_problems("id\tkind\tx_m\ty_m\nP1\tpark\t0\t0\n");
  EXPECT_EQ(count_in(lines, dir_.path("nodes.csv")), 1u);
  EXPECT_TRUE(has_diagnostic(lines, at("nodes.csv", 1), "the file is separated by tabs"));
}

TEST_F(SpreadsheetFiles, Utf16WithAByteOrderMarkIsOneLine) {
  const auto lines = layout_problems(utf16le("id,kind,x_m,y_m\r\nP1,park,0,0\r\n", true));
  EXPECT_EQ(count_in(lines, dir_.path("nodes.csv")), 1u);
  EXPECT_TRUE(has_diagnostic(lines, whole("nodes.csv"), "the file is UTF-16 text"));
  EXPECT_TRUE(has_diagnostic(lines, whole("nodes.csv"), "save it as 'CSV UTF-8'"));
}

TEST_F(SpreadsheetFiles, Utf16WithoutAByteOrderMarkIsKnownByItsNulBytes) {
  const auto lines = layout_problems(utf16le("id,kind,x_m,y_m\nP1,park,0,0\n", false));
  EXPECT_EQ(count_in(lines, dir_.path("nodes.csv")), 1u);
  EXPECT_TRUE(has_diagnostic(lines, whole("nodes.csv"), "the file has NUL bytes"));
}

TEST_F(SpreadsheetFiles, Latin1IsOneLineAtItsFirstBadByte) {
  // "Lager Süd" with ü as the Latin-1 byte 0xFC.
  const auto lines = layout_problems("id,kind,x_m,y_m,aliases\nP1,park,0,0,\nA,waypoint,3,0,Lager S\xFC" "d\nB,rack,3,4,\nC,rack,4,4,\n");
  EXPECT_EQ(count_in(lines, dir_.path("nodes.csv")), 1u);
  EXPECT_TRUE(has_diagnostic(lines, at("nodes.csv", 3), "the file is not UTF-8: byte 0xFC"));
  EXPECT_TRUE(has_diagnostic(lines, at("nodes.csv", 3), "Latin-1 or Windows-1252"));
}

TEST_F(SpreadsheetFiles, AUtf8ByteOrderMarkAndUtf8TextAreFine) {
  dir_.write("nodes.csv", "\xEF\xBB\xBFid,kind,x_m,y_m,aliases\nP1,park,0,0,S\xC3\xBC" "d\nA,waypoint,3,0,\nB,rack,3,4,\nC,rack,4,4,\n");
  dir_.write("edges.csv", kEdges);
  const Layout layout = load_layout_folder(dir_.path());
  EXPECT_EQ(layout.node(0).aliases.front(), "S\xC3\xBC" "d");
}

TEST(SpreadsheetText, OverlongAndSurrogateUtf8AreRefused) {
  EXPECT_THROW(parse_csv("a,b\n\xC0\xAF,1\n", "f.csv"), InputError);      // overlong '/'
  EXPECT_THROW(parse_csv("a,b\n\xED\xA0\x80,1\n", "f.csv"), InputError);  // a UTF-16 surrogate
  EXPECT_THROW(parse_csv("a,b\n\xE2\x82,1\n", "f.csv"), InputError);      // cut short
  EXPECT_EQ(parse_csv("a,b\n\xE2\x82\xAC,\xF0\x9F\x9A\x9A\n", "f.csv").size(), 2u);  // euro sign, a truck
}

TEST_F(SpreadsheetFiles, AHeaderTypoIsAFewLinesNotFifty) {
  const auto lines = layout_problems(many_nodes("id,kind,x,y_m"), many_edges());
  EXPECT_LE(lines.size(), 3u) << ::testing::PrintToString(lines);
  EXPECT_TRUE(has_diagnostic(lines, at("nodes.csv", 1), "unknown column 'x': did you mean 'x_m'?"));
  // The missing x_m is the same mistake: not a second line.
  for (const auto& line : lines) EXPECT_EQ(line.find("missing required column 'x_m'"), std::string::npos) << line;
  EXPECT_TRUE(has_diagnostic(lines, at("edges.csv", 1), "from and to (and length_m against the distance) were not "
                                                         "checked"));
}

TEST_F(SpreadsheetFiles, AnUnknownColumnWithNothingCloseListsTheKnownOnes) {
  const auto lines = layout_problems("id,kind,x_m,y_m,colour\nP1,park,0,0,red\n");
  EXPECT_TRUE(has_diagnostic(lines, at("nodes.csv", 1), "unknown column 'colour' (known columns: id, kind"));
}

TEST_F(SpreadsheetFiles, ATasksFileFromASpreadsheetIsOneLineToo) {
  dir_.write("nodes.csv", "id,kind,x_m,y_m\nP1,park,0,0\nA,waypoint,1,0\nB,rack,2,0\n");
  dir_.write("edges.csv", "from,to\nP1,A\nA,B\n");
  const Layout layout = load_layout_folder(dir_.path());
  const auto tasks = dir_.write("tasks.csv", "id;type;load;unload\n1;relocated;A;B\n2;relocated;B;A\n");
  const auto lines = diagnostics_of([&] { load_tasks(tasks, layout); });
  ASSERT_EQ(lines.size(), 1u) << ::testing::PrintToString(lines);
  EXPECT_TRUE(has_diagnostic(lines, tasks + ":1: ", "separated by ';'"));
}

}  // namespace
}  // namespace agvsim
