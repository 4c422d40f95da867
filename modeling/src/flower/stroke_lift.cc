#include "plantkit/modeling/flower/stroke_lift.h"

#include <algorithm>
#include <cmath>

#include "plantkit/data_formats/check.h"

namespace plantkit {
namespace flower {
namespace {

// Second derivatives (moments) of the natural cubic spline through (t, v).
std::vector<double> NaturalSplineMoments(const std::vector<double>& t,
                                         const std::vector<double>& v) {
  const size_t n = t.size();
  std::vector<double> m(n, 0.0);
  if (n < 3) return m;
  std::vector<double> c(n, 0.0), d(n, 0.0);
  for (size_t i = 1; i + 1 < n; ++i) {
    const double h0 = t[i] - t[i - 1], h1 = t[i + 1] - t[i];
    const double a = h0, b = 2.0 * (h0 + h1), cc = h1;
    const double r = 6.0 * ((v[i + 1] - v[i]) / h1 - (v[i] - v[i - 1]) / h0);
    const double denom = b - a * c[i - 1];
    c[i] = cc / denom;
    d[i] = (r - a * d[i - 1]) / denom;
  }
  for (size_t i = n - 2; i >= 1; --i) {
    m[i] = d[i] - c[i] * m[i + 1];
    if (i == 1) break;
  }
  return m;
}

double EvaluateSpline(const std::vector<double>& t,
                      const std::vector<double>& v,
                      const std::vector<double>& m,
                      size_t i,
                      double x) {
  const double h = t[i + 1] - t[i];
  if (h <= 0.0) return v[i];
  const double a = (t[i + 1] - x) / h, b = (x - t[i]) / h;
  return a * v[i] + b * v[i + 1] +
         ((a * a * a - a) * m[i] + (b * b * b - b) * m[i + 1]) * h * h / 6.0;
}

}  // namespace

LiftedStroke LiftStroke(const std::vector<Eigen::Vector2d>& stroke,
                        const StrokeLiftOptions& options) {
  PLANTKIT_CHECK(stroke.size() >= 2)
      << "a stroke needs 2 points, got " << stroke.size();
  PLANTKIT_CHECK(options.samples == 0 ||
                 (options.samples >= 8 && options.samples <= 100000))
      << "samples = " << options.samples;
  PLANTKIT_CHECK(options.smoothing_passes >= 0 &&
                 options.smoothing_passes <= 1000)
      << "smoothing_passes = " << options.smoothing_passes;
  PLANTKIT_CHECK(options.flip_fraction > 0.0 && options.flip_fraction <= 1.0)
      << "flip_fraction = " << options.flip_fraction;
  for (const Eigen::Vector2d& p : stroke) {
    PLANTKIT_CHECK(p.allFinite()) << "non-finite stroke point";
  }
  LiftedStroke out;
  // Parameter: y when strictly monotone, else arc length.
  bool increasing = true, decreasing = true;
  for (size_t i = 1; i < stroke.size(); ++i) {
    increasing &= stroke[i].y() > stroke[i - 1].y();
    decreasing &= stroke[i].y() < stroke[i - 1].y();
  }
  out.parameterized_by_height = increasing || decreasing;
  const size_t n_in = stroke.size();
  std::vector<double> t(n_in, 0.0);
  for (size_t i = 1; i < n_in; ++i) {
    t[i] = out.parameterized_by_height
               ? std::abs(stroke[i].y() - stroke[0].y())
               : t[i - 1] + (stroke[i] - stroke[i - 1]).norm();
  }
  const double total = t.back();
  PLANTKIT_CHECK(total > 0.0) << "the stroke has zero length";
  const int n = options.samples > 0
                    ? options.samples
                    : static_cast<int>(std::min<size_t>(
                          100000, std::max<size_t>(32, 4 * n_in)));
  const double h = total / (n - 1);
  // Natural cubic splines x(t), y(t) through the stroke: C2, so second
  // differences of the resampled stroke have no spikes at the input points.
  std::vector<double> xin(n_in), yin(n_in);
  for (size_t i = 0; i < n_in; ++i)
    xin[i] = stroke[i].x(), yin[i] = stroke[i].y();
  const std::vector<double> mx = NaturalSplineMoments(t, xin);
  const std::vector<double> my = NaturalSplineMoments(t, yin);
  std::vector<double> x(n), y(n);
  size_t seg = 0;
  for (int i = 0; i < n; ++i) {
    const double ti = std::min(total, h * i);
    while (seg + 2 < n_in && t[seg + 1] < ti) ++seg;
    x[i] = EvaluateSpline(t, xin, mx, seg, ti);
    y[i] = out.parameterized_by_height
               ? stroke[0].y() + (stroke.back().y() > stroke[0].y() ? ti : -ti)
               : EvaluateSpline(t, yin, my, seg, ti);
  }
  std::vector<double> xs = x;
  for (int pass = 0; pass < options.smoothing_passes; ++pass) {
    std::vector<double> next = xs;
    for (int i = 1; i + 1 < n; ++i)
      next[i] = 0.25 * (xs[i - 1] + 2.0 * xs[i] + xs[i + 1]);
    xs.swap(next);
  }
  // x'' by central differences; the ends copy their neighbours.
  std::vector<double> xdd(n, 0.0);
  for (int i = 1; i + 1 < n; ++i)
    xdd[i] = (xs[i + 1] - 2.0 * xs[i] + xs[i - 1]) / (h * h);
  if (n >= 3) {
    xdd[0] = xdd[1];
    xdd[n - 1] = xdd[n - 2];
  }
  double c = 0.0;
  for (double v : xdd) c = std::max(c, std::abs(v));
  out.curvature = c;
  std::vector<double> zdd(n, 0.0);
  double sign = 1.0;
  for (int i = 0; i < n; ++i) {
    const double a = std::abs(xdd[i]);
    zdd[i] = sign * std::sqrt(std::max(0.0, c * c - a * a));
    // Flip after a peak of |x''| (z'' passes through zero there).
    if (i > 0 && i + 1 < n && c > 0.0 && a >= options.flip_fraction * c &&
        a >= std::abs(xdd[i - 1]) && a > std::abs(xdd[i + 1])) {
      sign = -sign;
    }
  }
  // Integrate twice (exact for piecewise-linear z''), first with z'(0) = 0,
  // then add the slope that brings the last z back to 0.
  std::vector<double> z(n, 0.0);
  double zd = 0.0;
  for (int i = 0; i + 1 < n; ++i) {
    z[i + 1] = z[i] + h * zd + h * h * (2.0 * zdd[i] + zdd[i + 1]) / 6.0;
    zd += 0.5 * h * (zdd[i] + zdd[i + 1]);
  }
  const double slope = -z[n - 1] / total;
  out.points.resize(n);
  for (int i = 0; i < n; ++i) {
    out.points[i] = Eigen::Vector3d(x[i], z[i] + slope * h * i, y[i]);
  }
  return out;
}

}  // namespace flower
}  // namespace plantkit
