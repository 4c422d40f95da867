#include "plantkit/reconstruct/skeleton_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace plantkit {
namespace {

double PointSegment(const Eigen::Vector3d& p,
                    const Eigen::Vector3d& a,
                    const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double l2 = ab.squaredNorm();
  double t = l2 > 0 ? (p - a).dot(ab) / l2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (a + t * ab - p).norm();
}

}  // namespace

SkeletonMetrics ComputeSkeletonMetrics(const PlantGraph& graph) {
  SkeletonMetrics m;
  m.nodes = graph.size();
  if (graph.empty()) return m;
  const std::vector<Axis> axes = graph.Axes();
  m.branches = static_cast<int>(axes.size()) - 1;
  m.max_order = graph.MaxBranchOrder();
  m.total_length = graph.TotalLength();
  std::vector<int> child_count(graph.size(), 0);
  for (int i = 1; i < graph.size(); ++i) ++child_count[graph.node(i).parent];
  for (int i = 1; i < graph.size(); ++i) m.tips += child_count[i] == 0;
  const double z0 = graph.node(0).position.z();
  const double zb = z0 + kBreastHeight;
  const std::vector<int> axis_of = graph.AxisOfNodes();
  double trunk_r = -1, any_r = -1;
  for (int i = 0; i < graph.size(); ++i) {
    const PlantNode& n = graph.node(i);
    m.height = std::max(m.height, n.position.z() - z0);
    if (n.parent < 0) continue;
    const PlantNode& p = graph.node(n.parent);
    const double l = (n.position - p.position).norm();
    m.volume +=
        M_PI * l / 3.0 *
        (p.radius * p.radius + p.radius * n.radius + n.radius * n.radius);
    const double za = p.position.z(), zc = n.position.z();
    if ((za - zb) * (zc - zb) > 0 || za == zc) continue;
    const double t = (zb - za) / (zc - za);
    const double r = p.radius + t * (n.radius - p.radius);
    if (axis_of[i] == 0 && axis_of[n.parent] == 0)
      trunk_r = std::max(trunk_r, r);
    any_r = std::max(any_r, r);
  }
  const double r = trunk_r > 0 ? trunk_r : any_r;
  if (r > 0) {
    m.has_dbh = true;
    m.dbh = 2.0 * r;
  }
  return m;
}

NodeDistances NodeToSkeletonDistances(const PlantGraph& from,
                                      const PlantGraph& to) {
  NodeDistances d;
  if (from.empty() || to.empty()) return d;
  struct Segment {
    Eigen::Vector3d a, b, mid;
    double half;
  };
  std::vector<Segment> segs;
  for (int i = 1; i < to.size(); ++i) {
    const Eigen::Vector3d a = to.node(to.node(i).parent).position;
    const Eigen::Vector3d b = to.node(i).position;
    segs.push_back({a, b, 0.5 * (a + b), 0.5 * (b - a).norm()});
  }
  if (segs.empty()) {
    const Eigen::Vector3d r = to.node(0).position;
    segs.push_back({r, r, r, 0.0});
  }
  std::vector<double> dist;
  dist.reserve(from.size());
  size_t hint = 0;
  for (int i = 0; i < from.size(); ++i) {
    const Eigen::Vector3d& p = from.node(i).position;
    // Start from the previous answer: neighbouring nodes share segments.
    double best = PointSegment(p, segs[hint].a, segs[hint].b);
    for (size_t s = 0; s < segs.size(); ++s) {
      if ((p - segs[s].mid).norm() - segs[s].half >= best) continue;
      const double e = PointSegment(p, segs[s].a, segs[s].b);
      if (e < best) {
        best = e;
        hint = s;
      }
    }
    dist.push_back(best);
  }
  d.count = static_cast<int>(dist.size());
  double sum = 0, sum2 = 0;
  for (double x : dist) {
    sum += x;
    sum2 += x * x;
  }
  d.mean = sum / d.count;
  d.rmsd = std::sqrt(sum2 / d.count);
  std::sort(dist.begin(), dist.end());
  d.max = dist.back();
  const size_t rank =
      static_cast<size_t>(std::ceil(0.95 * d.count)) - 1;  // nearest rank
  d.p95 = dist[std::min(rank, dist.size() - 1)];
  return d;
}

}  // namespace plantkit
