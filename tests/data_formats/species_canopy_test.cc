#include "plantkit/data_formats/species_canopy.h"

#include <gtest/gtest.h>

#include <string>

#include "plantkit/data_formats/species.h"

namespace plantkit {
namespace {

Status Parse(const std::string& text, Species* s) {
  return ParseSpecies(text, "s.json", s);
}

std::string WithOrgans(const std::string& templates,
                       const std::string& rules,
                       const std::string& tail = "") {
  return R"({"version": 2, "organs": {"templates": [)" + templates +
         R"(], "rules": [)" + rules + "]}" + tail + "}";
}

constexpr char kBlade[] =
    R"({"name": "blade", "organ": "leaf", "length": 0.05})";

TEST(SpeciesCanopy, BundledAppleHasTheFourSeasons) {
  Species s;
  const Status st =
      ReadSpecies(PLANTKIT_SOURCE_DIR "/examples/data/species/apple.json", &s);
  ASSERT_TRUE(st.ok()) << st.ToString();
  for (const char* season : {"spring", "flowering", "summer", "winter"})
    EXPECT_NE(s.canopy.FindSeason(season), nullptr) << season;
  EXPECT_EQ(s.canopy.default_season, "summer");
  EXPECT_NE(s.FindLaw(kLeafInclinationLaw), nullptr);
  EXPECT_EQ(s.canopy.base_directory,
            PLANTKIT_SOURCE_DIR "/examples/data/species");
  const OrganRule* leaves = s.canopy.FindRule("leaves");
  ASSERT_NE(leaves, nullptr);
  EXPECT_DOUBLE_EQ(leaves->divergence_deg, 137.5);
  // Winter: buds only.
  for (const std::string& r : s.canopy.FindSeason("winter")->rules)
    EXPECT_EQ(s.canopy.FindRule(r)->organ, "bud") << r;
  // Flowering: clusters of blossoms, an inflorescence spec beside the species.
  const OrganTemplateSpec* cluster = s.canopy.FindTemplate("blossom_cluster");
  ASSERT_NE(cluster, nullptr);
  EXPECT_EQ(cluster->shape, "inflorescence");
  EXPECT_EQ(cluster->inflorescence, "../inflorescences/apple_cluster.json");
  // Read, write, read: the same JSON.
  Species back;
  ASSERT_TRUE(Parse(SpeciesToJson(s), &back).ok());
  EXPECT_EQ(SpeciesToJson(back), SpeciesToJson(s));
}

TEST(SpeciesCanopy, RulesAndTemplatesRead) {
  Species s;
  const Status st = Parse(
      WithOrgans(kBlade,
                 R"({"name": "leaves", "organ": "leaf", "nodes": "range",
                     "ranks": [2, 4], "per_node": 3, "phyllotaxis": "whorled",
                     "branch_types": ["shoot", "user_101"],
                     "petiole_length_ratio": 1.7, "petiole_radius_ratio": 20,
                     "size_table": [0.02, 0.03]})",
                 R"(, "seasons": [{"name": "summer", "rules": ["leaves"]}])"),
      &s);
  ASSERT_TRUE(st.ok()) << st.ToString();
  const OrganRule& r = s.canopy.rules.at(0);
  EXPECT_EQ(r.rank_min, 2);
  EXPECT_EQ(r.rank_max, 4);
  EXPECT_EQ(r.per_node, 3);
  EXPECT_EQ(r.branch_types.size(), 2u);
  EXPECT_EQ(r.branch_types[1], static_cast<BranchType>(101));
  EXPECT_EQ(r.size_table.size(), 2u);
  EXPECT_DOUBLE_EQ(r.petiole_length_ratio, 1.7);
}

TEST(SpeciesCanopy, BadRulesNameTheirField) {
  struct Case {
    std::string json, where;
  };
  const std::string rule = R"({"name": "leaves", "organ": "leaf")";
  const Case cases[] = {
      {WithOrgans(R"({"name": "blade", "organ": "leaf", "length": -0.05})", ""),
       "s.json: /organs/templates/0/length"},
      {WithOrgans(kBlade, rule + R"(, "length": -1})"),
       "s.json: /organs/rules/0/length"},
      {WithOrgans(kBlade, rule + R"(, "nodes": "range"})"),
       "s.json: /organs/rules/0/ranks"},
      {WithOrgans(kBlade, rule + R"(, "nodes": "range", "ranks": [4, 2]})"),
       "s.json: /organs/rules/0/ranks"},
      {WithOrgans(kBlade, rule + R"(, "templates": ["nope"]})"),
       "s.json: /organs/rules/0/templates/0"},
      {WithOrgans(kBlade, R"({"name": "f", "organ": "fruit"})"),
       "s.json: /organs/rules/0/organ"},
      {WithOrgans(kBlade, rule + R"(, "phyllotaxis": "spiralled"})"),
       "s.json: /organs/rules/0/phyllotaxis"},
      {WithOrgans(kBlade, rule + R"(, "branch_types": ["twig"]})"),
       "s.json: /organs/rules/0/branch_types/0"},
      {WithOrgans(kBlade, rule + R"(, "petiole_length_ratio": 0.5})"),
       "s.json: /organs/rules/0/petiole_length_ratio"},
      {WithOrgans(kBlade, rule + R"(, "colour": 1})"),
       "s.json: /organs/rules/0/colour"},
      {WithOrgans(R"({"name": "m", "organ": "leaf", "shape": "file"})", ""),
       "s.json: /organs/templates/0/file"},
      {WithOrgans(R"({"name": "c", "organ": "flower",
                      "shape": "inflorescence"})",
                  ""),
       "s.json: /organs/templates/0/inflorescence"},
      {WithOrgans(R"({"name": "c", "organ": "flower", "shape": "file",
                      "file": "a.obj", "inflorescence": "corymb"})",
                  ""),
       "s.json: /organs/templates/0/inflorescence"},
      {WithOrgans(R"({"name": "c", "organ": "flower",
                      "shape": "inflorescence", "inflorescence": 5})",
                  ""),
       "s.json: /organs/templates/0/inflorescence"},
      {WithOrgans(kBlade, rule + "}",
                  R"(, "seasons": [{"name": "x", "rules": ["y"]}])"),
       "s.json: /seasons/0/rules/0"},
      {WithOrgans(kBlade, rule + "}", R"(, "default_season": "autumn")"),
       "s.json: /default_season"},
  };
  for (const Case& c : cases) {
    Species s;
    const Status st = Parse(c.json, &s);
    EXPECT_EQ(st.code(), StatusCode::kInvalidInput) << c.json;
    EXPECT_EQ(st.message().rfind(c.where, 0), 0u)
        << "want " << c.where << ", got " << st.message();
  }
}

}  // namespace
}  // namespace plantkit
