#include "plantkit/modeling/flower/floral_diagram.h"

#include <gtest/gtest.h>

#include <cmath>

#include "plantkit/modeling/flower/floral_formula.h"

namespace plantkit {
namespace flower {
namespace {

Whorl Ring(OrganKind kind, int count) {
  Whorl w;
  w.kind = kind;
  w.count = count;
  return w;
}

TEST(FloralDiagram, RegionsOrderPistilStamenPetalSepalBract) {
  FloralDiagram d;
  // Listed in any order: the layout sorts by region.
  d.whorls = {Ring(OrganKind::kStamen, 5), Ring(OrganKind::kSepal, 5),
              Ring(OrganKind::kPistil, 3), Ring(OrganKind::kBract, 2),
              Ring(OrganKind::kPetal, 5)};
  const DiagramLayout layout = LayoutFloralDiagram(d);
  EXPECT_EQ(layout.organs.size(), 20u);
  double pistil = layout.ring_radius[2], stamen = layout.ring_radius[0],
         petal = layout.ring_radius[4], sepal = layout.ring_radius[1],
         bract = layout.ring_radius[3];
  EXPECT_LT(pistil, stamen);
  EXPECT_LT(stamen, petal);
  EXPECT_LT(petal, sepal);
  EXPECT_LT(sepal, bract);
  EXPECT_LE(bract, 1.0);
  // Organs listed outside in.
  EXPECT_EQ(layout.organs.front().kind, OrganKind::kBract);
  EXPECT_EQ(layout.organs.back().kind, OrganKind::kPistil);
}

TEST(FloralDiagram, UniformWhorlsAlternate) {
  FloralDiagram d;
  d.whorls = {Ring(OrganKind::kSepal, 5), Ring(OrganKind::kPetal, 5),
              Ring(OrganKind::kStamen, 5)};
  const DiagramLayout layout = LayoutFloralDiagram(d);
  ASSERT_EQ(layout.organs.size(), 15u);
  // Sepal 0 on the median (90 deg), petals between sepals, stamens opposite
  // sepals.
  EXPECT_NEAR(layout.organs[0].angle, M_PI / 2, 1e-12);
  EXPECT_NEAR(layout.organs[5].angle - layout.organs[0].angle, M_PI / 5, 1e-12);
  EXPECT_NEAR(layout.organs[10].angle - layout.organs[5].angle, M_PI / 5,
              1e-12);
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(layout.organs[i].angle - layout.organs[0].angle,
                2 * M_PI * i / 5, 1e-12);
    EXPECT_NEAR(std::hypot(layout.organs[i].radius, 0), layout.ring_radius[0],
                1e-12);
  }
  // An explicit phase overrides alternation.
  d.whorls[2].phase_deg = 90.0;
  EXPECT_NEAR(LayoutFloralDiagram(d).organs[10].angle, M_PI / 2, 1e-12);
}

TEST(FloralDiagram, SeveralWhorlsOfOneKindSplitTheirRegion) {
  FloralDiagram d;
  Status s = ParseFloralFormula("P3+3 A3+3 G(3)", &d);
  ASSERT_TRUE(s.ok());
  const DiagramLayout layout = LayoutFloralDiagram(d);
  // The outer tepal whorl (listed first) lies outside the inner one.
  EXPECT_GT(layout.ring_radius[0], layout.ring_radius[1]);
  EXPECT_GT(layout.ring_radius[2], layout.ring_radius[3]);
  EXPECT_NEAR(layout.bands[0].inner, layout.bands[1].outer, 1e-12);
  // Inner tepals alternate with outer ones (60 deg).
  EXPECT_NEAR(layout.organs[3].angle - layout.organs[0].angle, M_PI / 3, 1e-12);
  // The fused gynoecium stands on the centre.
  EXPECT_EQ(layout.organs.back().kind, OrganKind::kPistil);
  EXPECT_EQ(layout.organs.back().radius, 0.0);
}

TEST(FloralDiagram, FreeLayoutAndIndefiniteBounds) {
  FloralDiagram d;
  Whorl free = Ring(OrganKind::kPetal, 0);
  free.layout = WhorlLayout::kFree;
  free.positions = {{0.0, 10.0}, {1.0, 200.0}};
  Whorl many = Ring(OrganKind::kStamen, 0);
  many.layout = WhorlLayout::kIndefinite;
  many.organ_radius = 0.2;  // too big to fit 12 ...
  many.min_count = 12;      // ... so the organs shrink
  d.whorls = {free, many};
  const DiagramLayout layout = LayoutFloralDiagram(d);
  ASSERT_EQ(layout.CountInWhorl(0), 2);
  EXPECT_NEAR(layout.organs[0].radius, layout.bands[0].inner, 1e-12);
  EXPECT_NEAR(layout.organs[1].radius, layout.bands[0].outer, 1e-12);
  EXPECT_NEAR(layout.organs[1].angle, 200.0 * M_PI / 180.0, 1e-12);
  EXPECT_GE(layout.CountInWhorl(1), 12);
  for (const DiagramOrgan& o : layout.organs) {
    if (o.whorl == 1) {
      EXPECT_GE(o.radius, layout.bands[1].inner);
      EXPECT_LE(o.radius, layout.bands[1].outer);
    }
  }
}

TEST(FloralDiagram, BilateralSymmetryEnlargesTheAdaxialSide) {
  FloralDiagram d;
  d.whorls = {Ring(OrganKind::kPetal, 5)};
  d.symmetry = Symmetry::kBilateral;
  const DiagramLayout layout = LayoutFloralDiagram(d);
  // Petal 0 on the median (adaxial) is the largest; petals mirror pairwise.
  for (int i = 1; i < 5; ++i)
    EXPECT_GT(layout.organs[0].size, layout.organs[i].size);
  EXPECT_NEAR(layout.organs[1].size, layout.organs[4].size, 1e-12);
  EXPECT_NEAR(layout.organs[2].size, layout.organs[3].size, 1e-12);
}

TEST(FloralDiagram, InvalidDiagramsNameTheField) {
  FloralDiagram d;
  std::string error;
  EXPECT_FALSE(d.IsValid(&error));
  EXPECT_NE(error.find("whorls"), std::string::npos);
  d.whorls = {Ring(OrganKind::kPetal, 0)};
  EXPECT_FALSE(d.IsValid(&error));
  EXPECT_NE(error.find("whorls[0].count"), std::string::npos) << error;
  d.whorls = {Ring(OrganKind::kPetal, 5), Ring(OrganKind::kSepal, 5)};
  d.whorls[1].adnate_to = 0;  // sepals cannot sit on petals
  EXPECT_FALSE(d.IsValid(&error));
  EXPECT_NE(error.find("whorls[1].adnate_to"), std::string::npos) << error;
  d.whorls[1].adnate_to = -1;
  d.region_outer = {0.5, 0.4, 0.7, 0.9};
  EXPECT_FALSE(d.IsValid(&error));
  EXPECT_NE(error.find("regions[1]"), std::string::npos) << error;
  EXPECT_THROW(LayoutFloralDiagram(d), std::invalid_argument);
}

}  // namespace
}  // namespace flower
}  // namespace plantkit
