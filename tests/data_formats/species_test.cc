#include "plantkit/data_formats/species.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "common/test_util.h"

namespace plantkit {
namespace {

constexpr double kPi = 3.14159265358979323846;

Status Parse(const std::string& text, Species* s) {
  return ParseSpecies(text, "s.json", s);
}

// The message of parsing `text`; the test expects it to fail.
std::string ErrorOf(const std::string& text) {
  Species s;
  const Status st = Parse(text, &s);
  EXPECT_EQ(st.code(), StatusCode::kInvalidInput) << text;
  return st.message();
}

TEST(Species, SeedAppleLawIsDeclaredInCentimetresAndHeldInMetres) {
  const Species s = DefaultAppleSpecies();
  const Law* law = s.FindLaw(kInternodeLengthLaw);
  ASSERT_NE(law, nullptr);
  EXPECT_EQ(law->model, "quadratic");
  EXPECT_EQ(law->y_unit, "m");
  EXPECT_EQ(law->file_y_unit, "cm");
  EXPECT_DOUBLE_EQ(law->Get("p1"), -0.06 / 100);
  EXPECT_DOUBLE_EQ(law->Get("p2"), 0.821 / 100);
  EXPECT_DOUBLE_EQ(law->Get("p3"), 3.707 / 100);
  // The file says cm and the seed's numbers.
  const std::string json = SpeciesToJson(s);
  EXPECT_NE(json.find("\"y_unit\": \"cm\""), std::string::npos) << json;
  EXPECT_NE(json.find("-0.06,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"version\": 2"), std::string::npos);
  EXPECT_THROW(law->Get("q"), std::invalid_argument);
}

TEST(Species, RoundTripIsExactAndStable) {
  Species s = DefaultAppleSpecies();
  s.name = "Malus domestica 'Fuji'";
  Law leaf;
  ASSERT_TRUE(MakeLaw("exp-decay", {"a0", "a1", "a2"}, {60.0, 1.5, -28.0},
                      "rank", "deg", "test", &leaf)
                  .ok());
  s.laws[kLeafInclinationLaw] = leaf;
  s.segmentation.mode = "allometric";
  s.segmentation.variation_percent = 10;
  s.segmentation.seed = 42;
  s.meshing.vertical_division = 6;
  s.meshing.posture = "straight";
  s.meshing.merged = true;
  s.meshing.radii = "pipe";
  s.meshing.taper = 0.01;
  OrganTemplateSpec blade;
  blade.name = "blade";
  blade.organ = "leaf";
  s.canopy.templates.push_back(blade);
  OrganRule leaves;
  leaves.name = "leaves";
  leaves.organ = "leaf";
  leaves.nodes = "range";
  leaves.rank_min = 2;
  leaves.rank_max = 4;
  s.canopy.rules.push_back(leaves);
  s.canopy.seasons.push_back({"summer", {"leaves"}, {"mature"}});
  s.canopy.default_season = "summer";
  s.extensions["my_tool"] = R"({"k": 1})";
  const std::string text = SpeciesToJson(s);
  Species back;
  ASSERT_TRUE(Parse(text, &back).ok()) << Parse(text, &back).ToString();
  EXPECT_EQ(SpeciesToJson(back), text);  // stable: read-write is a fixpoint
  EXPECT_EQ(back.name, s.name);
  EXPECT_EQ(back.version, 2);
  ASSERT_NE(back.FindLaw(kLeafInclinationLaw), nullptr);
  const Law& l = *back.FindLaw(kLeafInclinationLaw);
  // Angles in radians inside; the rate a1 is on x and not converted.
  EXPECT_EQ(l.y_unit, "rad");
  EXPECT_EQ(l.file_y_unit, "deg");
  EXPECT_DOUBLE_EQ(l.Get("a0"), 60.0 * kPi / 180.0);
  EXPECT_DOUBLE_EQ(l.Get("a1"), 1.5);
  EXPECT_DOUBLE_EQ(l.Get("a2"), -28.0 * kPi / 180.0);
  EXPECT_EQ(back.FindLaw(kInternodeLengthLaw)->values,
            s.FindLaw(kInternodeLengthLaw)->values);
  EXPECT_EQ(*back.segmentation.mode, "allometric");
  EXPECT_EQ(*back.segmentation.seed, 42u);
  EXPECT_EQ(*back.meshing.vertical_division, 6);
  EXPECT_EQ(*back.meshing.posture, "straight");
  EXPECT_TRUE(*back.meshing.merged);
  EXPECT_EQ(*back.meshing.radii, "pipe");
  EXPECT_DOUBLE_EQ(*back.meshing.taper, 0.01);
  EXPECT_FALSE(back.meshing.tip.has_value());
  ASSERT_EQ(back.canopy.rules.size(), 1u);
  EXPECT_EQ(back.canopy.rules[0].rank_min, 2);
  EXPECT_EQ(back.canopy.rules[0].rank_max, 4);
  EXPECT_EQ(back.canopy.templates[0].name, "blade");
  ASSERT_NE(back.canopy.FindSeason("summer"), nullptr);
  EXPECT_EQ(back.canopy.FindSeason("summer")->stages,
            std::vector<std::string>{"mature"});
  EXPECT_EQ(back.canopy.default_season, "summer");
  EXPECT_EQ(back.extensions.at("my_tool"), R"({"k":1})");
  EXPECT_EQ(back.branch_types.size(), s.branch_types.size());
}

TEST(Species, ConvertedLawWritesBackWithoutDecimalDrift) {
  // A law changed in SI is written back in its declared unit, shortest form.
  Species s;
  Law law;
  ASSERT_TRUE(
      MakeLaw("linear", {"a", "b"}, {2.0, 0.5}, "rank", "mm", "t", &law).ok());
  EXPECT_DOUBLE_EQ(law.Get("a"), 0.002);
  law.values = {0.003, 0.0007};
  s.laws["internode_length"] = law;
  const std::string text = SpeciesToJson(s);
  EXPECT_NE(text.find("\"a\": 3.0"), std::string::npos) << text;
  EXPECT_NE(text.find("\"b\": 0.7"), std::string::npos) << text;
  Species back;
  ASSERT_TRUE(Parse(text, &back).ok());
  EXPECT_EQ(back.laws["internode_length"].values, law.values);
}

TEST(Species, VersionOneFilesStillRead) {
  // What `plantkit fit --species` wrote before the schema: no version,
  // booleans of the meshing section as numbers, an unknown meshing key (the
  // old reader left those to other stages) and an unknown top-level member.
  const std::string v1 = R"({
    "name": "old apple",
    "branch_types": [{"type": "trunk", "name": "trunk",
                      "color": [0.3, 0.2, 0.1, 1.0], "tip_radius": 0.004,
                      "texture_mode": "tiling", "texture_length": 0.1,
                      "texture_repeat": 1.0}],
    "laws": {"internode_length": {"model": "quadratic",
             "params": {"p3": 3.707, "p1": -0.06, "p2": 0.821},
             "param_order": ["p1", "p2", "p3"],
             "x_unit": "rank", "y_unit": "cm"}},
    "meshing": {"vertical_division": 6.0, "merged": 1.0, "posture": "bend",
                "leaf_size": 3.0},
    "notes": "digitized in 2019"
  })";
  Species s;
  const Status st = Parse(v1, &s);
  ASSERT_TRUE(st.ok()) << st.ToString();
  EXPECT_EQ(s.version, 1);
  EXPECT_EQ(s.name, "old apple");
  const Law& law = s.laws.at("internode_length");
  EXPECT_EQ(law.names, (std::vector<std::string>{"p1", "p2", "p3"}));
  EXPECT_DOUBLE_EQ(law.Get("p3"), 0.03707);
  EXPECT_EQ(*s.meshing.vertical_division, 6);
  EXPECT_TRUE(*s.meshing.merged);
  EXPECT_EQ(s.extensions.at("/meshing/leaf_size"), "3.0");
  EXPECT_EQ(s.extensions.at("/notes"), "\"digitized in 2019\"");
  // Written as version 2, which reads back (the leftovers under extensions).
  Species v2;
  ASSERT_TRUE(Parse(SpeciesToJson(s), &v2).ok());
  EXPECT_EQ(v2.version, 2);
  EXPECT_EQ(v2.extensions, s.extensions);
}

