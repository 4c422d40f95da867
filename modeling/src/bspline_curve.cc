#include "plantkit/modeling/bspline_curve.h"

#include <algorithm>
#include <cmath>

#include "plantkit/data_formats/check.h"

namespace plantkit {
namespace {

constexpr int kMaxDegree = 3;

// Non-zero basis functions N_{span-p..span, p}(u) and their first derivatives
// (The NURBS Book, A2.2 and A2.3 truncated to the first derivative).
void BasisFunctions(const std::vector<double>& knots,
                    int span,
                    double u,
                    int p,
                    double* n,
                    double* dn) {
  double left[kMaxDegree + 1];
  double right[kMaxDegree + 1];
  // ndu[j][r]: basis values in the upper triangle, knot differences below.
  double ndu[kMaxDegree + 1][kMaxDegree + 1];
  ndu[0][0] = 1.0;
  for (int j = 1; j <= p; ++j) {
    left[j] = u - knots[span + 1 - j];
    right[j] = knots[span + j] - u;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      ndu[j][r] = right[r + 1] + left[j - r];
      const double temp = ndu[r][j - 1] / ndu[j][r];
      ndu[r][j] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    ndu[j][j] = saved;
  }
  for (int j = 0; j <= p; ++j) n[j] = ndu[j][p];
  if (dn == nullptr) return;
  if (p == 0) {
    dn[0] = 0.0;
    return;
  }
  // First derivative: N'_{i,p} = p (N_{i,p-1}/(u_{i+p}-u_i) -
  // N_{i+1,p-1}/(u_{i+p+1}-u_{i+1})).
  for (int r = 0; r <= p; ++r) {
    double d = 0.0;
    if (r >= 1) d += ndu[r - 1][p - 1] / ndu[p][r - 1];
    if (r <= p - 1) d -= ndu[r][p - 1] / ndu[p][r];
    dn[r] = d * p;
  }
}

}  // namespace

BSplineCurve BSplineCurve::Through(const std::vector<Eigen::Vector3d>& points,
                                   int degree) {
  BSplineCurve curve;
  curve.Interpolate(points, degree);
  return curve;
}

void BSplineCurve::Interpolate(const std::vector<Eigen::Vector3d>& points,
                               int degree) {
  const int count = static_cast<int>(points.size());
  PLANTKIT_CHECK(count >= 2) << "need at least 2 points, got " << count;
  PLANTKIT_CHECK(degree >= 1 && degree <= kMaxDegree)
      << "degree must be 1, 2 or 3, got " << degree;
  const int p = std::min(degree, count - 1);
  const int n = count - 1;  // index of the last point, as in the NURBS Book
  degree_ = p;

  // Chord-length parameters.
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
    BasisFunctions(knots_, span, parameters_[k], p, basis, nullptr);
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
    Eigen::Vector3d v = rhs_[r];
    const int last_col = std::min(n, r + p);
    for (int cc = r + 1; cc <= last_col; ++cc)
      v -= at(r, cc) * control_points_[cc];
    control_points_[r] = v / at(r, r);
  }
}

int BSplineCurve::FindSpan(double u) const {
  const int n = static_cast<int>(control_points_.size()) - 1;
  if (u >= knots_[n + 1]) return n;
  if (u <= knots_[degree_]) return degree_;
  // Largest span s with knots[s] <= u < knots[s + 1].
  const auto it =
      std::upper_bound(knots_.begin() + degree_, knots_.begin() + n + 1, u);
  return static_cast<int>(it - knots_.begin()) - 1;
}

Eigen::Vector3d BSplineCurve::Evaluate(double u) const {
  Eigen::Vector3d point;
  Evaluate(u, &point, nullptr);
  return point;
}

void BSplineCurve::Evaluate(double u,
                            Eigen::Vector3d* point,
                            Eigen::Vector3d* derivative) const {
  PLANTKIT_CHECK(!control_points_.empty()) << "the curve has not been fitted";
  u = std::min(1.0, std::max(0.0, u));
  const int span = FindSpan(u);
  double n[kMaxDegree + 1];
  double dn[kMaxDegree + 1];
  BasisFunctions(knots_, span, u, degree_, n, derivative ? dn : nullptr);
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  Eigen::Vector3d d = Eigen::Vector3d::Zero();
  for (int j = 0; j <= degree_; ++j) {
    const Eigen::Vector3d& cp = control_points_[span - degree_ + j];
    c += n[j] * cp;
    if (derivative) d += dn[j] * cp;
  }
  if (point) *point = c;
  if (derivative) *derivative = d;
}

Eigen::Vector3d BSplineCurve::Tangent(double u) const {
  Eigen::Vector3d d;
  Evaluate(u, nullptr, &d);
  const double norm = d.norm();
  if (norm > 1e-12 * std::max(1.0, chord_length_)) return d / norm;
  // Degenerate derivative (should not happen for distinct points): fall back
  // on the chord of the control polygon around u.
  const int span = FindSpan(std::min(1.0, std::max(0.0, u)));
  const int a = std::max(0, span - degree_);
  const int b = std::min(static_cast<int>(control_points_.size()) - 1, span);
  Eigen::Vector3d chord = control_points_[b] - control_points_[a];
  if (chord.norm() == 0.0) chord = control_points_.back() - control_points_[0];
  return chord.normalized();
}

}  // namespace plantkit
