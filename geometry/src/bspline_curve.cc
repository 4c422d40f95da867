#include "plantkit/geometry/bspline_curve.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <utility>

#include "bspline_basis.h"
#include "plantkit/data_formats/check.h"

namespace plantkit {

using internal::kMaxDegree;

template <int Dim>
BSplineCurveN<Dim>::BSplineCurveN(int degree,
                                  std::vector<double> knots,
                                  std::vector<Point> control_points)
    : degree_(degree),
      knots_(std::move(knots)),
      control_points_(std::move(control_points)) {
  const int n = static_cast<int>(control_points_.size());
  PLANTKIT_CHECK(degree >= 1 && degree <= kMaxDegree)
      << "degree must be 1, 2 or 3, got " << degree;
  PLANTKIT_CHECK(n >= degree + 1)
      << n << " control points for degree " << degree;
  PLANTKIT_CHECK(static_cast<int>(knots_.size()) == n + degree + 1)
      << knots_.size() << " knots for " << n << " control points of degree "
      << degree << " (need " << n + degree + 1 << ")";
  for (int i = 0; i <= degree; ++i) {
    PLANTKIT_CHECK(knots_[i] == 0.0 && knots_[n + i] == 1.0)
        << "the knot vector must be clamped on [0, 1]";
  }
  for (size_t i = 1; i < knots_.size(); ++i) {
    PLANTKIT_CHECK(knots_[i] >= knots_[i - 1]) << "knots must not decrease";
  }
  chord_length_ = 0.0;
  for (int i = 1; i < n; ++i)
    chord_length_ += (control_points_[i] - control_points_[i - 1]).norm();
}

template <int Dim>
BSplineCurveN<Dim> BSplineCurveN<Dim>::Through(const std::vector<Point>& points,
                                               int degree) {
  BSplineCurveN curve;
  curve.Interpolate(points, degree);
  return curve;
}

template <int Dim>
BSplineCurveN<Dim> BSplineCurveN<Dim>::Fit(const std::vector<Point>& points,
                                           int num_control_points,
                                           int degree) {
  BSplineCurveN curve;
  curve.Approximate(points, num_control_points, degree);
  return curve;
}

template <int Dim>
void BSplineCurveN<Dim>::ChordParameters(const std::vector<Point>& points) {
  const int count = static_cast<int>(points.size());
  const int n = count - 1;
  parameters_.resize(count);
  parameters_[0] = 0.0;
  double total = 0.0;
  for (int k = 1; k < count; ++k) {
    const double d = (points[k] - points[k - 1]).norm();
    PLANTKIT_CHECK(d > 0.0) << "points " << k - 1 << " and " << k
                            << " coincide; drop zero-length internodes";
    total += d;
    parameters_[k] = total;
  }
  PLANTKIT_CHECK(std::isfinite(total)) << "non-finite point coordinates";
  chord_length_ = total;
  for (int k = 1; k < n; ++k) parameters_[k] /= total;
  parameters_[n] = 1.0;
}

template <int Dim>
void BSplineCurveN<Dim>::Interpolate(const std::vector<Point>& points,
                                     int degree) {
  const int count = static_cast<int>(points.size());
  PLANTKIT_CHECK(count >= 2) << "need at least 2 points, got " << count;
  PLANTKIT_CHECK(degree >= 1 && degree <= kMaxDegree)
      << "degree must be 1, 2 or 3, got " << degree;
  const int p = std::min(degree, count - 1);
  const int n = count - 1;  // index of the last point, as in the NURBS Book
  degree_ = p;
  ChordParameters(points);

  // Knots by averaging, clamped.
  knots_.assign(count + p + 1, 0.0);
  for (int j = 1; j <= n - p; ++j) {
    double sum = 0.0;
    for (int i = j; i <= j + p - 1; ++i) sum += parameters_[i];
    knots_[j + p] = sum / p;
  }
  for (int i = count; i < count + p + 1; ++i) knots_[i] = 1.0;

  control_points_.resize(count);
  if (p == 1) {
    // Linear interpolation: the control polygon is the polyline itself.
    std::copy(points.begin(), points.end(), control_points_.begin());
    return;
  }

  // Banded collocation system A P = Q with semi-bandwidth p. The matrix is
  // totally positive (Schoenberg-Whitney holds with averaged knots), so
  // Gaussian elimination without pivoting is stable (de Boor).
  const int width = 2 * p + 1;
  band_.assign(static_cast<size_t>(count) * width, 0.0);
  auto at = [&](int row, int col) -> double& {
    return band_[static_cast<size_t>(row) * width + (col - row + p)];
  };
  rhs_.assign(points.begin(), points.end());
  double basis[kMaxDegree + 1];
  for (int k = 0; k < count; ++k) {
    const int span = FindSpan(parameters_[k]);
    internal::BasisFunctions(knots_, span, parameters_[k], p, basis, nullptr);
    for (int j = 0; j <= p; ++j) {
      const int col = span - p + j;
      if (basis[j] == 0.0) continue;
      PLANTKIT_CHECK(std::abs(col - k) <= p)
          << "internal: collocation entry outside the band";
      at(k, col) = basis[j];
    }
  }
  for (int c = 0; c < count; ++c) {
    const double pivot = at(c, c);
    PLANTKIT_CHECK(pivot != 0.0) << "internal: singular collocation matrix";
    const int last_row = std::min(n, c + p);
    const int last_col = std::min(n, c + p);
    for (int r = c + 1; r <= last_row; ++r) {
      const double factor = at(r, c) / pivot;
      if (factor == 0.0) continue;
      for (int cc = c; cc <= last_col; ++cc) at(r, cc) -= factor * at(c, cc);
      rhs_[r] -= factor * rhs_[c];
    }
  }
  for (int r = n; r >= 0; --r) {
    Point v = rhs_[r];
    const int last_col = std::min(n, r + p);
    for (int cc = r + 1; cc <= last_col; ++cc)
      v -= at(r, cc) * control_points_[cc];
    control_points_[r] = v / at(r, r);
  }
}

template <int Dim>
void BSplineCurveN<Dim>::Approximate(const std::vector<Point>& points,
                                     int num_control_points,
                                     int degree) {
  const int count = static_cast<int>(points.size());
  PLANTKIT_CHECK(count >= 2) << "need at least 2 points, got " << count;
  PLANTKIT_CHECK(degree >= 1 && degree <= kMaxDegree)
      << "degree must be 1, 2 or 3, got " << degree;
  PLANTKIT_CHECK(num_control_points >= 2 && num_control_points <= count)
      << "num_control_points = " << num_control_points << " (must be in [2, "
      << count << "])";
  if (num_control_points == count) {
    Interpolate(points, degree);
    return;
  }
  const int m = count - 1;               // last data point
  const int n = num_control_points - 1;  // last control point
  const int p = std::min(degree, n);
  degree_ = p;
  ChordParameters(points);

  // Knots (eq. 9.68-9.69): every knot span holds data parameters, so the
  // normal equations are positive definite (Schoenberg-Whitney).
  knots_.assign(n + p + 2, 0.0);
  const double d = static_cast<double>(m + 1) / (n - p + 1);
  for (int j = 1; j <= n - p; ++j) {
    const int i = static_cast<int>(j * d);
    const double alpha = j * d - i;
    knots_[p + j] = (1.0 - alpha) * parameters_[i - 1] + alpha * parameters_[i];
  }
  for (int i = n + 1; i < n + p + 2; ++i) knots_[i] = 1.0;

  control_points_.assign(n + 1, Point::Zero());
  control_points_[0] = points[0];
  control_points_[n] = points[m];
  if (n == 1) return;  // the chord

  // Normal equations (N^T N) P = N^T R over the interior control points
  // 1..n-1, R_k = Q_k - N_0(u_k) Q_0 - N_n(u_k) Q_m.
  const int unknowns = n - 1;
  Eigen::MatrixXd ntn = Eigen::MatrixXd::Zero(unknowns, unknowns);
  Eigen::MatrixXd ntr = Eigen::MatrixXd::Zero(unknowns, Dim);
  double basis[kMaxDegree + 1];
  for (int k = 1; k < m; ++k) {
    const double u = parameters_[k];
    const int span = internal::FindKnotSpan(knots_, n, p, u);
    internal::BasisFunctions(knots_, span, u, p, basis, nullptr);
    Point r = points[k];
    for (int j = 0; j <= p; ++j) {
      const int i = span - p + j;
      if (i == 0) r -= basis[j] * points[0];
      if (i == n) r -= basis[j] * points[m];
    }
    for (int a = 0; a <= p; ++a) {
      const int ia = span - p + a;
      if (ia < 1 || ia > n - 1) continue;
      ntr.row(ia - 1) += basis[a] * r.transpose();
      for (int b = 0; b <= p; ++b) {
        const int ib = span - p + b;
        if (ib < 1 || ib > n - 1) continue;
        ntn(ia - 1, ib - 1) += basis[a] * basis[b];
      }
    }
  }
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(ntn);
  PLANTKIT_CHECK(ldlt.info() == Eigen::Success && ldlt.isPositive())
      << "internal: singular approximation system";
  const Eigen::MatrixXd interior = ldlt.solve(ntr);
  for (int i = 1; i < n; ++i)
    control_points_[i] = interior.row(i - 1).transpose();
}

template <int Dim>
int BSplineCurveN<Dim>::FindSpan(double u) const {
  return internal::FindKnotSpan(
      knots_, static_cast<int>(control_points_.size()) - 1, degree_, u);
}

template <int Dim>
typename BSplineCurveN<Dim>::Point BSplineCurveN<Dim>::Evaluate(
    double u) const {
  Point point;
  Evaluate(u, &point, nullptr);
  return point;
}

namespace {

// The point (and, when asked, the derivative) at u, which lies in knot span
// `span`: the p + 1 non-zero basis functions times their control points.
template <typename Points, typename Point>
void EvaluateInSpan(const std::vector<double>& knots,
                    const Points& control_points,
                    int degree,
                    int span,
                    double u,
                    Point* point,
                    Point* derivative) {
  double n[kMaxDegree + 1];
  double dn[kMaxDegree + 1];
  internal::BasisFunctions(knots, span, u, degree, n,
                           derivative ? dn : nullptr);
  Point c = Point::Zero();
  Point d = Point::Zero();
  for (int j = 0; j <= degree; ++j) {
    const Point& cp = control_points[span - degree + j];
    c += n[j] * cp;
    if (derivative) d += dn[j] * cp;
  }
  *point = c;
  if (derivative) *derivative = d;
}

}  // namespace

template <int Dim>
void BSplineCurveN<Dim>::EvaluateSorted(const double* u,
                                        int count,
                                        Point* points,
                                        Point* derivatives) const {
  PLANTKIT_CHECK(!control_points_.empty()) << "the curve has not been fitted";
  const int last = static_cast<int>(control_points_.size()) - 1;
  const int p = degree_;
  int span = p;
  double previous = 0.0;
  for (int i = 0; i < count; ++i) {
    const double ui = std::min(1.0, std::max(0.0, u[i]));
    PLANTKIT_CHECK(i == 0 || ui >= previous)
        << "EvaluateSorted: parameter " << i << " decreases";
    previous = ui;
    // The span FindKnotSpan gives: the largest s in [p, last] with
    // knots[s] <= u (p at or below the first knot, last at the end).
    if (ui <= knots_[p]) {
      span = p;
    } else if (ui >= knots_[last + 1]) {
      span = last;
    } else {
      while (span < last && ui >= knots_[span + 1]) ++span;
    }
    EvaluateInSpan(knots_, control_points_, p, span, ui, &points[i],
                   derivatives ? &derivatives[i] : nullptr);
  }
}

template <int Dim>
void BSplineCurveN<Dim>::Evaluate(double u,
                                  Point* point,
                                  Point* derivative) const {
  PLANTKIT_CHECK(!control_points_.empty()) << "the curve has not been fitted";
  u = std::min(1.0, std::max(0.0, u));
  Point c;
  EvaluateInSpan(knots_, control_points_, degree_, FindSpan(u), u, &c,
                 derivative);
  if (point) *point = c;
}

template <int Dim>
typename BSplineCurveN<Dim>::Point BSplineCurveN<Dim>::Tangent(double u) const {
  Point d;
  Evaluate(u, nullptr, &d);
  const double norm = d.norm();
  if (norm > 1e-12 * std::max(1.0, chord_length_)) return d / norm;
  // Degenerate derivative (should not happen for distinct points): fall back
  // on the chord of the control polygon around u.
  const int span = FindSpan(std::min(1.0, std::max(0.0, u)));
  const int a = std::max(0, span - degree_);
  const int b = std::min(static_cast<int>(control_points_.size()) - 1, span);
  Point chord = control_points_[b] - control_points_[a];
  if (chord.norm() == 0.0) chord = control_points_.back() - control_points_[0];
  return chord.normalized();
}

template class BSplineCurveN<2>;
template class BSplineCurveN<3>;

}  // namespace plantkit
