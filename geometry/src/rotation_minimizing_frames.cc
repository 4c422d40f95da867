#include "plantkit/geometry/rotation_minimizing_frames.h"

#include <cmath>

#include "plantkit/data_formats/check.h"

namespace plantkit {

Eigen::Vector3d AnyPerpendicular(const Eigen::Vector3d& tangent) {
  const Eigen::Vector3d a = tangent.cwiseAbs();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
  if (a.y() < a.x() && a.y() <= a.z()) {
    axis = Eigen::Vector3d::UnitY();
  } else if (a.z() < a.x() && a.z() < a.y()) {
    axis = Eigen::Vector3d::UnitZ();
  }
  Eigen::Vector3d n = axis - axis.dot(tangent) * tangent;
  return n.normalized();
}

std::vector<CurveFrame> ComputeRotationMinimizingFrames(
    const std::vector<Eigen::Vector3d>& points,
    const std::vector<Eigen::Vector3d>& tangents,
    const Eigen::Vector3d& initial_normal) {
  PLANTKIT_CHECK(points.size() == tangents.size())
      << points.size() << " points but " << tangents.size() << " tangents";
  std::vector<CurveFrame> frames(points.size());
  if (points.empty()) return frames;
  for (size_t i = 0; i < points.size(); ++i) {
    PLANTKIT_CHECK(std::abs(tangents[i].norm() - 1.0) < 1e-6)
        << "tangent " << i << " is not a unit vector";
  }
  Eigen::Vector3d r =
      initial_normal - initial_normal.dot(tangents[0]) * tangents[0];
  if (!(r.norm() > 1e-9)) {
    r = AnyPerpendicular(tangents[0]);
  } else {
    r.normalize();
  }
  for (size_t i = 0; i < points.size(); ++i) {
    if (i > 0) {
      r = DoubleReflectionStep(points[i - 1], tangents[i - 1], r, points[i],
                               tangents[i]);
    }
    CurveFrame& f = frames[i];
    f.point = points[i];
    f.tangent = tangents[i];
    f.normal = r;
    f.binormal = tangents[i].cross(r);
  }
  return frames;
}

}  // namespace plantkit
