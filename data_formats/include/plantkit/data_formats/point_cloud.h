#ifndef PLANTKIT_DATA_FORMATS_POINT_CLOUD_H_
#define PLANTKIT_DATA_FORMATS_POINT_CLOUD_H_

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

namespace plantkit {

/// A scanned plant: positions plus optional per-point attributes. Every
/// non-empty attribute has exactly one entry per point.
struct PointCloud {
  std::vector<Eigen::Vector3d> positions;  ///< [m] Z up
  std::vector<Eigen::Vector3d> normals;    ///< unit vectors, or empty
  std::vector<Eigen::Vector3f> colors;     ///< RGB in [0, 1], or empty
  /// Named scalar fields ("intensity", "label", ...), one value per point.
  std::map<std::string, std::vector<double>> scalars;

  int size() const { return static_cast<int>(positions.size()); }
  bool empty() const { return positions.empty(); }
  /// False, naming the attribute, if an attribute's size differs from the
  /// number of points or a position is not finite.
  bool IsValid(std::string* error) const;
  /// Keeps the points whose indices are given (in that order), with all
  /// their attributes.
  PointCloud Select(const std::vector<int>& indices) const;
  /// [m] axis-aligned bounds, min and max corners; zeros when empty.
  void Bounds(Eigen::Vector3d* min_corner, Eigen::Vector3d* max_corner) const;
};

}  // namespace plantkit

#endif  // PLANTKIT_DATA_FORMATS_POINT_CLOUD_H_
