#include "plantkit/data_formats/text_scan.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace plantkit {
namespace text {
namespace {

TEST(TextScanTest, LinesDropBomAndCarriageReturns) {
  const std::string buffer = "\xEF\xBB\xBFone\r\n\r\ntwo\nthree\r";
  LineScanner lines(buffer);
  std::vector<std::string> got;
  std::vector<int> numbers;
  std::string_view line;
  while (lines.Next(&line)) {
    got.emplace_back(line);
    numbers.push_back(lines.line_number());
  }
  EXPECT_EQ(got, (std::vector<std::string>{"one", "", "two", "three"}));
  EXPECT_EQ(numbers, (std::vector<int>{1, 2, 3, 4}));
  LineScanner empty("");
  EXPECT_FALSE(empty.Next(&line));
  EXPECT_EQ(empty.line_number(), 0);
  // A BOM only at the start is skipped; elsewhere it is data.
  LineScanner inner(
      "a\n\xEF\xBB\xBF"
      "b");
  ASSERT_TRUE(inner.Next(&line));
  ASSERT_TRUE(inner.Next(&line));
  EXPECT_EQ(line,
            "\xEF\xBB\xBF"
            "b");
}

TEST(TextScanTest, TrimLowerTokens) {
  EXPECT_EQ(Trim(" \t a b \r\v\f"), "a b");
  EXPECT_EQ(Trim(" \t "), "");
  EXPECT_EQ(Lower("Units: CM \xC9"), "units: cm \xC9");
  EXPECT_EQ(Tokens("  1.5\t-2  +3 "),
            (std::vector<std::string_view>{"1.5", "-2", "+3"}));
  EXPECT_TRUE(Tokens(" \t").empty());
}

TEST(TextScanTest, NumbersAreWholeFiniteAndLocaleFree) {
  double d = -1;
  EXPECT_EQ(ParseDouble("+1.25e-3", &d), NumberError::kOk);
  EXPECT_EQ(d, 1.25e-3);
  EXPECT_EQ(ParseDouble("-0.5", &d), NumberError::kOk);
  EXPECT_EQ(d, -0.5);
  EXPECT_EQ(ParseDouble("1,5", &d), NumberError::kNotANumber);
  EXPECT_EQ(ParseDouble("1.5x", &d), NumberError::kNotANumber);
  EXPECT_EQ(ParseDouble("", &d), NumberError::kNotANumber);
  EXPECT_EQ(ParseDouble("+", &d), NumberError::kNotANumber);
  EXPECT_EQ(ParseDouble("++1", &d), NumberError::kNotANumber);
  EXPECT_EQ(ParseDouble("1e999", &d), NumberError::kOutOfRange);
  EXPECT_EQ(ParseDouble("nan", &d), NumberError::kNonFinite);
  EXPECT_EQ(ParseDouble("-inf", &d), NumberError::kNonFinite);
  EXPECT_EQ(d, -0.5);  // untouched by failures
  EXPECT_FALSE(ParseFiniteDouble("inf", &d));
  std::int64_t i = 0;
  EXPECT_TRUE(ParseInt64("+42", &i));
  EXPECT_EQ(i, 42);
  EXPECT_TRUE(ParseInt64("-9000000000", &i));
  EXPECT_EQ(i, -9000000000LL);
  EXPECT_FALSE(ParseInt64("4.0", &i));
  EXPECT_FALSE(ParseInt64("99999999999999999999", &i));
  int n = 0;
  EXPECT_TRUE(ParseInt("-7", &n));
  EXPECT_EQ(n, -7);
  EXPECT_FALSE(ParseInt("3000000000", &n));
}

TEST(TextScanTest, QuoteIsShortAndPrintable) {
  EXPECT_EQ(Quote("abc"), "'abc'");
  EXPECT_EQ(Quote("a\tb\xff"), "'a\\x09b\\xff'");
  EXPECT_EQ(Quote(std::string(100, 'x'), 5), "'xxxxx...'");
}

}  // namespace
}  // namespace text
}  // namespace plantkit