TEST(Species, VersionOneFileWrittenByTheOldWriterReads) {
  // The seed's species file as the previous writer produced it (demo output).
  const std::string path = testing::DataPath("species/apple_species_v1.json");
  Species s;
  const Status st = ReadSpecies(path, &s);
  ASSERT_TRUE(st.ok()) << st.ToString();
  EXPECT_EQ(s.version, 1);
  EXPECT_EQ(s.branch_types.size(), 5u);
  EXPECT_DOUBLE_EQ(s.laws.at("internode_length").Get("p3"),
                   0.9829717446824054 / 100);
}

TEST(Species, UnknownKeysAndWrongTypesNameTheJsonPath) {
  const std::string v = R"("version": 2, )";
  EXPECT_NE(ErrorOf("{" + v + R"("colour": 1})")
                .find("s.json: /colour: "
                      "unknown key"),
            std::string::npos);
  EXPECT_NE(ErrorOf("{" + v + R"("meshing": {"vertical_divison": 4}})")
                .find("/meshing/vertical_divison: unknown key"),
            std::string::npos);
  EXPECT_NE(ErrorOf("{" + v + R"("meshing": {"vertical_division": 4.5}})")
                .find("/meshing/vertical_division: 4.5 (must be an integer"),
            std::string::npos);
  EXPECT_NE(ErrorOf("{" + v + R"("meshing": {"merged": 1}})")
                .find("/meshing/merged: must be true or false"),
            std::string::npos);
  EXPECT_NE(ErrorOf("{" + v + R"("meshing": {"tip": "round"}})")
                .find("/meshing/tip: 'round' (must be one of oblique"),
            std::string::npos);
  EXPECT_NE(ErrorOf("{" + v + R"("meshing": {"horizon_division": 2}})")
                .find("/meshing/horizon_division: 2 (must be in [3, 1000])"),
            std::string::npos);
  EXPECT_NE(ErrorOf("{" + v + R"("branch_types": [{"type": "trunk"},
                     {"type": "bough"}]})")
                .find("/branch_types/1/type: unknown branch type 'bough'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("{" + v + R"("branch_types": [{"type": "trunk",
                     "color": [0, 2, 0]}]})")
                .find("/branch_types/0/color/1: must be a number in [0, 1]"),
            std::string::npos);
  EXPECT_NE(ErrorOf("{" + v + R"("branch_types": [{"type": "trunk",
                     "name": 3}]})")
                .find("/branch_types/0/name: must be a string"),
            std::string::npos);
  EXPECT_NE(ErrorOf("{" + v + R"("laws": {"internode_length": {"model":
                     "quadratic", "params": {"p1": "big"}}}})")
                .find("/laws/internode_length/params/p1: must be a number"),
            std::string::npos);
  EXPECT_NE(ErrorOf("{" + v + R"("laws": {"internode_length": {"model":
                     "quadratic", "params": {"p1": 1}, "y_unit": "cm"}}})")
                .find("/laws/internode_length: model 'quadratic' has 3"),
            std::string::npos);
  EXPECT_NE(ErrorOf("{" + v + R"("laws": {"x": {"model": "mine",
                     "params": {"k": 1}, "y_unit": "cm"}}})")
                .find("/laws/x: y_unit: 'cm' cannot be converted"),
            std::string::npos);
  EXPECT_NE(ErrorOf("{" + v + R"("laws": {"x": {"model": "linear",
                     "params": {"a": 1, "b": 2}, "param_order": ["a", "a"]}}})")
                .find("/laws/x/param_order"),
            std::string::npos);
  EXPECT_NE(ErrorOf("{" + v + R"("segmentation": {"mode": "random"}})")
                .find("/segmentation/mode: 'random'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"version": 3})").find("/version: 3 is newer"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"version": "2"})")
                .find("/version: must be an "
                      "integer"),
            std::string::npos);
  EXPECT_NE(ErrorOf("[1]").find("s.json: /: must be a JSON object"),
            std::string::npos);
  EXPECT_NE(ErrorOf("{").find("s.json: not valid JSON"), std::string::npos);
  // A user model in SI needs no conversion and reads.
  Species s;
  EXPECT_TRUE(Parse("{" + v + R"("laws": {"x": {"model": "mine",
                     "params": {"k": 1}, "y_unit": "m"}}})",
                    &s)
                  .ok());
}

