#include "plantkit/modeling/internode_segmentation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/test_util.h"

namespace plantkit {
namespace {

// A straight vertical trunk of `length` m drawn with the given coarse points
// (z values).
PlantGraph StraightTrunk(const std::vector<double>& z) {
  PlantGraph g;
  g.AddRoot(Eigen::Vector3d(0, 0, z[0]), 0.02);
  for (size_t i = 1; i < z.size(); ++i) {
    g.AddNode(static_cast<int>(i) - 1, EdgeType::kSuccessor,
              Eigen::Vector3d(0, 0, z[i]), 0.02 - 0.01 * z[i]);
  }
  return g;
}

std::vector<double> TrunkInternodes(const PlantGraph& g) {
  std::vector<double> lengths;
  const std::vector<Axis> axes = g.Axes();
  for (int k : axes[0].nodes) {
    if (k != 0) lengths.push_back(g.InternodeLength(k));
  }
  return lengths;
}

TEST(InternodeSegmentation, EqualByLengthSplitsEachSegment) {
  const PlantGraph in = StraightTrunk({0.0, 0.3, 1.0});
  InternodeSegmentationOptions o;
  o.mode = SegmentationMode::kEqual;
  o.internode_length = 0.1;
  PlantGraph out;
  InternodeSegmentationSummary summary;
  ASSERT_TRUE(SegmentInternodes(in, o, &out, &summary).ok());
  // 0.3 m -> 3 internodes, 0.7 m -> 7.
  ASSERT_EQ(out.size(), 11);
  for (double l : TrunkInternodes(out)) EXPECT_NEAR(l, 0.1, 1e-12);
  EXPECT_NEAR(out.TotalLength(), 1.0, 1e-12);
  EXPECT_EQ(out.node(0).position, in.node(0).position);
  EXPECT_EQ(out.node(10).position, in.node(2).position);
  EXPECT_EQ(out.node(3).position, in.node(1).position);  // original kept
  // Radius interpolated along the arc: 0.02 - 0.01 z.
  EXPECT_NEAR(out.node(5).radius, 0.02 - 0.01 * 0.5, 1e-12);
  ASSERT_EQ(summary.axes.size(), 1u);
  EXPECT_EQ(summary.axes[0].internodes, 10);
  EXPECT_EQ(summary.axes[0].original_internodes, 2);
}

// A sketch or scan often knows only the root's radius: the new nodes must
// stay unknown for the pipe model, not fall linearly to 0 above the root.
TEST(InternodeSegmentation,
     NewNodesKeepTheBranchLookAndAnUnknownRadius) {
  PlantGraph in;
  in.AddRoot(Eigen::Vector3d(0, 0, 0), 0.03);
  in.mutable_node(0).radius_source = ValueSource::kMeasured;
  in.AddNode(0, EdgeType::kSuccessor, Eigen::Vector3d(0, 0, 0.4), 0.0);
  in.AddNode(1, EdgeType::kSuccessor, Eigen::Vector3d(0, 0, 1.0), 0.0);
  // A batch edit's branch colour is on every node; new nodes keep it too.
  for (int i = 0; i < in.size(); ++i)
    in.mutable_node(i).features["colour"] = "#aa3300";
  InternodeSegmentationOptions o;
  o.mode = SegmentationMode::kEqual;
  o.internode_length = 0.1;
  PlantGraph out;
  ASSERT_TRUE(SegmentInternodes(in, o, &out, nullptr).ok());
  ASSERT_EQ(out.size(), 11);
  EXPECT_DOUBLE_EQ(out.node(0).radius, 0.03);
  EXPECT_EQ(out.node(0).radius_source, ValueSource::kMeasured);
  for (int i = 1; i < out.size(); ++i) {
    EXPECT_EQ(out.node(i).features.at("colour"), "#aa3300") << "node " << i;
    EXPECT_EQ(out.node(i).radius, 0.0) << "node " << i;
    EXPECT_EQ(out.node(i).radius_source, ValueSource::kUnknown) << "node " << i;
  }
}

// Allometric division drops original nodes that bear nothing; a radius
// measured on one moves to the nearest new node instead of being lost.
TEST(InternodeSegmentation, DroppedMeasuredRadiusMovesToTheNearestNewNode) {
  PlantGraph in;
  in.AddRoot(Eigen::Vector3d(0, 0, 0), 0.03);
  in.AddNode(0, EdgeType::kSuccessor, Eigen::Vector3d(0, 0, 0.47), 0.02);
  in.AddNode(1, EdgeType::kSuccessor, Eigen::Vector3d(0, 0, 1.0), 0.0);
  in.mutable_node(0).radius_source = ValueSource::kMeasured;
  in.mutable_node(1).radius_source = ValueSource::kMeasured;
  InternodeSegmentationOptions o;
  o.mode = SegmentationMode::kAllometric;
  o.law = [](int) { return 0.1; };
  PlantGraph out;
  ASSERT_TRUE(SegmentInternodes(in, o, &out, nullptr).ok());
  ASSERT_EQ(out.size(), 11);
  for (int i = 0; i < out.size(); ++i) {
    const double z = out.node(i).position.z();
    SCOPED_TRACE("z = " + std::to_string(z));
    if (i == 0) {
      EXPECT_EQ(out.node(i).radius_source, ValueSource::kMeasured);
    } else if (z < 0.47) {  // between two known radii: interpolated
      EXPECT_NEAR(out.node(i).radius, 0.03 - 0.01 * z / 0.47, 1e-12);
      EXPECT_EQ(out.node(i).radius_source, ValueSource::kDerived);
    } else if (std::abs(z - 0.5) < 1e-9) {  // nearest to the dropped node
      EXPECT_DOUBLE_EQ(out.node(i).radius, 0.02);
      EXPECT_EQ(out.node(i).radius_source, ValueSource::kMeasured);
    } else {  // toward the unknown tip: left to the pipe model
      EXPECT_EQ(out.node(i).radius, 0.0);
      EXPECT_EQ(out.node(i).radius_source, ValueSource::kUnknown);
    }
  }
}

TEST(InternodeSegmentation, EqualByCountSharesByLength) {
  const PlantGraph in = StraightTrunk({0.0, 0.3, 1.0});
  InternodeSegmentationOptions o;
  o.mode = SegmentationMode::kEqual;
  o.internode_count = 5;
  PlantGraph out;
  ASSERT_TRUE(SegmentInternodes(in, o, &out, nullptr).ok());
  // Quotas 1.5 and 3.5: floors 1 and 3, the tie on the remainder goes to the
  // first segment -> 2 + 3.
  const std::vector<double> l = TrunkInternodes(out);
  ASSERT_EQ(l.size(), 5u);
  EXPECT_NEAR(l[0], 0.15, 1e-12);
  EXPECT_NEAR(l[1], 0.15, 1e-12);
  for (int i = 2; i < 5; ++i) EXPECT_NEAR(l[i], 0.7 / 3.0, 1e-12);
}

TEST(InternodeSegmentation, AllometricFollowsTheAppleLaw) {
  // 50 cm trunk. Apple law y(x) = -0.06 x^2 + 0.821 x + 3.707 cm, worked by
  // hand: y(1..9) = 4.468 5.109 5.630 6.031 6.312 6.473 6.514 6.435 6.236;
  // S8 = 46.972 (3.028 short of 50), S9 = 53.208 (3.208 over): 8 internodes,
  // scaled by 50 / 46.972.
  const double y[] = {4.468, 5.109, 5.630, 6.031, 6.312, 6.473, 6.514, 6.435};
  const PlantGraph in = StraightTrunk({0.0, 0.2, 0.5});
  InternodeSegmentationOptions o;  // allometric apple defaults
  PlantGraph out;
  InternodeSegmentationSummary summary;
  ASSERT_TRUE(SegmentInternodes(in, o, &out, &summary).ok());
  const std::vector<double> l = TrunkInternodes(out);  // base to tip
  ASSERT_EQ(l.size(), 8u);
  for (int x = 1; x <= 8; ++x) {
    EXPECT_NEAR(l[8 - x], y[x - 1] / 100.0 * 50.0 / 46.972, 1e-12) << x;
    EXPECT_NEAR(l[8 - x] / l[7], y[x - 1] / y[0], 1e-12) << x;
  }
  EXPECT_NEAR(out.TotalLength(), 0.5, 1e-12);
  EXPECT_EQ(out.node(out.size() - 1).position, in.node(2).position);
  EXPECT_NEAR(summary.axes[0].scale, 50.0 / 46.972, 1e-12);
  // Ranks from the top of the new graph match the law's x.
  const std::vector<int> rank = out.RanksFromTop();
  EXPECT_EQ(rank[out.size() - 1], 1);
  EXPECT_EQ(rank[1], 8);
}

TEST(InternodeSegmentation, VariationIsSeededAndBounded) {
  const PlantGraph in = StraightTrunk({0.0, 0.4, 1.2});
  InternodeSegmentationOptions o;
  PlantGraph plain, a, b, c;
  ASSERT_TRUE(SegmentInternodes(in, o, &plain, nullptr).ok());
  o.variation_percent = 20.0;
  o.seed = 7;
  ASSERT_TRUE(SegmentInternodes(in, o, &a, nullptr).ok());
  ASSERT_TRUE(SegmentInternodes(in, o, &b, nullptr).ok());
  o.seed = 8;
  ASSERT_TRUE(SegmentInternodes(in, o, &c, nullptr).ok());
  ASSERT_EQ(a.size(), plain.size());
  ASSERT_EQ(c.size(), plain.size());
  bool differs = false;
  for (int i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.node(i).position, b.node(i).position) << i;  // same seed
    if ((a.node(i).position - c.node(i).position).norm() > 1e-6) differs = true;
  }
  EXPECT_TRUE(differs) << "seeds 7 and 8 gave the same internodes";
  const std::vector<double> l0 = TrunkInternodes(plain);
  const std::vector<double> la = TrunkInternodes(a);
  double max_dev = 0.0;
  for (size_t i = 0; i < l0.size(); ++i) {
    const double dev = std::abs(la[i] / l0[i] - 1.0);
    EXPECT_LE(dev, 0.20 + 1e-12) << i;
    max_dev = std::max(max_dev, dev);
  }
  EXPECT_GT(max_dev, 0.05);  // the variation did something
  EXPECT_NEAR(a.TotalLength(), 1.2, 1e-12);
  EXPECT_EQ(a.node(a.size() - 1).position, in.node(2).position);
}

TEST(InternodeSegmentationOptions, IsValidNamesTheField) {
  InternodeSegmentationOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error));
  o.variation_percent = 100;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("variation_percent = 100"), std::string::npos);
  o = InternodeSegmentationOptions();
  o.p1 = 0;
  o.p2 = 0;
  o.p3 = -1;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("p1 + p2 + p3"), std::string::npos);
  o = InternodeSegmentationOptions();
  o.mode = SegmentationMode::kEqual;
  o.internode_length = 0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("internode_length = 0"), std::string::npos);
  PlantGraph out;
  EXPECT_EQ(SegmentInternodes(StraightTrunk({0, 1}), o, &out, nullptr).code(),
            StatusCode::kInvalidInput);
}

}  // namespace
}  // namespace plantkit
