#ifndef PLANTKIT_ACQUISITION_RIGID_TRANSFORM_H_
#define PLANTKIT_ACQUISITION_RIGID_TRANSFORM_H_

// Transmitter relocation for plants larger than the tracker's range: fixed
// reference marks digitized before and after moving the transmitter give the
// rigid transform from the new frame to the old one.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "plantkit/data_formats/status.h"

namespace plantkit {

struct RigidFitSummary {
  double rms_m = 0.0;  ///< [m] RMS residual over the marks
  double max_m = 0.0;  ///< [m] largest residual
  int num_points = 0;
};

/// Least-squares rotation + translation T with T * from[i] ~ to[i] (Kabsch,
/// no scale). Needs at least 3 pairs, not collinear (InvalidInput otherwise).
Status FitRigidTransform(const std::vector<Eigen::Vector3d>& from,
                         const std::vector<Eigen::Vector3d>& to,
                         Eigen::Isometry3d* transform,
                         RigidFitSummary* summary);

}  // namespace plantkit

#endif  // PLANTKIT_ACQUISITION_RIGID_TRANSFORM_H_
