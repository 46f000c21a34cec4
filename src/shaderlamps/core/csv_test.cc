#include "shaderlamps/core/csv.h"

#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "shaderlamps/core/error.h"

namespace shaderlamps {
namespace {

TEST(ParseCsv, ReadsHeaderRowsAndLineNumbers) {
  const CsvTable table = ParseCsv("# clicks\nid,x,u\n\n1, 0.5 ,10\n2,1e-3,20\n", "f.csv");
  ASSERT_EQ(table.header.size(), 3u);
  EXPECT_EQ(table.Column("u"), 2);
  EXPECT_EQ(table.Column("w"), -1);
  ASSERT_EQ(table.rows.size(), 2u);
  EXPECT_EQ(table.rows[0].line, 4);
  EXPECT_DOUBLE_EQ(table.GetDouble(table.rows[0], 1), 0.5);
  EXPECT_DOUBLE_EQ(table.GetDouble(table.rows[1], 1), 1e-3);
}

// A spreadsheet's "CSV UTF-8" starts with a byte order mark; its CRLF line ends are trimmed.
TEST(ParseCsv, ByteOrderMarkAndCrlfAreNotPartOfTheFields) {
  const CsvTable table = ParseCsv("\xEF\xBB\xBFid,x\r\nf01,0.25\r\n", "s.csv");
  EXPECT_EQ(table.Column("id"), 0);
  EXPECT_EQ(table.header[1], "x");
  ASSERT_EQ(table.rows.size(), 1u);
  EXPECT_EQ(table.rows[0].fields[0], "f01");
  EXPECT_DOUBLE_EQ(table.GetDouble(table.rows[0], 1), 0.25);
}

// Columns separated by ';' or tabs (a spreadsheet set to a decimal comma) are named as such
// instead of as a header without the expected columns.
TEST(ParseCsv, OtherColumnSeparatorsAreNamed) {
  for (const auto& [text, message] :
       {std::pair<std::string, std::string>{"id;x;u\n1;0,5;10\n", "e.csv:1: header 'id;x;u' has its columns separated by ';', expected commas"},
        {"# clicks\nid\tx\tu\n", "e.csv:2: header 'id\tx\tu' has its columns separated by '\\t', expected commas"}}) {
    try {
      ParseCsv(text, "e.csv");
      ADD_FAILURE() << text;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), message);
    }
  }
}

TEST(ParseCsv, BadInputNamesFileAndLine) {
  EXPECT_THROW(ParseCsv("", "e.csv"), InputError);
  try {
    ParseCsv("a,b\n1,2\n3\n", "f.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "f.csv:3: has 1 fields, expected 2 as in the header");
  }
  const CsvTable table = ParseCsv("a,b\n1,nan\n2,abc\n", "g.csv");
  EXPECT_THROW(table.GetDouble(table.rows[0], 1), InputError);
  try {
    table.GetDouble(table.rows[1], 1);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "g.csv:3: column 'b' is 'abc', expected a finite number");
  }
}

}  // namespace
}  // namespace shaderlamps
