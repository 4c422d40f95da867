#ifndef PLANTKIT_GEOMETRY_SRC_BSPLINE_BASIS_H_
#define PLANTKIT_GEOMETRY_SRC_BSPLINE_BASIS_H_

// B-spline basis evaluation shared by the curves and surfaces (internal).

#include <algorithm>
#include <vector>

namespace plantkit {
namespace internal {

constexpr int kMaxDegree = 3;

// Non-zero basis functions N_{span-p..span, p}(u) and their first derivatives
// (The NURBS Book, A2.2 and A2.3 truncated to the first derivative).
inline void BasisFunctions(const std::vector<double>& knots,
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

// Largest span s in [p, n] with knots[s] <= u < knots[s + 1]; n is the index of
// the last control point, u clamped to the knot range.
inline int FindKnotSpan(const std::vector<double>& knots,
                        int n,
                        int p,
                        double u) {
  if (u >= knots[n + 1]) return n;
  if (u <= knots[p]) return p;
  const auto it = std::upper_bound(knots.begin() + p, knots.begin() + n + 1, u);
  return static_cast<int>(it - knots.begin()) - 1;
}

}  // namespace internal
}  // namespace plantkit

#endif  // PLANTKIT_GEOMETRY_SRC_BSPLINE_BASIS_H_
