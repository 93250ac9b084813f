// The CSV reader as people write CSV, strict numbers, header-checked tables and
// the capped diagnostic sink.
#include "agvsim/io/csv.hpp"
#include "agvsim/io/csv_table.hpp"
#include "agvsim/io/input_error.hpp"
#include "io_test_files.hpp"

#include <gtest/gtest.h>

namespace agvsim {
namespace {

using test::diagnostics_of;
using test::has_diagnostic;

std::vector<std::vector<std::string>> fields_of(const std::vector<CsvRow>& rows) {
  std::vector<std::vector<std::string>> out;
  for (const auto& row : rows) out.push_back(row.fields);
  return out;
}

using Fields = std::vector<std::vector<std::string>>;

TEST(CsvReader, QuotedFieldsKeepCommasAndDoubledQuotes) {
  const auto rows = parse_csv("id,name\n1,\"Rack, north \"\"A\"\"\"\n", "t.csv");
  EXPECT_EQ(fields_of(rows), (Fields{{"id", "name"}, {"1", "Rack, north \"A\""}}));
}

TEST(CsvReader, NewlineInsideQuotesBelongsToTheFieldAndLinesStayCounted) {
  const auto rows = parse_csv("a,b\n1,\"two\nlines\"\n3,4\n", "t.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1].fields[1], "two\nlines");
  EXPECT_EQ(rows[1].line, 2u);
  EXPECT_EQ(rows[2].line, 4u);
}

TEST(CsvReader, CrlfLineEndsLeaveNoCarriageReturns) {
  const auto rows = parse_csv("a,b\r\n1,2\r\n", "t.csv");
  EXPECT_EQ(fields_of(rows), (Fields{{"a", "b"}, {"1", "2"}}));
  EXPECT_EQ(rows[1].line, 2u);
}

TEST(CsvReader, SkipsUtf8ByteOrderMark) {
  const auto rows = parse_csv("\xEF\xBB\xBFid,kind\n", "t.csv");
  EXPECT_EQ(fields_of(rows), (Fields{{"id", "kind"}}));
}

TEST(CsvReader, SkipsBlankLinesButKeepsTheirLineNumbers) {
  const auto rows = parse_csv("a\n\n   \n\r\nb\n\n", "t.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].line, 1u);
  EXPECT_EQ(rows[1].line, 5u);
  EXPECT_EQ(rows[1].fields, std::vector<std::string>{"b"});
}

TEST(CsvReader, QuotedEmptyFieldIsNotABlankLine) {
  const auto rows = parse_csv("a\n\"\"\n", "t.csv");
  EXPECT_EQ(fields_of(rows), (Fields{{"a"}, {""}}));
}

TEST(CsvReader, TrimsUnquotedFieldsAndKeepsSpacesInsideQuotes) {
  const auto rows = parse_csv("  a  ,\t b\t, \" c \" \n", "t.csv");
  EXPECT_EQ(fields_of(rows), (Fields{{"a", "b", " c "}}));
}

TEST(CsvReader, TrailingCommaMakesAnEmptyLastField) {
  const auto rows = parse_csv("a,b,\n", "t.csv");
  EXPECT_EQ(fields_of(rows), (Fields{{"a", "b", ""}}));
}

TEST(CsvReader, UnterminatedQuoteIsReportedAtTheLineItOpens) {
  const auto lines = diagnostics_of([] { parse_csv("a,b\n1,\"open\nmore\nstill\n", "t.csv"); });
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_TRUE(has_diagnostic(lines, "t.csv:2: ", "unterminated quoted field"));
}

TEST(CsvReader, RefusesTextAfterAClosingQuote) {
  EXPECT_TRUE(has_diagnostic(diagnostics_of([] { parse_csv("a\n\"x\"y\n", "t.csv"); }),
                             "t.csv:2: ", "after a closing quote"));
}

TEST(CsvReader, RefusesAQuoteInsideAnUnquotedField) {
  EXPECT_TRUE(has_diagnostic(diagnostics_of([] { parse_csv("a\n\nab\"c\n", "t.csv"); }),
                             "t.csv:3: ", "quote inside an unquoted field"));
}

TEST(CsvReader, RefusesRowsWiderThanTheFieldLimit) {
  CsvLimits limits;
  limits.max_fields = 3;
  EXPECT_NO_THROW(parse_csv("a,b,c\n", "t.csv", limits));
  EXPECT_TRUE(has_diagnostic(diagnostics_of([&] { parse_csv("a,b,c\n1,2,3,4\n", "t.csv", limits); }),
                             "t.csv:2: ", "more than 3 fields"));
}

TEST(CsvReader, RefusesMoreRowsThanTheLimit) {
  CsvLimits limits;
  limits.max_rows = 2;
  EXPECT_TRUE(has_diagnostic(diagnostics_of([&] { parse_csv("a\nb\n\nc\n", "t.csv", limits); }),
                             "t.csv:4: ", "more than 2 rows"));
}

TEST(CsvReader, RefusesTextLargerThanTheByteLimit) {
  CsvLimits limits;
  limits.max_bytes = 8;
  EXPECT_TRUE(has_diagnostic(diagnostics_of([&] { parse_csv("a,b,c,d,e\n", "t.csv", limits); }),
                             "t.csv: ", "larger than the limit of 8 bytes"));
}

TEST(CsvReader, MissingFileIsNamedAsGiven) {
  test::ScratchFolder dir;
  const std::string path = dir.path("absent.csv");
  EXPECT_TRUE(has_diagnostic(diagnostics_of([&] { read_csv_file(path); }), path + ": ",
                             "no such file"));
}

TEST(CsvReader, FileTooLargeIsRefusedBeforeReading) {
  test::ScratchFolder dir;
  const std::string path = dir.write("big.csv", std::string(100, 'x'));
  CsvLimits limits;
  limits.max_bytes = 10;
  EXPECT_TRUE(has_diagnostic(diagnostics_of([&] { read_csv_file(path, limits); }), path + ": ",
                             "more than the limit of 10"));
}

TEST(CsvWriter, QuotedFieldsReadBackUnchanged) {
  for (const std::string field : {"plain", "with,comma", "say \"hi\"", "two\nlines", " padded ",
                                  "cr\r\nlf", ""}) {
    const auto rows = parse_csv("x," + csv_quoted(field) + "\n", "t.csv");
    ASSERT_EQ(rows.size(), 1u) << field;
    EXPECT_EQ(rows[0].fields.at(1), field);
  }
  EXPECT_EQ(csv_quoted("plain"), "plain");
}

TEST(StrictNumbers, ParseDoubleTakesOnlyAWholeFiniteNumber) {
  EXPECT_EQ(parse_double("1.5"), 1.5);
  EXPECT_EQ(parse_double("-2"), -2.0);
  EXPECT_EQ(parse_double("1e3"), 1000.0);
  for (const char* bad : {"", "1.5x", " 1", "1,5", "inf", "-inf", "nan", "1e999", "0x10", "--1"}) {
    EXPECT_FALSE(parse_double(bad).has_value()) << bad;
  }
}

TEST(StrictNumbers, ParseIntegerTakesOnlyAWholeNumberInRange) {
  EXPECT_EQ(parse_integer("12"), 12);
  EXPECT_EQ(parse_integer("-3"), -3);
  for (const char* bad : {"", "1.0", "1e3", "12a", "99999999999999999999"}) {
    EXPECT_FALSE(parse_integer(bad).has_value()) << bad;
  }
}

CsvSchema sample_schema() { return {{"id", "x_m"}, {"note"}}; }

TEST(CsvTable, ColumnsMayComeInAnyOrder) {
  DiagnosticSink sink;
  CsvTable table(parse_csv("x_m,note,id\n2.5,hello,A\n", "t.csv"), "t.csv", sample_schema(), sink);
  EXPECT_TRUE(sink.empty());
  ASSERT_EQ(table.size(), 1u);
  EXPECT_EQ(table.field(0, "id"), "A");
  EXPECT_EQ(table.field(0, "x_m"), "2.5");
  EXPECT_EQ(table.field(0, "note"), "hello");
}

TEST(CsvTable, ShortRowReadsMissingFieldsAsEmpty) {
  DiagnosticSink sink;
  CsvTable table(parse_csv("id,x_m,note\nA,1\n", "t.csv"), "t.csv", sample_schema(), sink);
  EXPECT_TRUE(sink.empty());
  EXPECT_EQ(table.field(0, "note"), "");
}

TEST(CsvTable, ReportsEveryHeaderProblemAtTheHeaderLine) {
  DiagnosticSink sink;
  const auto lines = diagnostics_of([&] {
    CsvTable table(parse_csv("\nid,colour,id\n", "t.csv"), "t.csv", sample_schema(), sink);
    EXPECT_FALSE(table.header_ok());
    sink.throw_if_any();
  });
  EXPECT_EQ(lines.size(), 3u);
  EXPECT_TRUE(has_diagnostic(lines, "t.csv:2: ", "unknown column 'colour'"));
  EXPECT_TRUE(has_diagnostic(lines, "t.csv:2: ", "column 'id' appears twice"));
  EXPECT_TRUE(has_diagnostic(lines, "t.csv:2: ", "missing required column 'x_m'"));
}

TEST(CsvTable, RowWithMoreFieldsThanTheHeaderIsReportedAndLeftOut) {
  DiagnosticSink sink;
  const auto lines = diagnostics_of([&] {
    CsvTable table(parse_csv("id,x_m\nA,1\nB,2,3\n", "t.csv"), "t.csv", sample_schema(), sink);
    EXPECT_EQ(table.size(), 1u);
    sink.throw_if_any();
  });
  EXPECT_TRUE(has_diagnostic(lines, "t.csv:3: ", "too many fields"));
}

TEST(CsvTable, EmptyFileNeedsAHeader) {
  DiagnosticSink sink;
  const auto lines = diagnostics_of([&] {
    CsvTable table(parse_csv("", "t.csv"), "t.csv", sample_schema(), sink);
    sink.throw_if_any();
  });
  EXPECT_TRUE(has_diagnostic(lines, "t.csv: ", "file is empty"));
}

TEST(CsvRecord, ReportsMissingAndNonNumericFieldsWithTheRowLine) {
  DiagnosticSink sink;
  const auto lines = diagnostics_of([&] {
    CsvTable table(parse_csv("id,x_m\n,abc\n", "t.csv"), "t.csv", sample_schema(), sink);
    CsvRecord record(table, 0, sink);
    EXPECT_FALSE(record.word("id", Presence::required).has_value());
    EXPECT_FALSE(record.real("x_m", Presence::required).has_value());
    EXPECT_FALSE(record.ok());
    sink.throw_if_any();
  });
  EXPECT_TRUE(has_diagnostic(lines, "t.csv:2: ", "missing value for 'id'"));
  EXPECT_TRUE(has_diagnostic(lines, "t.csv:2: ", "x_m 'abc' is not a finite number"));
}

TEST(DiagnosticSink, KeepsTheFirstFiftyAndCountsTheRest) {
  DiagnosticSink sink;
  for (std::size_t line = 1; line <= 60; ++line) sink.add("t.csv", line, "bad");
  EXPECT_EQ(sink.count(), 60u);
  const auto lines = diagnostics_of([&] { sink.throw_if_any(); });
  ASSERT_EQ(lines.size(), 51u);
  EXPECT_EQ(lines.front(), "t.csv:1: bad");
  EXPECT_EQ(lines[49], "t.csv:50: bad");
  EXPECT_NE(lines.back().find("10 more problems not shown"), std::string::npos) << lines.back();
}

TEST(DiagnosticSink, ThrowsNothingWhenEmpty) {
  DiagnosticSink sink;
  EXPECT_NO_THROW(sink.throw_if_any());
}

TEST(InputError, WhatListsEveryDiagnosticOnItsOwnLine) {
  const InputError error({{"a.csv", 3, "first"}, {"b.csv", 0, "second"}});
  EXPECT_STREQ(error.what(), "a.csv:3: first\nb.csv: second");
}

}  // namespace
}  // namespace agvsim
