// Internode segmentation of the digitized young apple tree, read through the
// measurement regulation (reconstruct), hence an integration test.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "common/test_util.h"
#include "plantkit/modeling/internode_segmentation.h"
#include "plantkit/reconstruct/measurement_regulation.h"

namespace plantkit {
namespace {

PlantGraph YoungApple() {
  PlantGraph g;
  Status s = ReadPlantGraphFromDigitizerFile(
      testing::DataPath("digitizer/young_apple.txt"),
      MeasurementRegulationOptions(), &g);
  EXPECT_TRUE(s.ok()) << s.ToString();
  return g;
}

TEST(InternodeSegmentation, BranchNodesStayOnTheirBearingAxis) {
  const PlantGraph in = YoungApple();
  const std::vector<Axis> in_axes = in.Axes();
  for (SegmentationMode mode :
       {SegmentationMode::kEqual, SegmentationMode::kAllometric}) {
    InternodeSegmentationOptions o;
    o.mode = mode;
    o.internode_length = 0.04;
    o.variation_percent = 10.0;
    PlantGraph out;
    InternodeSegmentationSummary summary;
    Status s = SegmentInternodes(in, o, &out, &summary);
    ASSERT_TRUE(s.ok()) << s.ToString();
    std::string error;
    ASSERT_TRUE(out.IsValid(&error)) << error;
    const std::vector<Axis> out_axes = out.Axes();
    ASSERT_EQ(out_axes.size(), in_axes.size());
    EXPECT_GT(out.size(), in.size());
    for (size_t a = 0; a < in_axes.size(); ++a) {
      EXPECT_EQ(out_axes[a].parent_axis, in_axes[a].parent_axis);
      EXPECT_EQ(out_axes[a].branch_type, in_axes[a].branch_type);
      // Same tip; a branch is borne by a node at its original bearing point.
      EXPECT_EQ(out.node(out_axes[a].nodes.back()).position,
                in.node(in_axes[a].nodes.back()).position);
      if (in_axes[a].base_node >= 0) {
        EXPECT_EQ(out.node(out_axes[a].base_node).position,
                  in.node(in_axes[a].base_node).position)
            << "axis " << a << " mode " << ToString(mode);
      }
    }
    if (mode == SegmentationMode::kEqual) {
      // Every original node kept: exact total length.
      EXPECT_NEAR(out.TotalLength(), in.TotalLength(), 1e-12);
    } else {
      // Chords cut the corners of the polyline: never longer.
      EXPECT_LE(out.TotalLength(), in.TotalLength() + 1e-12);
      double arcs = 0.0;
      for (const AxisSegmentation& as : summary.axes) arcs += as.length;
      EXPECT_NEAR(arcs, in.TotalLength(), 1e-12);
    }
  }
}

TEST(InternodeSegmentation, WithoutKeepingBranchNodesChildrenReattachNearby) {
  const PlantGraph in = YoungApple();
  InternodeSegmentationOptions o;
  o.keep_branch_nodes = false;
  PlantGraph out;
  ASSERT_TRUE(SegmentInternodes(in, o, &out, nullptr).ok());
  const std::vector<Axis> in_axes = in.Axes();
  const std::vector<Axis> out_axes = out.Axes();
  ASSERT_EQ(out_axes.size(), in_axes.size());
  for (size_t a = 1; a < in_axes.size(); ++a) {
    // The new bearing node is on the bearing axis, within one internode
    // (< 7 cm, the apple law's longest) of the original insertion.
    const double d = (out.node(out_axes[a].base_node).position -
                      in.node(in_axes[a].base_node).position)
                         .norm();
    EXPECT_LT(d, 0.07) << a;
    EXPECT_EQ(out.AxisOfNodes()[out_axes[a].base_node],
              out_axes[a].parent_axis);
  }
}

}  // namespace
}  // namespace plantkit
