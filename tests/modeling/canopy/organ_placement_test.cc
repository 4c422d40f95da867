#include "plantkit/modeling/canopy/organ_placement.h"

#include <gtest/gtest.h>

#include <cmath>

#include "modeling/canopy/canopy_test_plant.h"
#include "plantkit/modeling/canopy/leaf_inclination.h"
#include "plantkit/modeling/canopy/organ_template.h"

namespace plantkit {
namespace canopy {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

OrganTemplateSpec Template(const std::string& name,
                           const std::string& organ,
                           const std::string& shape) {
  OrganTemplateSpec t;
  t.name = name;
  t.organ = organ;
  t.shape = shape;
  t.length = 0.05;
  return t;
}

OrganRule Rule(const std::string& name,
               const std::string& organ,
               std::vector<BranchType> types) {
  OrganRule r;
  r.name = name;
  r.organ = organ;
  r.branch_types = std::move(types);
  return r;
}

struct Placed {
  std::vector<PlacedOrgan> organs;
  PlacementSummary summary;
};

Placed Place(const CanopySpec& c,
             const PlacementOptions& o = {},
             const PlantGraph& plant = testing::CanopyTestPlant()) {
  std::vector<OrganTemplate> templates;
  Status s = BuildOrganTemplates(c, "test.json", &templates);
  EXPECT_TRUE(s.ok()) << s.ToString();
  Placed p;
  s = PlaceOrgans(plant, c, templates, o, "test.json", &p.organs, &p.summary);
  EXPECT_TRUE(s.ok()) << s.ToString();
  return p;
}

// The law the tests use (apple, seed section 6.1), degrees.
double AppleLawDeg(int rank) { return 116.7 * std::exp(-rank / 1.525) - 29.11; }

PlacementOptions AppleLaw() {
  PlacementOptions o;
  o.leaf_inclination = [](int rank) { return AppleLawDeg(rank) * kDeg; };
  return o;
}

TEST(OrganPlacement, CountsEqualWhatTheRulesImply) {
  CanopySpec c;
  c.templates = {Template("blade", "leaf", "leaf"),
                 Template("bud", "bud", "bud"),
                 Template("flower", "flower", "flower")};
  // All internodes of the shoot, one leaf each: 6.
  c.rules.push_back(Rule("leaves", "leaf", {BranchType::kShoot}));
  // The top node of trunk and shoot, 2 buds each: 4.
  OrganRule buds =
      Rule("buds", "bud", {BranchType::kTrunk, BranchType::kShoot});
  buds.nodes = "top";
  buds.per_node = 2;
  c.rules.push_back(buds);
  // Ranks 2-4 of the lateral, a whorl of 3: 9.
  OrganRule flowers = Rule("flowers", "flower", {BranchType::kLateralBranch});
  flowers.nodes = "range";
  flowers.rank_min = 2;
  flowers.rank_max = 4;
  flowers.per_node = 3;
  flowers.phyllotaxis = "whorled";
  c.rules.push_back(flowers);
  // Every branch type, all internodes: 4 + 6 + 7 = 17.
  c.rules.push_back(Rule("all_buds", "bud", {}));
  const Placed p = Place(c);
  EXPECT_EQ(p.summary.organs.at("leaf"), testing::kShootInternodes);
  EXPECT_EQ(p.summary.organs.at("flower"), 9);
  EXPECT_EQ(p.summary.organs.at("bud"), 4 + testing::kTrunkInternodes +
                                            testing::kShootInternodes +
                                            testing::kLateralInternodes);
  EXPECT_EQ(p.organs.size(), 6u + 9u + 4u + 17u);
  const std::vector<int> ranks = testing::CanopyTestPlant().RanksFromTop();
  for (const PlacedOrgan& o : p.organs) {
    EXPECT_EQ(o.rank, ranks[o.node]);
    if (o.rule == 1) EXPECT_EQ(o.rank, 1);
    if (o.rule == 2) {
      EXPECT_GE(o.rank, 2);
      EXPECT_LE(o.rank, 4);
    }
  }
  // Restricting to one rule, as a season does.
  PlacementOptions only;
  only.rules = {2};
  EXPECT_EQ(Place(c, only).organs.size(), 9u);
}

// A batch edit's "organs" feature (skeleton_edit.h) limits what grows on
// the nodes it is set on: "none" clears the shoot, "bud" keeps only buds.
TEST(OrganPlacement, NodeOrganListLimitsWhatGrows) {
  CanopySpec c;
  c.templates = {Template("blade", "leaf", "leaf"),
                 Template("bud", "bud", "bud")};
  c.rules.push_back(Rule("leaves", "leaf", {}));
  c.rules.push_back(Rule("buds", "bud", {}));
  const Placed all = Place(c);
  PlantGraph plant = testing::CanopyTestPlant();
  for (int i = 0; i < plant.size(); ++i) {
    PlantNode& n = plant.mutable_node(i);
    if (n.branch_type == BranchType::kShoot) n.features["organs"] = "none";
    if (n.branch_type == BranchType::kLateralBranch)
      n.features["organs"] = "flower,bud";
  }
  const Placed some = Place(c, {}, plant);
  const int all_internodes = testing::kTrunkInternodes +
                             testing::kShootInternodes +
                             testing::kLateralInternodes;
  EXPECT_EQ(all.summary.organs.at("leaf"), all_internodes);
  EXPECT_EQ(some.summary.organs.at("leaf"), testing::kTrunkInternodes);
  EXPECT_EQ(some.summary.organs.at("bud"),
            testing::kTrunkInternodes + testing::kLateralInternodes);
  for (const PlacedOrgan& o : some.organs) {
    const BranchType t = plant.node(o.node).branch_type;
    EXPECT_NE(t, BranchType::kShoot);
    if (t == BranchType::kLateralBranch) EXPECT_EQ(o.organ, "bud");
  }
}

TEST(OrganPlacement, LeavesOnASteepBranchFollowTheInclinationLaw) {
  CanopySpec c;
  c.templates = {Template("blade", "leaf", "leaf")};
  c.rules.push_back(Rule("leaves", "leaf", {BranchType::kLateralBranch}));
  const Placed p = Place(c, AppleLaw());
  ASSERT_EQ(p.organs.size(), static_cast<size_t>(testing::kLateralInternodes));
  EXPECT_EQ(p.summary.leaves_by_law, testing::kLateralInternodes);
  EXPECT_EQ(p.summary.leaves_to_optimize, 0);
  for (const PlacedOrgan& o : p.organs) {
    EXPECT_NEAR(o.branch_inclination_deg, testing::kLateralInclinationDeg,
                1e-9);
    EXPECT_TRUE(o.by_law);
    EXPECT_FALSE(o.optimize);
    // The midrib's angle to the ground, measured on the frame itself.
    const Eigen::Vector3d x = o.orientation * Eigen::Vector3d::UnitX();
    const double measured = std::asin(x.z()) / kDeg;
    EXPECT_NEAR(measured, AppleLawDeg(o.rank), 0.1) << "rank " << o.rank;
    EXPECT_NEAR(o.inclination_deg, AppleLawDeg(o.rank), 0.1);
  }
}

TEST(OrganPlacement, LeavesOnAFlatBranchAreMarkedForVisibility) {
  CanopySpec c;
  c.templates = {Template("blade", "leaf", "leaf")};
  c.rules.push_back(Rule("leaves", "leaf", {BranchType::kShoot}));
  c.rules[0].inclination_deg = 15;
  const Placed p = Place(c, AppleLaw());
  EXPECT_EQ(p.summary.leaves_to_optimize, testing::kShootInternodes);
  EXPECT_EQ(p.summary.leaves_by_law, 0);
  for (const PlacedOrgan& o : p.organs) {
    EXPECT_TRUE(o.optimize);
    EXPECT_NEAR(o.inclination_deg, 15.0, 1e-9);
  }
}

// Signed angle from a to b around axis t, in [0, 360).
double AngleAround(const Eigen::Vector3d& a,
                   const Eigen::Vector3d& b,
                   const Eigen::Vector3d& t) {
  double d = std::atan2(a.cross(b).dot(t), a.dot(b)) / kDeg;
  return d < 0 ? d + 360.0 : d;
}

// Radial direction of an organ's insertion off the lateral axis.
Eigen::Vector3d Radial(const PlacedOrgan& o, const PlantGraph& g) {
  const Eigen::Vector3d t = testing::LateralDirection();
  Eigen::Vector3d r = o.insertion - g.node(o.node).position;
  return (r - r.dot(t) * t).normalized();
}

TEST(OrganPlacement, PhyllotaxisDivergenceBetweenSuccessiveLeaves) {
  const PlantGraph g = testing::CanopyTestPlant();
  const Eigen::Vector3d t = testing::LateralDirection();
  struct Case {
    std::string pattern;
    int per_node;
    double between_nodes, within_node;
  };
  for (const Case& k :
       {Case{"spiral", 1, 137.5, 0}, Case{"distichous", 1, 180, 0},
        Case{"decussate", 2, 90, 180}, Case{"opposite", 2, 0, 180},
        Case{"whorled", 3, 60, 120}}) {
    CanopySpec c;
    c.templates = {Template("blade", "leaf", "leaf")};
    OrganRule r = Rule("leaves", "leaf", {BranchType::kLateralBranch});
    r.phyllotaxis = k.pattern;
    r.per_node = k.per_node;
    c.rules.push_back(r);
    const Placed p = Place(c, AppleLaw(), g);
    ASSERT_EQ(p.organs.size(),
              static_cast<size_t>(testing::kLateralInternodes * k.per_node));
    // Successive organs: the next slot of a node, or slot 0 of the next node
    // after slot 0 of this one.
    for (size_t i = 1; i < p.organs.size(); ++i) {
      const PlacedOrgan& b = p.organs[i];
      const bool same_node = b.slot > 0;
      if (!same_node && i < static_cast<size_t>(k.per_node)) continue;
      const PlacedOrgan& a =
          same_node ? p.organs[i - 1] : p.organs[i - k.per_node];
      ASSERT_EQ(a.node == b.node, same_node);
      const double want = same_node ? k.within_node : k.between_nodes;
      const double got = AngleAround(Radial(a, g), Radial(b, g), t);
      const double diff = std::fmod(got - want + 720.0, 360.0);
      EXPECT_NEAR(std::min(diff, 360.0 - diff), 0.0, 0.1)
          << k.pattern << " organ " << i << ": " << got << " deg";
    }
  }
}

TEST(OrganPlacement, FrameIsOnTheBarkAndRightHanded) {
  CanopySpec c;
  c.templates = {Template("blade", "leaf", "leaf")};
  c.rules.push_back(Rule("leaves", "leaf", {}));
  const PlantGraph g = testing::CanopyTestPlant();
  const Placed p = Place(c, AppleLaw(), g);
  ASSERT_FALSE(p.organs.empty());
  for (const PlacedOrgan& o : p.organs) {
    // The insertion is on the branch surface, not its axis: at the node
    // radius from the node, perpendicular to the axis there.
    const double r = g.node(o.node).radius;
    EXPECT_NEAR((o.insertion - g.node(o.node).position).norm(), r, 1e-12);
    const Eigen::Matrix3d m = o.orientation.toRotationMatrix();
    EXPECT_NEAR(m.determinant(), 1.0, 1e-9);
    EXPECT_NEAR(m.col(1).z(), 0.0, 1e-9);  // +Y horizontal: no roll
    EXPECT_GE(m.col(2).z(), -1e-9);        // upper side up
    // The midrib leans away from the axis: its heading is the radial one.
    const Eigen::Vector3d out = o.insertion - g.node(o.node).position;
    const Eigen::Vector2d h(m.col(0).x(), m.col(0).y()), ho(out.x(), out.y());
    if (ho.norm() > 0.2 * r && h.norm() > 1e-6) EXPECT_GT(h.dot(ho), 0.0);
  }
}

TEST(OrganPlacement, SizesByLawTableAndCapWithSeededVariation) {
  CanopySpec c;
  c.templates = {Template("blade", "leaf", "leaf")};
  OrganRule r = Rule("leaves", "leaf", {BranchType::kLateralBranch});
  r.size_table = {0.02, 0.04, 0.06};
  r.max_length = 0.05;
  c.rules.push_back(r);
  Placed p = Place(c);
  for (const PlacedOrgan& o : p.organs) {
    const double want = std::min(0.05, o.rank == 1   ? 0.02
                                       : o.rank == 2 ? 0.04
                                                     : 0.06);
    EXPECT_NEAR(o.length, want, 1e-12);
    EXPECT_NEAR(o.scale.x(), want / 0.05, 1e-12);
  }
  c.rules[0].size_table.clear();
  c.rules[0].max_length = 0;
  c.rules[0].size_law = "leaf_length";
  c.rules[0].variation_percent = 10;
  PlacementOptions o;
  o.size_laws["leaf_length"] = [](int rank) { return 0.01 * rank; };
  p = Place(c, o);
  bool varied = false;
  for (const PlacedOrgan& q : p.organs) {
    EXPECT_LE(std::fabs(q.length / (0.01 * q.rank) - 1.0), 0.1 + 1e-12);
    varied |= std::fabs(q.length - 0.01 * q.rank) > 1e-6;
  }
  EXPECT_TRUE(varied);
  // Same seed, same organs; another seed, other sizes.
  const Placed again = Place(c, o);
  for (size_t i = 0; i < p.organs.size(); ++i)
    EXPECT_EQ(p.organs[i].length, again.organs[i].length);
  o.seed = 99;
  const Placed other = Place(c, o);
  bool differs = false;
  for (size_t i = 0; i < p.organs.size(); ++i)
    differs |= p.organs[i].length != other.organs[i].length;
  EXPECT_TRUE(differs);
}

TEST(OrganPlacement, TemplatesByGrowPositionAndStage) {
  CanopySpec c;
  for (const char* pos : {"top", "middle", "bottom"}) {
    OrganTemplateSpec t = Template(std::string("blade_") + pos, "leaf", "leaf");
    t.position = pos;
    t.stage = std::string(pos) == "top" ? "tender" : "mature";
    c.templates.push_back(t);
  }
  c.rules.push_back(Rule("leaves", "leaf", {BranchType::kLateralBranch}));
  Placed p = Place(c);
  for (const PlacedOrgan& o : p.organs)
    EXPECT_EQ(c.templates[o.templ].position, o.position) << "rank " << o.rank;
  // Ranks 1-3 of 7 by thirds: 1, 2, 3 top (3 * (r - 1) / 7 == 0 for r <= 3).
  EXPECT_EQ(p.organs.back().position, "top");
  // Only tender templates: every leaf takes the top one.
  PlacementOptions tender;
  tender.stages = {"tender"};
  p = Place(c, tender);
  for (const PlacedOrgan& o : p.organs) EXPECT_EQ(o.templ, 0);
}

TEST(OrganPlacement, ImpossibleRulesNameTheirField) {
  CanopySpec c;
  c.templates = {Template("blade", "leaf", "leaf")};
  OrganRule r = Rule("leaves", "leaf", {BranchType::kShoot});
  r.nodes = "range";
  r.rank_min = 8;
  r.rank_max = 9;
  c.rules.push_back(r);
  std::vector<OrganTemplate> templates;
  ASSERT_TRUE(BuildOrganTemplates(c, "s.json", &templates).ok());
  std::vector<PlacedOrgan> organs;
  Status s = PlaceOrgans(testing::CanopyTestPlant(), c, templates, {}, "s.json",
                         &organs);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("s.json: /organs/rules/0/ranks"),
            std::string::npos)
      << s.message();
  c.rules[0].nodes = "all";
  c.rules[0].size_law = "leaf_length";
  PlacementOptions o;
  o.size_laws["leaf_length"] = [](int rank) { return 0.03 - 0.01 * rank; };
  s = PlaceOrgans(testing::CanopyTestPlant(), c, templates, o, "s.json",
                  &organs);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("/organs/rules/0/size_law"), std::string::npos)
      << s.message();
  o.size_laws.clear();
  s = PlaceOrgans(testing::CanopyTestPlant(), c, templates, o, "s.json",
                  &organs);
  EXPECT_NE(s.message().find("unknown law 'leaf_length'"), std::string::npos)
      << s.message();
  c.rules[0].size_law.clear();
  o.max_organs = 3;
  s = PlaceOrgans(testing::CanopyTestPlant(), c, templates, o, "s.json",
                  &organs);
  EXPECT_NE(s.message().find("more than 3 organs"), std::string::npos);
}

}  // namespace
}  // namespace canopy
}  // namespace plantkit
