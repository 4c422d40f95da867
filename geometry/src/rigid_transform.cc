#include "plantkit/geometry/rigid_transform.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <string>

namespace plantkit {

Status FitRigidTransform(const std::vector<Eigen::Vector3d>& from,
                         const std::vector<Eigen::Vector3d>& to,
                         Eigen::Isometry3d* transform,
                         RigidFitSummary* summary) {
  if (from.size() != to.size()) {
    return Status::InvalidInput("rigid fit: " + std::to_string(from.size()) +
                                " points to move but " +
                                std::to_string(to.size()) + " targets");
  }
  const int n = static_cast<int>(from.size());
  if (n < 3) {
    return Status::InvalidInput("rigid fit: need at least 3 point pairs, got " +
                                std::to_string(n));
  }
  Eigen::Vector3d cf = Eigen::Vector3d::Zero(), ct = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    cf += from[i];
    ct += to[i];
  }
  cf /= n;
  ct /= n;
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) h += (from[i] - cf) * (to[i] - ct).transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(
      h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d sv = svd.singularValues();
  if (sv[1] <= 1e-9 * std::max(1.0, sv[0])) {
    return Status::InvalidInput(
        "rigid fit: the points are collinear; use at least 3 points that span "
        "a triangle");
  }
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0)
    d(2, 2) = -1;
  const Eigen::Matrix3d r = svd.matrixV() * d * svd.matrixU().transpose();
  *transform = Eigen::Isometry3d::Identity();
  transform->linear() = r;
  transform->translation() = ct - r * cf;
  if (summary) {
    double sum = 0, mx = 0;
    for (int i = 0; i < n; ++i) {
      const double e = (*transform * from[i] - to[i]).norm();
      sum += e * e;
      mx = std::max(mx, e);
    }
    summary->rms_m = std::sqrt(sum / n);
    summary->max_m = mx;
    summary->num_points = n;
  }
  return Status::Ok();
}

}  // namespace plantkit
