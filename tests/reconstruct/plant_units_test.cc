// Units of plant files: a file's own declaration (digitizer `# units:`, an MTG
// units comment, a sibling .drf dressing file) wins over --units; without one
// the assumed unit is named once. The same small plant is written here in cm
// (with a units comment; with a .drf and --units cm), in m, and in mm with no
// declaration at all: it must come out identical, in metres.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "common/test_util.h"
#include "plantkit/data_formats/dressing_file.h"
#include "plantkit/reconstruct/read_plant.h"

namespace plantkit {
namespace {

// Trunk 30 cm with a lateral of 7.07 cm at 20 cm; diameters 2, 1.5, 1, 0.5
// cm. `scale` converts cm to the file's unit; the diameter gets its own.
std::string PlantMtg(const std::string& comment,
                     double scale,
                     double diameter_scale,
                     bool int_diameter) {
  auto n = [](double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  };
  auto d = [&](double cm) {
    return int_diameter
               ? std::to_string(static_cast<int>(cm * diameter_scale + 0.5))
               : n(cm * diameter_scale);
  };
  std::string t = comment;
  t += "CODE:\tFORM-A\nCLASSES:\nSYMBOL\tSCALE\tDECOMPOSITION\tINDEXATION\t"
       "DEFINITION\n$\t0\tFREE\tFREE\tIMPLICIT\nP\t1\tCONNECTED\tFREE\tEXPLICIT"
       "\nE\t2\tNONE\tFREE\tEXPLICIT\nDESCRIPTION:\nLEFT\tRIGHT\tRELTYPE\tMAX\n"
       "FEATURES:\nNAME\tTYPE\nXX\tREAL\nYY\tREAL\nZZ\tREAL\nTopDia\t";
  t += int_diameter ? "INT\n" : "REAL\n";
  t += "MTG:\nENTITY-CODE\t\tXX\tYY\tZZ\tTopDia\n";
  t += "/P1\t\t0\t0\t0\t\n";
  t += "^/E1\t\t0\t0\t" + n(10 * scale) + "\t" + d(2) + "\n";
  t += "^<E2\t\t0\t0\t" + n(20 * scale) + "\t" + d(1.5) + "\n";
  t +=
      "\t+E3\t" + n(5 * scale) + "\t0\t" + n(25 * scale) + "\t" + d(0.5) + "\n";
  t += "^<E4\t\t0\t0\t" + n(30 * scale) + "\t" + d(1) + "\n";
  return t;
}

void Write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

void ExpectPlantInMetres(const PlantGraph& g, const std::string& what) {
  ASSERT_EQ(g.size(), 5) << what;
  EXPECT_NEAR(g.node(1).position.z(), 0.10, 1e-12) << what;
  EXPECT_NEAR(g.node(2).position.z(), 0.20, 1e-12) << what;
  EXPECT_NEAR(g.node(4).position.z(), 0.30, 1e-12) << what;
  EXPECT_NEAR(g.node(3).position.x(), 0.05, 1e-12) << what;
  EXPECT_NEAR(g.node(1).radius, 0.010, 1e-12) << what;
  EXPECT_NEAR(g.node(2).radius, 0.0075, 1e-12) << what;
  EXPECT_NEAR(g.node(3).radius, 0.0025, 1e-12) << what;
  EXPECT_EQ(g.node(3).radius_source, ValueSource::kMeasured) << what;
}

TEST(PlantUnits, SamePlantInMetresWhateverTheFileSays) {
  const std::string dir = testing::TempDir("plant_units");
  // cm, declared by a comment; REAL diameters in the length unit.
  Write(dir + "/cm_comment.mtg", PlantMtg("# units: cm\n", 1.0, 1.0, false));
  // cm with a walnut-like dressing file: INT diameters in mm (DiameterUnit =
  // 10, tenths of the length unit); the length unit itself given by --units.
  Write(dir + "/cm_drf.mtg", PlantMtg("", 1.0, 10.0, true));
  Write(dir + "/cm_drf.drf",
        "# Dressing file\nDiameterUnit = 10\t\nLengthUnit = 1\n");
  // m, declared the way plantkit's own writer says it.
  Write(dir + "/m.mtg",
        PlantMtg("# plantkit MTG export: length_unit=m diameter_unit=m\n", 0.01,
                 0.01, false));
  // mm and nothing declared: REAL diameters, mm assumed.
  Write(dir + "/none.mtg", PlantMtg("#a plant\n", 10.0, 10.0, false));

  struct Case {
    const char* file;
    const char* option;
    bool assumed;
  } cases[] = {{"cm_comment.mtg", "auto", false},
               {"cm_drf.mtg", "cm", false},
               {"m.mtg", "auto", false},
               {"none.mtg", "auto", true}};
  for (const Case& c : cases) {
    ReadPlantOptions options;
    options.length_unit = c.option;
    PlantGraph g;
    ReadPlantSummary s;
    const Status st = ReadPlant(dir + "/" + c.file, options, &g, &s);
    ASSERT_TRUE(st.ok()) << st.ToString();
    ExpectPlantInMetres(g, c.file);
    EXPECT_EQ(!s.assumed_units.empty(), c.assumed)
        << c.file << ": " << s.assumed_units;
    EXPECT_EQ(g.node(0).features.at(kSourceUnitsFromFeature),
              c.assumed
                  ? "assumed"
                  : (std::string(c.option) == "auto" ? "declared" : "option"))
        << c.file;
  }
  // The .drf was found and named.
  ReadPlantOptions cm;
  cm.length_unit = "cm";
  PlantGraph g;
  ReadPlantSummary s;
  ASSERT_TRUE(ReadPlant(dir + "/cm_drf.mtg", cm, &g, &s).ok());
  EXPECT_NE(s.units.find("cm_drf.drf line 2: DiameterUnit = 10"),
            std::string::npos)
      << s.units;
  // The assumption names the unit and why, once, on one line.
  ASSERT_TRUE(ReadPlant(dir + "/none.mtg", ReadPlantOptions(), &g, &s).ok());
  EXPECT_NE(s.assumed_units.find("assuming XX YY ZZ in mm"), std::string::npos)
      << s.assumed_units;
  EXPECT_EQ(s.assumed_units.find('\n'), std::string::npos);
  // A file's declaration wins over --units, and says so.
  ReadPlantOptions wrong;
  wrong.length_unit = "m";
  ASSERT_TRUE(ReadPlant(dir + "/cm_comment.mtg", wrong, &g, &s).ok());
  ExpectPlantInMetres(g, "cm_comment.mtg with --units m");
  EXPECT_NE(s.option_overridden.find("declares cm"), std::string::npos)
      << s.option_overridden;
}

TEST(PlantUnits, DigitizerTextWithoutUnitsTakesTheOption) {
  const std::string dir = testing::TempDir("plant_units_txt");
  const std::string points = "0 0 0\n0 0 10\n0 0 20\n0 0 20\n";
  Write(dir + "/cm.txt", "# units: cm\n" + points);
  Write(dir + "/bare.txt", points);
  PlantGraph declared, option, assumed;
  ReadPlantSummary s1, s2, s3;
  ASSERT_TRUE(
      ReadPlant(dir + "/cm.txt", ReadPlantOptions(), &declared, &s1).ok());
  ReadPlantOptions cm;
  cm.length_unit = "cm";
  ASSERT_TRUE(ReadPlant(dir + "/bare.txt", cm, &option, &s2).ok());
  ASSERT_TRUE(
      ReadPlant(dir + "/bare.txt", ReadPlantOptions(), &assumed, &s3).ok());
  ASSERT_EQ(declared.size(), option.size());
  for (int i = 0; i < declared.size(); ++i) {
    EXPECT_LT((declared.node(i).position - option.node(i).position).norm(),
              1e-12);
  }
  EXPECT_NEAR(declared.TotalLength(), 0.20, 1e-12);
  EXPECT_NEAR(assumed.TotalLength(), 20.0, 1e-12);
  EXPECT_TRUE(s1.assumed_units.empty());
  EXPECT_TRUE(s2.assumed_units.empty());
  EXPECT_NE(s3.assumed_units.find("assuming x y z in m"), std::string::npos);
  ReadPlantOptions inch;
  inch.length_unit = "in";
  ASSERT_TRUE(ReadPlant(dir + "/bare.txt", inch, &option, &s2).ok());
  EXPECT_NEAR(option.TotalLength(), 0.508, 1e-12);
}

TEST(DressingFile, ReadsUnitsAndRejectsBadLines) {
  DressingFile d;
  ASSERT_TRUE(ParseDressingFile("# c\nSMBModel Fruit = pommecyl\n"
                                "DiameterUnit = 10\t\nLengthUnit = 1 # mm\n",
                                "a.drf", &d)
                  .ok());
  EXPECT_EQ(d.diameter_unit, 10.0);
  EXPECT_EQ(d.diameter_unit_line, 3);
  EXPECT_EQ(d.length_unit_line, 4);
  EXPECT_DOUBLE_EQ(d.DiameterPerLengthUnit(), 0.1);
  EXPECT_EQ(d.entries.at("SMBModel Fruit"), "pommecyl");
  Status st =
      ParseDressingFile("LengthUnit = 1\nDiameterUnit = ten\n", "b.drf", &d);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("b.drf:2:"), std::string::npos) << st.message();
  st = ParseDressingFile("LengthUnit 1\n", "c.drf", &d);
  EXPECT_NE(st.message().find("c.drf:1:"), std::string::npos) << st.message();
}

}  // namespace
}  // namespace plantkit
