#ifndef PLANTKIT_TESTS_MODELING_CANOPY_CANOPY_TEST_PLANT_H_
#define PLANTKIT_TESTS_MODELING_CANOPY_CANOPY_TEST_PLANT_H_

// A hand-built skeleton for the canopy tests, with counts known by
// construction:
//   trunk: root + 4 nodes straight up, 0.5 m internodes (4 internodes);
//   a flat shoot (5.7 deg) on trunk node 2: 6 internodes of 0.2 m;
//   a steep lateral branch (70 deg, straight) on trunk node 3: 7 internodes
//   of 0.1 m along (0, cos 70, sin 70).

#include <Eigen/Core>
#include <cmath>

#include "plantkit/data_formats/plant_graph.h"

namespace plantkit {
namespace testing {

constexpr int kTrunkInternodes = 4;
constexpr int kShootInternodes = 6;
constexpr int kLateralInternodes = 7;
constexpr double kLateralInclinationDeg = 70.0;

inline Eigen::Vector3d LateralDirection() {
  const double a = kLateralInclinationDeg * 3.14159265358979323846 / 180.0;
  return Eigen::Vector3d(0, std::cos(a), std::sin(a));
}

inline PlantGraph CanopyTestPlant() {
  PlantGraph g;
  int prev = g.AddRoot(Eigen::Vector3d(0, 0, 0), 0.03);
  int trunk[5] = {prev, -1, -1, -1, -1};
  for (int k = 1; k <= kTrunkInternodes; ++k) {
    prev = g.AddNode(prev, EdgeType::kSuccessor, {0, 0, 0.5 * k},
                     0.03 - 0.005 * k);
    trunk[k] = prev;
  }
  prev = trunk[2];
  for (int k = 1; k <= kShootInternodes; ++k)
    prev = g.AddNode(prev, k == 1 ? EdgeType::kBranch : EdgeType::kSuccessor,
                     {0.2 * k, 0, 1.0 + 0.02 * k}, 0.005, BranchType::kShoot);
  prev = trunk[3];
  const Eigen::Vector3d d = LateralDirection();
  for (int k = 1; k <= kLateralInternodes; ++k)
    prev = g.AddNode(prev, k == 1 ? EdgeType::kBranch : EdgeType::kSuccessor,
                     Eigen::Vector3d(0, 0, 1.5) + 0.1 * k * d, 0.004,
                     BranchType::kLateralBranch);
  return g;
}

}  // namespace testing
}  // namespace plantkit

#endif  // PLANTKIT_TESTS_MODELING_CANOPY_CANOPY_TEST_PLANT_H_
