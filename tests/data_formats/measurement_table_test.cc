#include "plantkit/data_formats/measurement_table.h"

#include <gtest/gtest.h>

namespace plantkit {
namespace {

MeasurementTable SmallTable() {
  MeasurementTable t;
  t.source = "shoots.csv";
  t.columns = {"cultivar", "rank", "length_cm"};
  t.rows = {{"Fuji", "1", "4.5"}, {"Gala", "2", "x"}};
  return t;
}

TEST(MeasurementTable, TextColumnKeepsCellsInRowOrder) {
  std::vector<std::string> cultivars;
  ASSERT_TRUE(SmallTable().TextColumn("cultivar", &cultivars).ok());
  EXPECT_EQ(cultivars, (std::vector<std::string>{"Fuji", "Gala"}));
}

TEST(MeasurementTable, MissingColumnNamesSourceAndColumnsPresent) {
  std::vector<std::string> text;
  const Status s = SmallTable().TextColumn("plant", &text);
  EXPECT_EQ(s.code(), StatusCode::kNotFound);
  EXPECT_EQ(
      s.message(),
      "shoots.csv: no column 'plant' (columns: cultivar, rank, length_cm)");
  EXPECT_EQ(SmallTable().RequireColumn("plant").message(), s.message());
  EXPECT_TRUE(SmallTable().RequireColumn("rank").ok());
}

TEST(MeasurementTable, NumericColumnNamesTheLineOfABadCell) {
  std::vector<double> values;
  const Status s = SmallTable().NumericColumn("length_cm", &values);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("shoots.csv:3:"), std::string::npos)
      << s.message();
}

}  // namespace
}  // namespace plantkit