// A branch type's sketch colours: normalized to lower case, written back,
// and a value that is not "#rrggbb" names its JSON path.
TEST(Species, SketchColoursReadNormalizedAndRoundTrip) {
  const std::string v = R"("version": 2, )";
  Species s;
  ASSERT_TRUE(Parse("{" + v + R"("branch_types": [{"type": "trunk",
                     "sketch_colours": ["#8B4513", "#000000"]}]})",
                    &s)
                  .ok());
  ASSERT_EQ(s.branch_types.size(), 1u);
  EXPECT_EQ(s.branch_types[0].sketch_colours,
            (std::vector<std::string>{"#8b4513", "#000000"}));
  Species again;
  ASSERT_TRUE(ParseSpecies(SpeciesToJson(s), "again.json", &again).ok());
  EXPECT_EQ(again.branch_types[0].sketch_colours,
            s.branch_types[0].sketch_colours);
  EXPECT_NE(ErrorOf("{" + v + R"("branch_types": [{"type": "trunk",
                     "sketch_colours": ["#8b4513", "brown"]}]})")
                .find("/branch_types/0/sketch_colours/1: must be a colour"),
            std::string::npos);
  EXPECT_NE(ErrorOf("{" + v + R"("branch_types": [{"type": "trunk",
                     "sketch_colours": "#8b4513"}]})")
                .find("/branch_types/0/sketch_colours: must be an array"),
            std::string::npos);
}

TEST(Species, MissingFileIsNotFoundOrIoError) {
  Species s;
  const Status st = ReadSpecies("/nonexistent/apple.json", &s);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("/nonexistent/apple.json"), std::string::npos);
}

TEST(Species, LawYPowersMatchTheFittedLawsInUse) {
  std::vector<int> p;
  EXPECT_TRUE(LawYPowers("quadratic", &p));
  EXPECT_EQ(p, (std::vector<int>{1, 1, 1}));
  EXPECT_TRUE(LawYPowers("exp-decay", &p));
  EXPECT_EQ(p, (std::vector<int>{1, 0, 1}));
  EXPECT_FALSE(LawYPowers("mine", &p));
}

}  // namespace
}  // namespace plantkit
