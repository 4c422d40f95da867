#ifndef PLANTKIT_MODELING_FLOWER_RECEPTACLE_H_
#define PLANTKIT_MODELING_FLOWER_RECEPTACLE_H_

// The floral receptacle: a surface of revolution about +Z of a profile
// polyline (Ijiri et al. 2005, sections 4.1 and 5.1). The profile runs from
// the apex (on the axis, x = 0) to the pedicel; x is the distance from the
// axis, y the height [m]. The part from the apex to the rim (the point of
// largest x) carries the floral diagram: diagram radius r in [0, 1] maps to
// the arc length s = r x rim_arc_length() from the apex, same azimuth. Below
// the rim the profile returns to the pedicel (the underside).
//
// A dome (apex highest) is a superior ovary's receptacle; a cup (apex lowest,
// rim above it) holds an inferior ovary below the insertion of the perianth.

#include <Eigen/Core>
#include <vector>

#include "plantkit/data_formats/triangle_mesh.h"
#include "plantkit/modeling/flower/floral_diagram.h"

namespace plantkit {
namespace flower {

/// A point of the receptacle surface with its frame.
struct ReceptacleFrame {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    ///< [m]
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< outward unit normal
  /// Unit tangent of the profile (meridian) at the point, away from the apex.
  Eigen::Vector3d meridian = Eigen::Vector3d::UnitX();
  /// Unit tangent of the parallel, counter-clockwise seen from above.
  Eigen::Vector3d parallel = Eigen::Vector3d::UnitY();
};

class Receptacle {
 public:
  /// `profile`: at least 2 points (x >= 0, y) [m] from the apex; a first
  /// point off the axis gets (0, its y) prepended (a flat top). Throws
  /// std::invalid_argument on non-finite values, a negative x or a profile
  /// whose rim is on the axis.
  explicit Receptacle(std::vector<Eigen::Vector2d> profile);

  /// Default profile for an ovary position, for a receptacle of rim radius
  /// `radius` and height `height` [m].
  static Receptacle Default(OvaryPosition ovary, double radius, double height);

  const std::vector<Eigen::Vector2d>& profile() const { return profile_; }
  /// [m] arc length from the apex to the rim.
  double rim_arc_length() const { return rim_arc_length_; }
  /// [m] arc length of the whole profile.
  double arc_length() const { return arc_length_; }
  /// Profile point (x, y) at arc length s (clamped).
  Eigen::Vector2d ProfileAt(double s) const;
  /// Frame at arc length s [m] and azimuth [rad].
  ReceptacleFrame FrameAt(double s, double azimuth) const;
  /// Frame of a diagram position: s = radius x rim_arc_length().
  ReceptacleFrame FrameAtDiagram(double radius, double azimuth) const;
  /// The profile from the apex to the rim (what the area filling runs on).
  std::vector<Eigen::Vector2d> DiagramProfile() const;

  /// Surface mesh: `segments` around (>= 3), one ring per profile point plus
  /// `extra_rings` per profile segment; a fan closes the apex, and the base
  /// when the profile ends off the axis. UV: u around, v along the profile.
  TriangleMesh Mesh(int segments, int extra_rings = 1) const;

 private:
  std::vector<Eigen::Vector2d> profile_;
  std::vector<double> arc_;  // cumulative arc length per profile point
  double arc_length_ = 0.0;
  double rim_arc_length_ = 0.0;
};

}  // namespace flower
}  // namespace plantkit

#endif  // PLANTKIT_MODELING_FLOWER_RECEPTACLE_H_
