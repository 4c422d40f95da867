#include "plantkit/modeling/canopy/leaf_inclination.h"

#include <algorithm>
#include <cmath>

namespace plantkit {
namespace canopy {

namespace {
constexpr double kHalfPi = 1.57079632679489661923;
}

double ExpDecayInclination(double a0, double a1, double a2, int rank) {
  const double li = a0 * std::exp(-static_cast<double>(rank) / a1) + a2;
  return std::clamp(li, -kHalfPi, kHalfPi);
}

double InclinationToGround(const Eigen::Vector3d& direction) {
  const double n = direction.norm();
  if (!(n > 0)) return 0.0;
  return std::asin(std::clamp(direction.z() / n, -1.0, 1.0));
}

Eigen::Quaterniond OrganFrame(const Eigen::Vector3d& heading,
                              double inclination) {
  Eigen::Vector3d h(heading.x(), heading.y(), 0.0);
  if (h.norm() < 1e-12) h = Eigen::Vector3d::UnitX();
  h.normalize();
  const Eigen::Vector3d x = std::cos(inclination) * h +
                            std::sin(inclination) * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d y = Eigen::Vector3d::UnitZ().cross(h).normalized();
  const Eigen::Vector3d z = x.cross(y);
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = z;
  return Eigen::Quaterniond(r).normalized();
}

}  // namespace canopy
}  // namespace plantkit
