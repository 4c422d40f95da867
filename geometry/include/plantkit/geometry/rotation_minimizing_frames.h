#ifndef PLANTKIT_GEOMETRY_ROTATION_MINIMIZING_FRAMES_H_
#define PLANTKIT_GEOMETRY_ROTATION_MINIMIZING_FRAMES_H_

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace plantkit {

/// An orthonormal frame along a curve: tangent T, normal N and binormal
/// B = T x N (right-handed). The cross-sections of a branch are circles in the
/// (N, B) plane.
struct CurveFrame {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< [m]
  Eigen::Vector3d tangent = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();
  Eigen::Vector3d binormal = Eigen::Vector3d::UnitY();
};

/// A unit vector perpendicular to `tangent` (unit), chosen deterministically:
/// the world axis least aligned with the tangent, made orthogonal to it.
Eigen::Vector3d AnyPerpendicular(const Eigen::Vector3d& tangent);

/// One step of the double reflection method (Wang, Juettler, Zheng, Liu,
/// "Computation of rotation minimizing frames", ACM TOG 27(1), 2008, algorithm
/// in section 4): transports the normal `r0` at (x0, t0) to the point x1 with
/// unit tangent t1. Returns the new normal, unit and orthogonal to t1.
inline Eigen::Vector3d DoubleReflectionStep(const Eigen::Vector3d& x0,
                                            const Eigen::Vector3d& t0,
                                            const Eigen::Vector3d& r0,
                                            const Eigen::Vector3d& x1,
                                            const Eigen::Vector3d& t1) {
  // Reflection 1 in the bisecting plane of x0 and x1.
  const Eigen::Vector3d v1 = x1 - x0;
  const double c1 = v1.squaredNorm();
  Eigen::Vector3d r_l = r0;
  Eigen::Vector3d t_l = t0;
  if (c1 > 0.0) {
    r_l = r0 - (2.0 / c1) * v1.dot(r0) * v1;
    t_l = t0 - (2.0 / c1) * v1.dot(t0) * v1;
  }
  // Reflection 2 maps t_l onto t1.
  const Eigen::Vector3d v2 = t1 - t_l;
  const double c2 = v2.squaredNorm();
  Eigen::Vector3d r1 = r_l;
  if (c2 > 1e-300) r1 = r_l - (2.0 / c2) * v2.dot(r_l) * v2;
  // Remove rounding drift so the frame stays orthonormal over long axes.
  r1 -= r1.dot(t1) * t1;
  const double norm = r1.norm();
  return norm > 1e-12 ? Eigen::Vector3d(r1 / norm) : AnyPerpendicular(t1);
}

/// Rotation minimizing frames (no twist about the tangent) along a sampled
/// curve: `points` [m] and their unit `tangents`, same size. The first normal
/// is `initial_normal` made orthogonal to the first tangent (AnyPerpendicular
/// when it is zero or parallel). Returns one frame per point.
std::vector<CurveFrame> ComputeRotationMinimizingFrames(
    const std::vector<Eigen::Vector3d>& points,
    const std::vector<Eigen::Vector3d>& tangents,
    const Eigen::Vector3d& initial_normal = Eigen::Vector3d::Zero());

}  // namespace plantkit

#endif  // PLANTKIT_GEOMETRY_ROTATION_MINIMIZING_FRAMES_H_
