#include "plantkit/data_formats/digitizer_text.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "common/test_util.h"

namespace plantkit {
namespace {

TEST(DigitizerText, DefaultUnitIsMetres) {
  DigitizerRecording rec;
  ASSERT_TRUE(ParseDigitizerText("1 2 3\n", "a.txt", &rec).ok());
  EXPECT_FALSE(rec.unit_declared);
  EXPECT_EQ(rec.declared_unit, LengthUnit::kMetre);
  ASSERT_EQ(rec.points.size(), 1u);
  EXPECT_EQ(rec.points[0].position, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(rec.points[0].line, 1);
  EXPECT_FALSE(rec.points[0].has_angles);
}

TEST(DigitizerText, UnitsConvertToMetres) {
  struct Case {
    const char* header;
    double factor;
  } cases[] = {{"# units: mm", 0.001},
               {"# units: cm", 0.01},
               {"#UNITS : M", 1.0},
               {"# units:in", 0.0254}};
  for (const Case& c : cases) {
    DigitizerRecording rec;
    ASSERT_TRUE(
        ParseDigitizerText(std::string(c.header) + "\n10 -20 30\n", "u", &rec)
            .ok())
        << c.header;
    EXPECT_TRUE(rec.unit_declared);
    ASSERT_EQ(rec.points.size(), 1u);
    EXPECT_NEAR(rec.points[0].position.x(), 10 * c.factor, 1e-15);
    EXPECT_NEAR(rec.points[0].position.y(), -20 * c.factor, 1e-15);
    EXPECT_NEAR(rec.points[0].position.z(), 30 * c.factor, 1e-15);
    EXPECT_EQ(rec.points[0].line, 2);
  }
}

TEST(DigitizerText, CommentsBlankLinesCrlfAnglesAndLineNumbers) {
  const std::string text =
      "\xEF\xBB\xBF# header comment\r\n"
      "# units: cm\r\n"
      "\r\n"
      "  1\t2  3   # trailing comment\r\n"
      "\t\r\n"
      "4 5 6 10 -20.5 +30\r\n"
      "7e0 8.0 -9";  // no final newline
  DigitizerRecording rec;
  Status s = ParseDigitizerText(text, "p.txt", &rec);
  ASSERT_TRUE(s.ok()) << s.ToString();
  ASSERT_EQ(rec.points.size(), 3u);
  EXPECT_EQ(rec.points[0].line, 4);
  EXPECT_EQ(rec.points[1].line, 6);
  EXPECT_EQ(rec.points[2].line, 7);
  EXPECT_NEAR(rec.points[0].position.z(), 0.03, 1e-15);
  EXPECT_TRUE(rec.points[1].has_angles);
  EXPECT_EQ(rec.points[1].angles_deg, Eigen::Vector3d(10, -20.5, 30));
  EXPECT_NEAR(rec.points[2].position.z(), -0.09, 1e-15);
}

TEST(DigitizerText, ErrorsNameFileAndLine) {
  struct Case {
    const char* text;
    const char* message;
  } cases[] = {
      {"1 2 3\n\n1 2\n", "plant.txt:3: expected 3 or 6 numbers, got 2"},
      {"1 2 3 4\n", "plant.txt:1: expected 3 or 6 numbers, got 4"},
      {"1 2 3 4 5 6 7\n", "plant.txt:1: expected 3 or 6 numbers, got 7"},
      {"1 2 x\n", "plant.txt:1: not a number: 'x'"},
      {"1,5 2 3\n", "plant.txt:1: not a number: '1,5'"},
      {"1 nan 3\n", "plant.txt:1: non-finite number 'nan'"},
      {"1 2 1e999\n", "plant.txt:1: number out of range: '1e999'"},
      {"# units: ft\n",
       "plant.txt:1: unknown unit 'ft' (expected mm, cm, m or in)"},
      {"1 2 3\n# units: cm\n",
       "plant.txt:2: the units header must come before the first point"},
      {"# units: cm\n# units: mm\n",
       "plant.txt:2: units declared twice (cm then mm)"},
      {"# undo\n", "plant.txt:1: '# undo' with no point to cancel"},
  };
  for (const Case& c : cases) {
    DigitizerRecording rec;
    Status s = ParseDigitizerText(c.text, "plant.txt", &rec);
    EXPECT_EQ(s.code(), StatusCode::kInvalidInput) << c.text;
    EXPECT_EQ(s.message(), c.message) << c.text;
  }
}

TEST(DigitizerText, UndoCancelsTheLatestPoint) {
  DigitizerRecording rec;
  ASSERT_TRUE(ParseDigitizerText("1 1 1\n2 2 2\n# undo\n3 3 3\n# UNDO\n4 4 4\n",
                                 "j.txt", &rec)
                  .ok());
  ASSERT_EQ(rec.points.size(), 2u);
  EXPECT_EQ(rec.points[0].position, Eigen::Vector3d(1, 1, 1));
  EXPECT_EQ(rec.points[1].position, Eigen::Vector3d(4, 4, 4));
  EXPECT_EQ(rec.points[1].line, 6);
  EXPECT_EQ(rec.undone_points, 2);
  // "# undo this" is an ordinary comment.
  ASSERT_TRUE(ParseDigitizerText("1 1 1\n# undo this\n", "j.txt", &rec).ok());
  EXPECT_EQ(rec.points.size(), 1u);
}

TEST(DigitizerText, FormatIsStable) {
  DigitizerPoint p;
  p.position = Eigen::Vector3d(0.012, -0.0035, 0.45);
  EXPECT_EQ(FormatDigitizerLine(p), "0.012000 -0.003500 0.450000\n");
  p.has_angles = true;
  p.angles_deg = Eigen::Vector3d(12.5, -3.25, 0.0);
  EXPECT_EQ(FormatDigitizerLine(p),
            "0.012000 -0.003500 0.450000 12.500 -3.250 0.000\n");
  EXPECT_EQ(DigitizerTextHeader(),
            "# plantkit digitizer text v1\n# units: m\n");
}

TEST(DigitizerText, WriteReadRoundTrip) {
  DigitizerRecording in;
  ASSERT_TRUE(
      ReadDigitizerText(testing::DataPath("digitizer/young_apple.txt"), &in)
          .ok());
  ASSERT_EQ(in.points.size(), 29u);
  in.points[3].has_angles = true;
  in.points[3].angles_deg = Eigen::Vector3d(90.0, -45.125, 180.0);
  const std::string path =
      testing::TempDir("digitizer_text_roundtrip") + "/out.txt";
  ASSERT_TRUE(WriteDigitizerText(path, in).ok());
  DigitizerRecording back;
  ASSERT_TRUE(ReadDigitizerText(path, &back).ok());
  EXPECT_TRUE(back.unit_declared);
  EXPECT_EQ(back.declared_unit, LengthUnit::kMetre);
  ASSERT_EQ(back.points.size(), in.points.size());
  for (size_t i = 0; i < in.points.size(); ++i) {
    // 6 decimals in metres: 0.5 µm rounding.
    EXPECT_LE((back.points[i].position - in.points[i].position).norm(), 1e-6);
    EXPECT_EQ(back.points[i].has_angles, in.points[i].has_angles);
    EXPECT_EQ(back.points[i].line, static_cast<int>(i) + 3);
  }
  EXPECT_EQ(back.points[3].angles_deg, in.points[3].angles_deg);
  // Appending formatted lines to the header gives a readable journal.
  std::ostringstream journal;
  journal << DigitizerTextHeader();
  for (const DigitizerPoint& p : in.points) journal << FormatDigitizerLine(p);
  DigitizerRecording again;
  ASSERT_TRUE(ParseDigitizerText(journal.str(), "j", &again).ok());
  EXPECT_EQ(again.points.size(), in.points.size());
}

TEST(DigitizerText, MissingFileIsNotFound) {
  DigitizerRecording rec;
  Status s = ReadDigitizerText("/nonexistent/plant.txt", &rec);
  EXPECT_EQ(s.code(), StatusCode::kNotFound);
  EXPECT_NE(s.message().find("/nonexistent/plant.txt"), std::string::npos);
}

}  // namespace
}  // namespace plantkit
