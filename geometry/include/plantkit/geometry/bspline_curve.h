#ifndef PLANTKIT_GEOMETRY_BSPLINE_CURVE_H_
#define PLANTKIT_GEOMETRY_BSPLINE_CURVE_H_

#include <Eigen/Core>
#include <vector>

namespace plantkit {

/// A clamped B-spline curve in Dim dimensions (2: sketch strokes, 3: skeleton
/// axes) fitted to a sequence of points, with chord-length parameterization
/// (Piegl & Tiller, The NURBS Book, 2nd ed.). The parameter runs over [0, 1];
/// data point k has parameter(k).
///
/// Interpolate passes through every point (global interpolation, knots by
/// averaging, section 9.2.1, eq. 9.5 and 9.8). Approximate fits fewer control
/// points in the least-squares sense with the end points kept exactly
/// (section 9.4.1, knots by eq. 9.68-9.69): smooths noisy strokes or scans.
///
/// Degree 3 (cubic, C2) is the "bend" posture of the seed paper; degree 1 is
/// the polyline ("straight" posture). With fewer than degree + 1 points (or
/// control points) the degree drops to that count - 1.
template <int Dim>
class BSplineCurveN {
 public:
  using Point = Eigen::Matrix<double, Dim, 1>;

  BSplineCurveN() = default;
  /// A curve given by its degree (1..3), clamped knot vector (non-decreasing,
  /// degree + 1 zeros and ones at the ends, control_points.size() + degree + 1
  /// knots) and control points; no data points. Throws std::invalid_argument
  /// otherwise.
  BSplineCurveN(int degree,
                std::vector<double> knots,
                std::vector<Point> control_points);

  /// Fits the curve through `points` (at least 2, consecutive points distinct:
  /// callers drop zero-length internodes first). `degree` is 1, 2 or 3.
  /// Reuses the storage of a previous fit (no allocation once warm). Throws
  /// std::invalid_argument on fewer than 2 points, a bad degree or coincident
  /// consecutive points.
  void Interpolate(const std::vector<Point>& points, int degree = 3);

  /// Least-squares fit with `num_control_points` control points (>= 2, at
  /// most the number of points; equal to it gives Interpolate's curve up to
  /// rounding), first and last control points on the first and last data
  /// point. Same preconditions as Interpolate.
  void Approximate(const std::vector<Point>& points,
                   int num_control_points,
                   int degree = 3);

  /// Convenience constructors: `BSplineCurve c = BSplineCurve::Through(p);`.
  static BSplineCurveN Through(const std::vector<Point>& points,
                               int degree = 3);
  static BSplineCurveN Fit(const std::vector<Point>& points,
                           int num_control_points,
                           int degree = 3);

  bool empty() const { return control_points_.empty(); }
  int degree() const { return degree_; }
  /// Number of data points of the last fit.
  int num_points() const { return static_cast<int>(parameters_.size()); }
  /// Parameter in [0, 1] of data point k (normalized cumulative chord
  /// length).
  double parameter(int k) const { return parameters_[k]; }
  const std::vector<double>& parameters() const { return parameters_; }
  /// [m] control points (num_points() of them after Interpolate).
  const std::vector<Point>& control_points() const { return control_points_; }
  /// Knot vector, clamped (degree + 1 zeros and ones at the ends).
  const std::vector<double>& knots() const { return knots_; }
  /// [m] total chord length of the data polygon.
  double chord_length() const { return chord_length_; }

  /// [m] point at parameter u (clamped to [0, 1]).
  Point Evaluate(double u) const;
  /// Point and first derivative dC/du [m per unit parameter] at u. Either
  /// output may be nullptr.
  void Evaluate(double u, Point* point, Point* derivative) const;
  /// Evaluate(u[i], &points[i], &derivatives[i]) for `count` non-decreasing
  /// parameters, with the same results: the knot span is walked forward
  /// instead of searched for each (sampling a whole axis at once).
  /// `derivatives` may be null.
  void EvaluateSorted(const double* u,
                      int count,
                      Point* points,
                      Point* derivatives) const;
  /// Unit tangent at u (direction of dC/du); for a degenerate derivative the
  /// chord direction of the surrounding span.
  Point Tangent(double u) const;

 private:
  int FindSpan(double u) const;
  void ChordParameters(const std::vector<Point>& points);

  int degree_ = 3;
  std::vector<double> parameters_;
  std::vector<double> knots_;
  std::vector<Point> control_points_;
  double chord_length_ = 0.0;
  // Scratch for the banded solve, kept to avoid reallocations between fits.
  std::vector<double> band_;
  std::vector<Point> rhs_;
};

/// Skeleton axes, leaf midribs, 3D strokes.
using BSplineCurve = BSplineCurveN<3>;
using BSplineCurve3d = BSplineCurveN<3>;
/// Sketch strokes and outlines in the drawing plane.
using BSplineCurve2d = BSplineCurveN<2>;

extern template class BSplineCurveN<2>;
extern template class BSplineCurveN<3>;

}  // namespace plantkit

#endif  // PLANTKIT_GEOMETRY_BSPLINE_CURVE_H_
