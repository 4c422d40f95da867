#include "plantkit/geometry/kd_tree.h"

#include <algorithm>
#include <cmath>
#include <flann/flann.hpp>
#include <numeric>
#include <utility>

#include "plantkit/data_formats/check.h"

namespace plantkit {

struct KdTree::Impl {
  std::vector<Eigen::Vector3d> points;
  std::unique_ptr<flann::KDTreeSingleIndex<flann::L2_Simple<double>>> index;
};

namespace {

static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double),
              "points are handed to FLANN as a packed n x 3 matrix");

// Sorts (index, squared distance) pairs by distance then index, so equal
// distances come out in one order whatever the tree visited first.
void SortResults(std::vector<std::pair<double, int>>* r) {
  std::sort(r->begin(), r->end());
}

void Emit(const std::vector<std::pair<double, int>>& r,
          std::vector<int>* indices,
          std::vector<double>* squared_distances) {
  if (indices) {
    indices->resize(r.size());
    for (size_t i = 0; i < r.size(); ++i) (*indices)[i] = r[i].second;
  }
  if (squared_distances) {
    squared_distances->resize(r.size());
    for (size_t i = 0; i < r.size(); ++i) (*squared_distances)[i] = r[i].first;
  }
}

}  // namespace

KdTree::KdTree() : impl_(std::make_unique<Impl>()) {}

KdTree::KdTree(const std::vector<Eigen::Vector3d>& points)
    : KdTree(points, Options()) {}

KdTree::KdTree(const std::vector<Eigen::Vector3d>& points,
               const Options& options)
    : impl_(std::make_unique<Impl>()) {
  PLANTKIT_CHECK(options.leaf_size >= 1)
      << "leaf_size = " << options.leaf_size << " (must be >= 1)";
  for (size_t i = 0; i < points.size(); ++i) {
    PLANTKIT_CHECK(points[i].allFinite())
        << "point " << i << " has a non-finite coordinate";
  }
  impl_->points = points;
  if (points.empty()) return;
  flann::Matrix<double> data(impl_->points[0].data(), impl_->points.size(), 3);
  // reorder = false: the index refers to impl_->points, which it outlives.
  impl_->index =
      std::make_unique<flann::KDTreeSingleIndex<flann::L2_Simple<double>>>(
          data, flann::KDTreeSingleIndexParams(options.leaf_size, false));
  impl_->index->buildIndex();
}

KdTree::~KdTree() = default;
KdTree::KdTree(KdTree&&) noexcept = default;
KdTree& KdTree::operator=(KdTree&&) noexcept = default;

int KdTree::size() const {
  return impl_ ? static_cast<int>(impl_->points.size()) : 0;
}

const Eigen::Vector3d& KdTree::point(int i) const {
  PLANTKIT_CHECK(i >= 0 && i < size()) << "point " << i << " of " << size();
  return impl_->points[i];
}

void KdTree::Nearest(const Eigen::Vector3d& query,
                     int k,
                     std::vector<int>* indices,
                     std::vector<double>* squared_distances) const {
  PLANTKIT_CHECK(k >= 0) << "k = " << k << " (must be >= 0)";
  PLANTKIT_CHECK(query.allFinite()) << "non-finite query";
  std::vector<std::pair<double, int>> r;
  const int n = size();
  k = std::min(k, n);
  if (k > 0) {
    std::vector<size_t> idx(k);
    std::vector<double> dist(k);
    Eigen::Vector3d q = query;
    flann::Matrix<double> qm(q.data(), 1, 3);
    flann::Matrix<size_t> im(idx.data(), 1, k);
    flann::Matrix<double> dm(dist.data(), 1, k);
    flann::SearchParams params;
    params.eps = 0.0f;  // exact
    params.sorted = true;
    params.cores = 1;
    impl_->index->knnSearch(qm, im, dm, k, params);
    r.reserve(k);
    for (int i = 0; i < k; ++i) {
      const int j = static_cast<int>(idx[i]);
      // Recompute in double so distances do not depend on FLANN's
      // accumulation order.
      r.emplace_back((impl_->points[j] - query).squaredNorm(), j);
    }
    SortResults(&r);
  }
  Emit(r, indices, squared_distances);
}

int KdTree::NearestOne(const Eigen::Vector3d& query,
                       double* squared_distance) const {
  std::vector<int> idx;
  std::vector<double> dist;
  Nearest(query, 1, &idx, &dist);
  if (idx.empty()) {
    if (squared_distance) *squared_distance = 0.0;
    return -1;
  }
  if (squared_distance) *squared_distance = dist[0];
  return idx[0];
}

void KdTree::WithinRadius(const Eigen::Vector3d& query,
                          double radius,
                          std::vector<int>* indices,
                          std::vector<double>* squared_distances) const {
  PLANTKIT_CHECK(radius >= 0.0 && std::isfinite(radius))
      << "radius = " << radius << " (must be finite and >= 0)";
  PLANTKIT_CHECK(query.allFinite()) << "non-finite query";
  std::vector<std::pair<double, int>> r;
  if (size() > 0) {
    const double r2 = radius * radius;
    // FLANN takes the squared radius as float: search slightly wider, then
    // keep exactly the points within the radius in double.
    const float wide = static_cast<float>(r2 * (1.0 + 1e-5) + 1e-30);
    std::vector<std::vector<size_t>> idx;
    std::vector<std::vector<double>> dist;
    Eigen::Vector3d q = query;
    flann::Matrix<double> qm(q.data(), 1, 3);
    flann::SearchParams params;
    params.eps = 0.0f;
    params.sorted = false;
    params.cores = 1;
    params.max_neighbors = -1;
    impl_->index->radiusSearch(qm, idx, dist, wide, params);
    if (!idx.empty()) {
      r.reserve(idx[0].size());
      for (size_t j : idx[0]) {
        const double d = (impl_->points[j] - query).squaredNorm();
        if (d <= r2) r.emplace_back(d, static_cast<int>(j));
      }
    }
    SortResults(&r);
  }
  Emit(r, indices, squared_distances);
}

}  // namespace plantkit
