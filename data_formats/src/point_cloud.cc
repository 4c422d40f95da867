#include "plantkit/data_formats/point_cloud.h"

namespace plantkit {

bool PointCloud::IsValid(std::string* error) const {
  const size_t n = positions.size();
  for (size_t i = 0; i < n; ++i) {
    if (!positions[i].allFinite()) {
      *error = "positions: point " + std::to_string(i) + " is not finite";
      return false;
    }
  }
  if (!normals.empty() && normals.size() != n) {
    *error = "normals: " + std::to_string(normals.size()) + " for " +
             std::to_string(n) + " points";
    return false;
  }
  if (!colors.empty() && colors.size() != n) {
    *error = "colors: " + std::to_string(colors.size()) + " for " +
             std::to_string(n) + " points";
    return false;
  }
  for (const auto& [name, values] : scalars) {
    if (values.size() != n) {
      *error = "scalars['" + name + "']: " + std::to_string(values.size()) +
               " for " + std::to_string(n) + " points";
      return false;
    }
  }
  return true;
}

PointCloud PointCloud::Select(const std::vector<int>& indices) const {
  PointCloud out;
  out.positions.reserve(indices.size());
  for (int i : indices) out.positions.push_back(positions.at(i));
  if (!normals.empty())
    for (int i : indices) out.normals.push_back(normals.at(i));
  if (!colors.empty())
    for (int i : indices) out.colors.push_back(colors.at(i));
  for (const auto& [name, values] : scalars) {
    std::vector<double>& v = out.scalars[name];
    v.reserve(indices.size());
    for (int i : indices) v.push_back(values.at(i));
  }
  return out;
}

void PointCloud::Bounds(Eigen::Vector3d* min_corner,
                        Eigen::Vector3d* max_corner) const {
  if (positions.empty()) {
    *min_corner = *max_corner = Eigen::Vector3d::Zero();
    return;
  }
  *min_corner = *max_corner = positions.front();
  for (const Eigen::Vector3d& p : positions) {
    *min_corner = min_corner->cwiseMin(p);
    *max_corner = max_corner->cwiseMax(p);
  }
}

}  // namespace plantkit
