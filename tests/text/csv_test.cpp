// The one CSV rule (text/csv.h): what is quoted, and that what is written reads back the same.
#include "text/csv.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace qs::text {
namespace {

TEST(CsvField, QuotesOnlyWhatNeedsIt) {
  EXPECT_EQ(csv_field("max"), "max");
  EXPECT_EQ(csv_field("runs/max/seed_5_x0/F0.3000"), "runs/max/seed_5_x0/F0.3000");
  EXPECT_EQ(csv_field(""), "");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_field("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(csv_field("cr\r"), "\"cr\r\"");
}

TEST(CsvRow, WritesFieldsNumbersAndMissingValues) {
  const std::string line = CsvRow()
                               .text("a,b")
                               .number(0.1)
                               .number(std::int64_t{-3})
                               .number(std::uint64_t{18446744073709551615ULL})
                               .number(std::optional<double>())
                               .number(std::optional<double>(2.5))
                               .number(1e-300)
                               .line();
  EXPECT_EQ(line, "\"a,b\",0.1,-3,18446744073709551615,,2.5,1e-300\n");
  EXPECT_EQ(CsvRow().number(std::numeric_limits<double>::quiet_NaN()).line(), "nan\n");
  EXPECT_EQ(csv_header({"x", "y"}), "x,y\n");
}

TEST(ReadCsv, ReadsBackWhatIsWritten) {
  const std::vector<std::string> awkward = {"plain", "a,b", "q\"uote", "two\nlines", "", " pad "};
  std::string table = csv_header({"name", "value"});
  for (const std::string& s : awkward)
    table += CsvRow().text(s).number(0.30000000000000004).line();
  const std::vector<CsvRecord> rows = read_csv(table);
  ASSERT_EQ(rows.size(), awkward.size() + 1);
  EXPECT_EQ(rows[0].fields, (std::vector<std::string>{"name", "value"}));
  for (std::size_t i = 0; i < awkward.size(); ++i) {
    ASSERT_EQ(rows[i + 1].fields.size(), 2u);
    EXPECT_EQ(rows[i + 1].fields[0], awkward[i]);
    EXPECT_EQ(std::stod(rows[i + 1].fields[1]), 0.30000000000000004);
  }
  // The row after the one with a line break inside a quote starts a line later.
  EXPECT_EQ(rows[4].line, 5u);
  EXPECT_EQ(rows[5].line, 7u);
}

TEST(ReadCsv, SkipsBlankLinesReadsCrlfAndFindsUnclosedQuotes) {
  const std::vector<CsvRecord> rows = read_csv("a,b\r\n\r\n  \t\n1,2\r\n\"3\",4");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1].fields, (std::vector<std::string>{"1", "2"}));
  EXPECT_EQ(rows[1].line, 4u);
  EXPECT_EQ(rows[2].fields, (std::vector<std::string>{"3", "4"}));
  EXPECT_TRUE(read_csv("").empty());
  try {
    read_csv("a,b\n1,\"open\n2,3\n");
    FAIL() << "an unclosed quote was accepted";
  } catch (const CsvSyntaxError& e) {
    EXPECT_EQ(e.line, 2u);
  }
}

}  // namespace
}  // namespace qs::text
