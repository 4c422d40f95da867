#ifndef PLANTKIT_MODELING_BSPLINE_CURVE_H_
#define PLANTKIT_MODELING_BSPLINE_CURVE_H_

#include <Eigen/Core>
#include <vector>

namespace plantkit {

/// A clamped B-spline curve in 3D that INTERPOLATES a sequence of points (the
/// skeleton nodes of one axis), by global interpolation with chord-length
/// parameterization and knots by averaging (Piegl & Tiller, The NURBS Book,
/// section 9.2.1, eq. 9.5 and 9.8). The parameter runs over [0, 1]; point k is
/// reached at parameter(k).
///
/// Degree 3 (cubic, C2) is the "bend" posture of the seed paper; degree 1 is
/// the polyline ("straight" posture). With fewer than degree + 1 points the
/// degree drops to points - 1 (3 points give a quadratic, 2 points a line).
class BSplineCurve {
 public:
  BSplineCurve() = default;

  /// Fits the curve through `points` (at least 2, consecutive points distinct:
  /// callers drop zero-length internodes first). `degree` is 1, 2 or 3.
  /// Reuses the storage of a previous fit (no allocation once warm). Throws
  /// std::invalid_argument on fewer than 2 points, a bad degree or coincident
  /// consecutive points.
  void Interpolate(const std::vector<Eigen::Vector3d>& points, int degree = 3);

  /// Convenience constructor: `BSplineCurve c = BSplineCurve::Through(p);`.
  static BSplineCurve Through(const std::vector<Eigen::Vector3d>& points,
                              int degree = 3);

  bool empty() const { return control_points_.empty(); }
  int degree() const { return degree_; }
  int num_points() const { return static_cast<int>(parameters_.size()); }
  /// Parameter in [0, 1] at which the curve passes through point k
  /// (normalized cumulative chord length).
  double parameter(int k) const { return parameters_[k]; }
  const std::vector<double>& parameters() const { return parameters_; }
  /// [m] control points of the B-spline (num_points() of them).
  const std::vector<Eigen::Vector3d>& control_points() const {
    return control_points_;
  }
  /// Knot vector, clamped (degree + 1 zeros and ones at the ends).
  const std::vector<double>& knots() const { return knots_; }
  /// [m] total chord length of the interpolated polygon.
  double chord_length() const { return chord_length_; }

  /// [m] point at parameter u (clamped to [0, 1]).
  Eigen::Vector3d Evaluate(double u) const;
  /// Point and first derivative dC/du [m per unit parameter] at u. Either
  /// output may be nullptr.
  void Evaluate(double u,
                Eigen::Vector3d* point,
                Eigen::Vector3d* derivative) const;
  /// Unit tangent at u (direction of dC/du); for a degenerate derivative the
  /// chord direction of the surrounding span.
  Eigen::Vector3d Tangent(double u) const;

 private:
  int FindSpan(double u) const;

  int degree_ = 3;
  std::vector<double> parameters_;
  std::vector<double> knots_;
  std::vector<Eigen::Vector3d> control_points_;
  double chord_length_ = 0.0;
  // Scratch for the banded solve, kept to avoid reallocations between fits.
  std::vector<double> band_;
  std::vector<Eigen::Vector3d> rhs_;
};

}  // namespace plantkit

#endif  // PLANTKIT_MODELING_BSPLINE_CURVE_H_
