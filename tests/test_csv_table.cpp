// The CSV reader every part of hpsim reads with: quoted fields (commas, quotes and line
// breaks inside them), CRLF lines, the line each row starts on, and fields quoted by
// csv_field() reading back as they were.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "framework/io/csv_table.hpp"
#include "tests/temporary_folder.hpp"

namespace hpsim {
namespace {

std::vector<CsvRow> rows_of(const std::string& text) {
  std::istringstream in(text);
  CsvReader reader(in);
  std::vector<CsvRow> rows;
  for (CsvRow row; reader.next(row);) rows.push_back(row);
  return rows;
}

using Fields = std::vector<std::string>;

TEST(CsvReader, QuotedFieldsHoldCommasAndQuotes) {
  const std::vector<CsvRow> rows = rows_of("a,b,c\n\"x,y\",\"say \"\"hi\"\"\",3\n");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].fields, (Fields{"a", "b", "c"}));
  EXPECT_EQ(rows[1].fields, (Fields{"x,y", "say \"hi\"", "3"}));
  EXPECT_EQ(rows[1].text, "\"x,y\",\"say \"\"hi\"\"\",3");
}

TEST(CsvReader, AQuotedLineBreakContinuesTheRowAndLinesAreCountedInTheFile) {
  const std::vector<CsvRow> rows = rows_of("name,note\none,\"two\nlines\"\n\nlast,x");
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[1].line, 2);
  EXPECT_EQ(rows[1].fields, (Fields{"one", "two\nlines"}));
  // A blank line is a row of one empty field: a reader decides whether it is a mistake.
  EXPECT_EQ(rows[2].line, 4);
  EXPECT_EQ(rows[2].text, "");
  EXPECT_EQ(rows[2].fields, (Fields{""}));
  // The last line needs no line break.
  EXPECT_EQ(rows[3].line, 5);
  EXPECT_EQ(rows[3].fields, (Fields{"last", "x"}));
}

TEST(CsvReader, CarriageReturnsOfCrlfLinesAreDropped) {
  const std::vector<CsvRow> rows = rows_of("a,b\r\n1,2\r\n");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].fields, (Fields{"a", "b"}));
  EXPECT_EQ(rows[1].fields, (Fields{"1", "2"}));
  EXPECT_EQ(rows[1].text, "1,2");
}

TEST(CsvReader, EveryFieldQuotedByCsvFieldReadsBackAsItWas) {
  const Fields texts = {"plain", "m/s^2", "a,b", "say \"hi\"", "two\nlines", "cr\rlf", ""};
  std::string line;
  for (const std::string& text : texts) {
    if (!line.empty()) line += ',';
    line += csv_field(text);
  }
  EXPECT_EQ(csv_field("m/s^2"), "m/s^2");
  const std::vector<CsvRow> rows = rows_of(line + "\n");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].fields, texts);
}

TEST(CsvNumber, TheWholeFieldMustBeANumber) {
  EXPECT_EQ(csv_number("0.5"), 0.5);
  EXPECT_EQ(csv_number("-1e-3"), -1e-3);
  EXPECT_TRUE(std::isnan(*csv_number("nan")));
  EXPECT_TRUE(std::isnan(*csv_number("-nan")));
  EXPECT_EQ(csv_number("inf"), INFINITY);
  for (const char* field : {"", "0.7x", "abc", " 1", "1 "}) {
    EXPECT_FALSE(csv_number(field)) << "'" << field << "'";
  }
}

class CsvTableFile : public testing::TemporaryFolderTest {};

TEST_F(CsvTableFile, QuotedNamesAndBlankLinesRead) {
  const std::string path = (folder_ / "table.csv").string();
  std::ofstream(path) << "time,\"a,b\"\n0,1.5\n\n0.1,nan\n";
  const CsvTable table = read_csv(path);
  EXPECT_EQ(table.names, (Fields{"time", "a,b"}));
  EXPECT_EQ(table.column("time"), (std::vector<double>{0.0, 0.1}));
  EXPECT_EQ(table.column("a,b").at(0), 1.5);
  EXPECT_TRUE(std::isnan(table.column("a,b").at(1)));
}

TEST_F(CsvTableFile, AMalformedRowIsNamedByFileAndLine) {
  const std::string path = (folder_ / "table.csv").string();
  const std::vector<std::pair<std::string, std::string>> broken = {
      {"t,x\n0,1\n\n0.1\n", path + ":4: 1 fields, expected 2"},
      {"t,x\n0,1\n0.1,one\n", path + ":3: 'one' is not a number"},
      {"", path + ": empty file"},
  };
  for (const auto& [text, expected] : broken) {
    std::ofstream(path) << text;
    try {
      read_csv(path);
      ADD_FAILURE() << "read: " << text;
    } catch (const std::runtime_error& error) {
      EXPECT_EQ(error.what(), expected);
    }
  }
}

}  // namespace
}  // namespace hpsim
