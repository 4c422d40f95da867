#ifndef PLANTKIT_GEOMETRY_RIGID_TRANSFORM_H_
#define PLANTKIT_GEOMETRY_RIGID_TRANSFORM_H_

// Rigid fit of corresponding point pairs. Used for the digitizer's
// transmitter relocation (fixed marks digitized before and after moving the
// transmitter give the transform from the new frame to the old one) and for
// registering skeletons or clouds with known correspondences.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "plantkit/data_formats/status.h"

namespace plantkit {

struct RigidFitSummary {
  double rms_m = 0.0;  ///< [m] RMS residual over the pairs
  double max_m = 0.0;  ///< [m] largest residual
  int num_points = 0;
};

/// Least-squares rotation + translation T with T * from[i] ~ to[i] (Kabsch,
/// no scale; Kabsch 1976 with the reflection case turned into the nearest
/// rotation). Needs at least 3 pairs, not collinear, and as many `to` as
/// `from` (InvalidInput otherwise, the message starting "rigid fit: ").
/// `summary` may be nullptr.
Status FitRigidTransform(const std::vector<Eigen::Vector3d>& from,
                         const std::vector<Eigen::Vector3d>& to,
                         Eigen::Isometry3d* transform,
                         RigidFitSummary* summary);

}  // namespace plantkit

#endif  // PLANTKIT_GEOMETRY_RIGID_TRANSFORM_H_
