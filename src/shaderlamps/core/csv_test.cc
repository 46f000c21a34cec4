#include "shaderlamps/core/csv.h"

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
