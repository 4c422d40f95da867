#include "plantkit/modeling/flower/receptacle.h"

#include <algorithm>
#include <cmath>

#include "mesh_util.h"
#include "plantkit/data_formats/check.h"

namespace plantkit {
namespace flower {

Receptacle::Receptacle(std::vector<Eigen::Vector2d> profile) {
  PLANTKIT_CHECK(profile.size() >= 2) << "a receptacle profile needs 2 points";
  for (const Eigen::Vector2d& p : profile) {
    PLANTKIT_CHECK(p.allFinite() && p.x() >= 0.0)
        << "profile points must be finite with x >= 0";
  }
  if (profile.front().x() > 0.0)
    profile.insert(profile.begin(), {0.0, profile.front().y()});
  // Drop repeated points (zero-length segments have no tangent).
  profile_.push_back(profile.front());
  for (size_t i = 1; i < profile.size(); ++i) {
    if ((profile[i] - profile_.back()).norm() > 1e-12)
      profile_.push_back(profile[i]);
  }
  PLANTKIT_CHECK(profile_.size() >= 2) << "the profile has zero length";
  arc_.assign(profile_.size(), 0.0);
  size_t rim = 0;
  for (size_t i = 1; i < profile_.size(); ++i) {
    arc_[i] = arc_[i - 1] + (profile_[i] - profile_[i - 1]).norm();
    if (profile_[i].x() > profile_[rim].x()) rim = i;
  }
  PLANTKIT_CHECK(profile_[rim].x() > 0.0)
      << "the profile never leaves the axis";
  arc_length_ = arc_.back();
  rim_arc_length_ = arc_[rim];
}

Receptacle Receptacle::Default(OvaryPosition ovary,
                               double radius,
                               double height) {
  PLANTKIT_CHECK(radius > 0.0 && height > 0.0)
      << "radius and height must be > 0";
  std::vector<Eigen::Vector2d> p;
  const int n = 8;
  if (ovary == OvaryPosition::kSuperior) {
    // Dome: apex at the top, quarter ellipse down to the rim, then in to the
    // pedicel.
    for (int i = 0; i <= n; ++i) {
      const double a = 0.5 * M_PI * i / n;
      p.emplace_back(radius * std::sin(a), height * std::cos(a));
    }
    p.emplace_back(0.45 * radius, -0.6 * height);
  } else {
    // Cup (hypanthium): apex at the bottom centre, wall up to the rim, then
    // down the outside to the pedicel. Half-inferior: a shallower cup.
    const double depth =
        ovary == OvaryPosition::kInferior ? height : 0.5 * height;
    for (int i = 0; i <= n; ++i) {
      const double a = 0.5 * M_PI * i / n;
      p.emplace_back(radius * std::sin(a), depth * (1.0 - std::cos(a)));
    }
    p.emplace_back(1.05 * radius, depth * 0.8);
    p.emplace_back(0.8 * radius, -0.3 * height);
    p.emplace_back(0.35 * radius, -0.9 * height);
  }
  return Receptacle(p);
}

Eigen::Vector2d Receptacle::ProfileAt(double s) const {
  s = std::min(std::max(s, 0.0), arc_length_);
  const size_t i = std::min<size_t>(
      profile_.size() - 2,
      std::upper_bound(arc_.begin(), arc_.end(), s) - arc_.begin() - 1);
  const double span = arc_[i + 1] - arc_[i];
  const double t = span > 0.0 ? (s - arc_[i]) / span : 0.0;
  return profile_[i] + t * (profile_[i + 1] - profile_[i]);
}

ReceptacleFrame Receptacle::FrameAt(double s, double azimuth) const {
  s = std::min(std::max(s, 0.0), arc_length_);
  // Tangent: the average of the two segments at a profile vertex, so organs
  // on a vertex do not snap to one side.
  const double eps = 1e-6 * arc_length_;
  const Eigen::Vector2d a = ProfileAt(std::max(0.0, s - eps));
  const Eigen::Vector2d b = ProfileAt(std::min(arc_length_, s + eps));
  Eigen::Vector2d t = b - a;
  if (t.norm() <= 0.0) t = Eigen::Vector2d(1.0, 0.0);
  t.normalize();
  const Eigen::Vector2d p = ProfileAt(s);
  const Eigen::Vector3d er(std::cos(azimuth), std::sin(azimuth), 0.0);
  const Eigen::Vector3d et(-std::sin(azimuth), std::cos(azimuth), 0.0);
  ReceptacleFrame f;
  f.point = p.x() * er + Eigen::Vector3d(0, 0, p.y());
  f.meridian = t.x() * er + t.y() * Eigen::Vector3d::UnitZ();
  f.normal = -t.y() * er + t.x() * Eigen::Vector3d::UnitZ();
  f.parallel = et;
  if (p.x() <= 1e-12 * std::max(1.0, arc_length_)) {
    // On the axis the surface of revolution's normal is the axis itself.
    f.normal = Eigen::Vector3d(0, 0, t.x() >= 0.0 ? 1.0 : -1.0);
    f.meridian = er;
  }
  return f;
}

ReceptacleFrame Receptacle::FrameAtDiagram(double radius,
                                           double azimuth) const {
  return FrameAt(radius * rim_arc_length_, azimuth);
}

std::vector<Eigen::Vector2d> Receptacle::DiagramProfile() const {
  std::vector<Eigen::Vector2d> out;
  for (size_t i = 0; i < profile_.size() && arc_[i] <= rim_arc_length_; ++i) {
    out.push_back(profile_[i]);
  }
  if (out.size() < 2) out.push_back(ProfileAt(rim_arc_length_));
  return out;
}

TriangleMesh Receptacle::Mesh(int segments, int extra_rings) const {
  PLANTKIT_CHECK(segments >= 3 && segments <= 10000)
      << "segments = " << segments;
  PLANTKIT_CHECK(extra_rings >= 0 && extra_rings <= 100)
      << "extra_rings = " << extra_rings;
  // Ring arc lengths: every profile point plus extra rings between.
  std::vector<double> rings;
  for (size_t i = 0; i + 1 < profile_.size(); ++i) {
    for (int k = 0; k <= extra_rings; ++k) {
      rings.push_back(arc_[i] +
                      (arc_[i + 1] - arc_[i]) * k / (extra_rings + 1));
    }
  }
  rings.push_back(arc_length_);
  const int rows = static_cast<int>(rings.size());
  const int cols = segments + 1;
  internal::Grid grid(rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      const double az = 2.0 * M_PI * j / segments;
      const ReceptacleFrame f = FrameAt(rings[i], az);
      grid.at(i, j) = f.point;
      grid.uv(i, j) = Eigen::Vector2d(static_cast<double>(j) / segments,
                                      1.0 - rings[i] / arc_length_);
    }
  }
  // Rows run from the apex outward and down; columns counter-clockwise: the
  // outward side is on the left of (row, column) order, so flip the winding.
  TriangleMesh mesh =
      internal::GridToMesh(grid, /*flip=*/false, /*weld_columns=*/true);
  return mesh;
}

}  // namespace flower
}  // namespace plantkit
