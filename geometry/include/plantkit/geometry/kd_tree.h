#ifndef PLANTKIT_GEOMETRY_KD_TREE_H_
#define PLANTKIT_GEOMETRY_KD_TREE_H_

#include <Eigen/Core>
#include <memory>
#include <vector>

namespace plantkit {

/// Exact nearest-neighbour and radius search over a fixed set of 3D points
/// (point clouds, skeleton nodes), a facade over FLANN's single kd-tree
/// (kept out of this header). Results are sorted by distance, ties by point
/// index, so they are deterministic. Searches are const and may run from
/// several threads at once.
class KdTree {
 public:
  struct Options {
    /// Points per leaf of the tree (speed only, results do not change).
    int leaf_size = 10;
  };

  KdTree();
  /// Builds over a copy of `points` [m]; throws std::invalid_argument on a
  /// non-finite coordinate.
  explicit KdTree(const std::vector<Eigen::Vector3d>& points);
  KdTree(const std::vector<Eigen::Vector3d>& points, const Options& options);
  ~KdTree();
  KdTree(KdTree&&) noexcept;
  KdTree& operator=(KdTree&&) noexcept;
  KdTree(const KdTree&) = delete;
  KdTree& operator=(const KdTree&) = delete;

  /// Number of points indexed.
  int size() const;
  bool empty() const { return size() == 0; }
  /// [m] point i as indexed.
  const Eigen::Vector3d& point(int i) const;

  /// The min(k, size()) points nearest to `query`: indices into the points and
  /// squared distances [m^2], nearest first. Either output may be nullptr.
  /// k < 0 throws std::invalid_argument.
  void Nearest(const Eigen::Vector3d& query,
               int k,
               std::vector<int>* indices,
               std::vector<double>* squared_distances) const;

  /// Index of the nearest point (-1 when empty); its squared distance [m^2]
  /// in *squared_distance when not nullptr.
  int NearestOne(const Eigen::Vector3d& query,
                 double* squared_distance = nullptr) const;

  /// Every point within `radius` [m] of `query` (distance <= radius), nearest
  /// first. Either output may be nullptr. radius < 0 throws.
  void WithinRadius(const Eigen::Vector3d& query,
                    double radius,
                    std::vector<int>* indices,
                    std::vector<double>* squared_distances) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace plantkit

#endif  // PLANTKIT_GEOMETRY_KD_TREE_H_
