#include "plantkit/data_formats/json_depth.h"

#include <gtest/gtest.h>

#include "plantkit/data_formats/plant_graph_json.h"
#include "plantkit/data_formats/species.h"

namespace plantkit {
namespace {

std::string Nested(int depth) {
  return std::string(depth, '[') + "1" + std::string(depth, ']');
}

TEST(JsonDepthTest, CountsArraysAndObjectsNotStrings) {
  EXPECT_TRUE(CheckJsonDepth(Nested(kMaxJsonDepth), "a.json").ok());
  EXPECT_FALSE(CheckJsonDepth(Nested(kMaxJsonDepth + 1), "a.json").ok());
  // Brackets inside strings, escaped quotes included, do not count.
  const std::string in_string =
      "{\"k\": \"\\\"" + std::string(1000, '[') + "\"}";
  EXPECT_TRUE(CheckJsonDepth(in_string, "a.json").ok());
  Status s = CheckJsonDepth("{\n\"a\":\n" + Nested(100) + "}", "a.json");
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_EQ(s.message().rfind("a.json:3: JSON nested deeper than 64", 0), 0u)
      << s.message();
}

TEST(JsonDepthTest, SpeciesFileNestedHundredThousandLevelsIsRefused) {
  // Was a stack overflow (recursive dump of the unknown key).
  const std::string text =
      "{\"name\": \"x\", \"deep\": " + Nested(100000) + "}";
  Species species;
  Status s = ParseSpecies(text, "deep.json", &species);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("deep.json:1: JSON nested deeper"),
            std::string::npos)
      << s.message();
}

TEST(JsonDepthTest, PlantGraphJsonNestedDeepIsRefused) {
  PlantGraph graph;
  Status s = ParsePlantGraphJson("{\"nodes\": " + Nested(100000) + "}",
                                 "deep.json", &graph);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
}

TEST(JsonDepthTest, LibraryExceptionTextIsCleaned) {
  EXPECT_EQ(
      JsonErrorText("[json.exception.type_error.302] type must be number"),
      "type must be number");
  EXPECT_EQ(JsonErrorText(std::string(1000, 'x').c_str()).size(), 203u);
}

TEST(JsonDepthTest, MessagesOfBadJsonCarryNoLibraryPrefix) {
  Species species;
  Status s = ParseSpecies("{\"name\": 1e999}", "big.json", &species);
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.message().find("[json.exception"), std::string::npos)
      << s.message();
}

}  // namespace
}  // namespace plantkit
