#include "plantkit/modeling/plant_radii.h"

#include <gtest/gtest.h>

#include <cmath>

#include "plantkit/data_formats/species.h"

namespace plantkit {
namespace {

// A stem of 8 internodes with measured radii tapering from 1.8 to 1.0 mm
// (a digitized rose stem), each node bearing an unmeasured thin lateral of 4
// internodes that itself bears two leaflet axes: under the apple defaults the
// laterals (3 tips each) would start thicker than the stem.
PlantGraph StemWithThinLaterals() {
  PlantGraph g;
  g.AddRoot({0, 0, 0}, 0.0019);
  g.mutable_node(0).radius_source = ValueSource::kMeasured;
  int stem = 0;
  for (int k = 1; k <= 8; ++k) {
    const double r = 0.0018 - 0.0001 * (k - 1);
    stem = g.AddNode(stem, EdgeType::kSuccessor, {0, 0, 0.02 * k}, r,
                     BranchType::kTrunk);
    g.mutable_node(stem).radius_source = ValueSource::kMeasured;
    int lateral =
        g.AddNode(stem, EdgeType::kBranch, {0.01, 0, 0.02 * k + 0.005}, 0.0,
                  BranchType::kMainBranch);
    for (int j = 1; j < 4; ++j) {
      lateral = g.AddNode(lateral, EdgeType::kSuccessor,
                          {0.01 + 0.01 * j, 0, 0.02 * k + 0.005}, 0.0,
                          BranchType::kMainBranch);
      if (j == 2) {
        g.AddNode(lateral, EdgeType::kBranch, {0.03, 0.01, 0.02 * k + 0.006},
                  0.0, BranchType::kLateralBranch);
      }
    }
    g.AddNode(lateral, EdgeType::kBranch, {0.05, 0.01, 0.02 * k + 0.006}, 0.0,
              BranchType::kLateralBranch);
  }
  return g;
}

// Every lateral's first node against its bearer at the insertion.
int LateralsThickerThanBearer(const PlantGraph& g) {
  int thicker = 0;
  for (int i = 1; i < g.size(); ++i) {
    const PlantNode& n = g.node(i);
    if (n.edge == EdgeType::kBranch &&
        n.radius > g.node(n.parent).radius * (1 + 1e-12)) {
      ++thicker;
    }
  }
  return thicker;
}

TEST(PlantRadiiTest, NoLateralThickerThanItsBearer) {
  const Species apple = DefaultAppleSpecies();
  for (bool from_plant : {true, false}) {
    for (bool keep : {true, false}) {
      PlantGraph g = StemWithThinLaterals();
      PlantRadiiOptions o;
      o.pipe = PipeModelOptions::FromSpecies(apple);
      o.pipe.keep_measured_radii = keep;
      o.tip_radii_from_plant = from_plant;
      PlantRadiiSummary s;
      ASSERT_TRUE(AssignPlantRadii(g, o, &g, &s).ok());
      EXPECT_EQ(LateralsThickerThanBearer(g), 0)
          << "from_plant " << from_plant << " keep " << keep;
      for (const PlantNode& n : g.nodes()) EXPECT_GT(n.radius, 0.0);
      if (keep) {
        // Measured stem radii are untouched.
        EXPECT_NEAR(g.node(1).radius, 0.0018, 1e-15);
        EXPECT_EQ(s.measured, 9);
      }
    }
  }
  // Without the limit the apple defaults do make laterals thicker (so the
  // test above can fail).
  PlantGraph g = StemWithThinLaterals();
  PlantRadiiOptions o;
  o.pipe = PipeModelOptions::FromSpecies(apple);
  o.tip_radii_from_plant = false;
  o.limit_laterals = false;
  ASSERT_TRUE(AssignPlantRadii(g, o, &g, nullptr).ok());
  EXPECT_GT(LateralsThickerThanBearer(g), 0);
}

TEST(PlantRadiiTest, TipRadiusFromMeasuredNodesFollowsThePipeModel) {
  // A plant whose every radius obeys r^2 = N t^2 with t = 0.5 mm: the
  // estimate must give t back, for every type.
  PlantGraph g = StemWithThinLaterals();
  PipeModelOptions exact;
  exact.default_tip_radius = 0.0005;
  exact.keep_measured_radii = false;
  ASSERT_TRUE(AssignPipeModelRadii(g, exact, &g, nullptr).ok());
  for (int i = 0; i < g.size(); ++i)
    g.mutable_node(i).radius_source = ValueSource::kMeasured;
  std::map<BranchType, double> tips;
  EXPECT_EQ(EstimateTipRadii(g, &tips), g.size());
  ASSERT_FALSE(tips.empty());
  for (const auto& [type, t] : tips) {
    EXPECT_NEAR(t, 0.0005, 1e-12) << ToString(type);
  }
  // Measured only on the stem: the laterals' tips come from the stem's
  // radii, far below the apple's defaults.
  PlantGraph h = StemWithThinLaterals();
  PlantRadiiOptions o;
  o.pipe = PipeModelOptions::FromSpecies(DefaultAppleSpecies());
  PlantRadiiSummary s;
  ASSERT_TRUE(AssignPlantRadii(h, o, &h, &s).ok());
  EXPECT_EQ(s.tip_radius_source.at(BranchType::kLateralBranch), "plant");
  EXPECT_LT(s.tip_radius.at(BranchType::kLateralBranch),
            o.pipe.TipRadius(BranchType::kLateralBranch));
  EXPECT_EQ(s.laterals_limited, 0) << s.BriefReport();
}

TEST(PlantRadiiTest, BothMeasuredIsKeptAndOtherSpeciesWarns) {
  PlantGraph g;
  g.AddRoot({0, 0, 0}, 0.002);
  g.mutable_node(0).radius_source = ValueSource::kMeasured;
  const int a = g.AddNode(0, EdgeType::kSuccessor, {0, 0, 0.1}, 0.002);
  g.mutable_node(a).radius_source = ValueSource::kMeasured;
  const int b = g.AddNode(a, EdgeType::kBranch, {0.1, 0, 0.1}, 0.003,
                          BranchType::kMainBranch);
  g.mutable_node(b).radius_source = ValueSource::kMeasured;
  g.AddNode(a, EdgeType::kSuccessor, {0, 0, 0.2}, 0.0);
  PlantRadiiOptions o;
  o.species_name = "apple";
  o.plant_species = "rose";
  o.tip_radii_from_plant = false;
  PlantRadiiSummary s;
  ASSERT_TRUE(AssignPlantRadii(g, o, &g, &s).ok());
  EXPECT_NEAR(g.node(b).radius, 0.003, 1e-15);  // both measured: kept
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("plant of rose"), std::string::npos)
      << s.warnings[0];
}

TEST(PlantRadiiTest, InPlaceAndOutOfPlaceAgree) {
  const PlantGraph input = StemWithThinLaterals();
  PlantRadiiOptions o;
  o.pipe = PipeModelOptions::FromSpecies(DefaultAppleSpecies());
  o.species_name = "apple";
  o.plant_species = "rose";
  PlantGraph out;
  out.AddRoot({1, 2, 3});  // replaced, whatever it held
  PlantRadiiSummary out_summary;
  ASSERT_TRUE(AssignPlantRadii(input, o, &out, &out_summary).ok());
  PlantGraph in_place = input;
  PlantRadiiSummary in_place_summary;
  ASSERT_TRUE(AssignPlantRadii(in_place, o, &in_place, &in_place_summary).ok());
  PlantGraph no_summary = input;
  ASSERT_TRUE(AssignPlantRadii(no_summary, o, &no_summary, nullptr).ok());
  ASSERT_EQ(out.size(), input.size());
  ASSERT_EQ(in_place.size(), input.size());
  ASSERT_EQ(no_summary.size(), input.size());
  int changed = 0;
  for (int i = 0; i < input.size(); ++i) {
    EXPECT_GT(out.node(i).radius, 0.0) << i;
    changed += out.node(i).radius != input.node(i).radius;
    EXPECT_EQ(in_place.node(i).radius, out.node(i).radius) << i;
    EXPECT_EQ(no_summary.node(i).radius, out.node(i).radius) << i;
    EXPECT_EQ(in_place.node(i).radius_source, out.node(i).radius_source) << i;
    EXPECT_EQ(in_place.node(i).position, out.node(i).position) << i;
  }
  EXPECT_GT(changed, 0);  // the input itself is untouched
  EXPECT_EQ(input.node(2).radius, 0.0);
  EXPECT_EQ(in_place_summary.BriefReport(), out_summary.BriefReport());
  EXPECT_EQ(in_place_summary.warnings, out_summary.warnings);
  EXPECT_EQ(out_summary.measured, 9);
}

TEST(PlantRadiiTest, BadInputIsInvalidInputNamingTheField) {
  PlantGraph g = StemWithThinLaterals();
  PlantRadiiOptions o;
  o.pipe.default_tip_radius = -0.001;
  PlantRadiiSummary s;
  s.measured = -3;
  Status status = AssignPlantRadii(g, o, &g, &s);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_NE(status.message().find("ERROR (AssignPlantRadii): invalid "
                                  "PipeModelOptions: default_tip_radius"),
            std::string::npos)
      << status.message();
  EXPECT_EQ(s.measured, -3);  // a refusal leaves the summary as it was
  EXPECT_EQ(g.node(2).radius, 0.0);
  status = AssignPlantRadii(g, PlantRadiiOptions(), nullptr, nullptr);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_NE(status.message().find("output is null"), std::string::npos)
      << status.message();
  g.mutable_node(3).position.x() = std::nan("");
  status = AssignPlantRadii(g, PlantRadiiOptions(), &g, nullptr);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_NE(status.message().find("invalid plant: node 3"), std::string::npos)
      << status.message();
}

}  // namespace
}  // namespace plantkit
