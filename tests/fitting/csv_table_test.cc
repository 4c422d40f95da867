#include "plantkit/data_formats/csv_table.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <random>

#include "common/test_util.h"

namespace plantkit {
namespace {

TEST(CsvTableTest, CommaQuotesCrlfBom) {
  MeasurementTable t;
  ASSERT_TRUE(ParseCsvTable("\xEF\xBB\xBFrank, \"name, full\",len\r\n"
                            "1,\"a \"\"b\"\"\", 2.5\r\n\r\n2,c,3\n",
                            "t.csv", &t)
                  .ok());
  ASSERT_EQ(t.columns, (std::vector<std::string>{"rank", "name, full", "len"}));
  ASSERT_EQ(t.num_rows(), 2);
  EXPECT_EQ(t.rows[0][1], "a \"b\"");
  EXPECT_EQ(t.rows[0][2], "2.5");
  std::vector<double> len;
  ASSERT_TRUE(t.NumericColumn("len", &len).ok());
  EXPECT_EQ(len, (std::vector<double>{2.5, 3}));
}

TEST(CsvTableTest, SemicolonDetected) {
  MeasurementTable t;
  ASSERT_TRUE(ParseCsvTable("a;b\n1.5;2,5\n", "t.csv", &t).ok());
  ASSERT_EQ(t.columns.size(), 2u);
  EXPECT_EQ(t.rows[0][1], "2,5");  // kept as text, not a '.' number
  std::vector<double> b;
  const Status st = t.NumericColumn("b", &b);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("t.csv:2"), std::string::npos) << st.message();
}

TEST(CsvTableTest, ErrorsNameFileAndLine) {
  MeasurementTable t;
  Status st = ParseCsvTable("a,b\n1,2\n3\n", "m.csv", &t);
  EXPECT_EQ(st.code(), StatusCode::kInvalidInput);
  EXPECT_NE(st.message().find("m.csv:3"), std::string::npos) << st.message();
  st = ParseCsvTable("a,b\n\"1,2\n", "m.csv", &t);
  EXPECT_NE(st.message().find("m.csv:2: unterminated"), std::string::npos)
      << st.message();
  st = ParseCsvTable("", "e.csv", &t);
  EXPECT_NE(st.message().find("empty"), std::string::npos);
  st = ParseCsvTable("a,a\n1,2\n", "d.csv", &t);
  EXPECT_NE(st.message().find("duplicate"), std::string::npos);
  st = ParseCsvTable("a,b\n\"x\"y,2\n", "q.csv", &t);
  EXPECT_FALSE(st.ok());
}

TEST(CsvTableTest, DuplicateColumnNamedWithBothPositions) {
  // 5000 distinct names, then column 4001 repeats column 1234: the message
  // names the first repetition and both 1-based columns.
  std::string header;
  for (int c = 0; c < 5000; ++c) {
    header += (c ? "," : "") + std::string("c") +
              std::to_string(c == 4000 ? 1233 : c);
  }
  header += ",c1233\n";  // a second, later repetition is not the one named
  MeasurementTable t;
  Status st = ParseCsvTable(header, "wide.csv", &t);
  ASSERT_EQ(st.code(), StatusCode::kInvalidInput);
  EXPECT_NE(st.message().find("wide.csv:1"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("'c1233' (columns 1234 and 4001)"),
            std::string::npos)
      << st.message();
  // Distinct names that collide in few hash bits still all read.
  header.clear();
  for (int c = 0; c < 5000; ++c) header += (c ? "," : "") + std::to_string(c);
  ASSERT_TRUE(ParseCsvTable(header + "\n", "ok.csv", &t).ok());
  EXPECT_EQ(t.columns.size(), 5000u);
}

TEST(CsvTableTest, FirstDuplicateOfWideHeadersMatchesAPlainSearch) {
  // Headers wide enough to be split into many hash buckets, with a few
  // repeated names at random places: the message names the repetition with
  // the smallest column and its name's first column, as a map would find.
  for (int n : {40, 4000, 30000, 120000}) {
    for (unsigned seed = 1; seed <= 4; ++seed) {
      std::mt19937 rng(seed * 7919u + static_cast<unsigned>(n));
      std::vector<std::string> names(n);
      for (int c = 0; c < n; ++c) names[c] = "c" + std::to_string(c);
      for (int k = 0; k < 3; ++k) {
        const int a = static_cast<int>(rng() % n),
                  b = static_cast<int>(rng() % n);
        if (a != b) names[std::max(a, b)] = names[std::min(a, b)];
      }
      std::map<std::string, int> seen;
      int first = -1, second = -1;
      for (int c = 0; c < n && second < 0; ++c) {
        const auto it = seen.emplace(names[c], c).first;
        if (it->second != c) {
          first = it->second;
          second = c;
        }
      }
      std::string header;
      for (int c = 0; c < n; ++c) header += (c ? "," : "") + names[c];
      MeasurementTable t;
      const Status st = ParseCsvTable(header + "\n", "wide.csv", &t);
      SCOPED_TRACE("n=" + std::to_string(n) + " seed " + std::to_string(seed));
      if (second < 0) {
        EXPECT_TRUE(st.ok()) << st.message();
        continue;
      }
      ASSERT_FALSE(st.ok());
      EXPECT_NE(st.message().find("'" + names[second] + "' (columns " +
                                  std::to_string(first + 1) + " and " +
                                  std::to_string(second + 1) + ")"),
                std::string::npos)
          << st.message();
    }
  }
}

TEST(CsvTableTest, WriteReadRoundTrip) {
  MeasurementTable t;
  t.columns = {"rank", "note", "x"};
  t.rows = {{"1", "plain", "1.5"},
            {"2", "with, comma \"q\"", " padded "},
            {"3", "line\nbreak", ""}};
  const std::string dir = testing::TempDir("csv_table");
  const std::string path = dir + "/t.csv";
  ASSERT_TRUE(WriteCsvTable(path, t).ok());
  MeasurementTable back;
  ASSERT_TRUE(ReadCsvTable(path, &back).ok());
  EXPECT_EQ(back.columns, t.columns);
  EXPECT_EQ(back.rows, t.rows);
  EXPECT_EQ(back.source, path);
  EXPECT_FALSE(ReadCsvTable(dir + "/missing.csv", &back).ok());
}

TEST(CsvTableTest, ReadsTheFujiLeafTable) {
  MeasurementTable t;
  ASSERT_TRUE(
      ReadCsvTable(
          testing::DataPath("allometry/vmapplet_fuji_digitized/leaves.csv"), &t)
          .ok());
  EXPECT_EQ(t.num_rows(), 2563);
  EXPECT_EQ(t.columns.size(), 18u);
  EXPECT_EQ(t.columns[0], "#");
  EXPECT_GE(t.ColumnIndex("L feuille(mm)"), 0);
}

}  // namespace
}  // namespace plantkit
