#include "plantkit/modeling/flower/organ_filling.h"

#include <cmath>

#include "plantkit/data_formats/check.h"

namespace plantkit {
namespace flower {
namespace {

// Area of the band of one segment from its start to the fraction t of its
// length: 2 pi (x0 t + m t^2 / 2) L, with x = x0 + m t.
double SegmentArea(double x0, double x1, double length, double t) {
  return 2.0 * M_PI * length * (x0 * t + 0.5 * (x1 - x0) * t * t);
}

void CheckProfile(const std::vector<Eigen::Vector2d>& profile) {
  PLANTKIT_CHECK(profile.size() >= 2)
      << "a profile needs at least 2 points, got " << profile.size();
  for (size_t i = 0; i < profile.size(); ++i) {
    PLANTKIT_CHECK(std::isfinite(profile[i].x()) &&
                   std::isfinite(profile[i].y()) && profile[i].x() >= 0.0)
        << "profile point " << i << " must be finite with x >= 0";
  }
}

}  // namespace

double SurfaceOfRevolutionArea(const std::vector<Eigen::Vector2d>& profile,
                               double a,
                               double b) {
  CheckProfile(profile);
  double area = 0.0;
  double s = 0.0;
  for (size_t i = 0; i + 1 < profile.size(); ++i) {
    const double length = (profile[i + 1] - profile[i]).norm();
    const double s0 = s, s1 = s + length;
    s = s1;
    if (length <= 0.0 || s1 <= a || s0 >= b) continue;
    const double x0 = profile[i].x(), x1 = profile[i + 1].x();
    const double ta = std::max(0.0, (a - s0) / length);
    const double tb = std::min(1.0, (b - s0) / length);
    area += SegmentArea(x0, x1, length, tb) - SegmentArea(x0, x1, length, ta);
  }
  return area;
}

std::vector<FilledOrgan> FillSurfaceOfRevolution(
    const std::vector<Eigen::Vector2d>& profile,
    double s_begin,
    double s_end,
    const std::function<double(double arc_length)>& organ_radius,
    const OrganFillingOptions& options) {
  CheckProfile(profile);
  PLANTKIT_CHECK(s_begin >= 0.0 && s_end > s_begin)
      << "band [" << s_begin << ", " << s_end << "] is empty";
  PLANTKIT_CHECK(static_cast<bool>(organ_radius)) << "no organ radius";
  std::vector<FilledOrgan> organs;
  const double divergence = options.divergence_deg * M_PI / 180.0;
  const double start = options.start_angle_deg * M_PI / 180.0;
  // Walk the segments once, carrying the area still to sweep before the next
  // organ (the carried remainder of Algorithm 5).
  size_t seg = 0;
  double seg_start = 0.0;  // arc length at the start of `seg`
  double s = s_begin;
  // Advance to the segment holding s_begin.
  while (seg + 1 < profile.size()) {
    const double length = (profile[seg + 1] - profile[seg]).norm();
    if (seg_start + length > s_begin || seg + 2 == profile.size()) break;
    seg_start += length;
    ++seg;
  }
  const int cap = options.max_organs > 0
                      ? std::min(options.max_organs, options.limit)
                      : options.limit;
  while (static_cast<int>(organs.size()) < cap) {
    const double rho = organ_radius(s);
    PLANTKIT_CHECK(std::isfinite(rho) && rho > 0.0)
        << "organ radius at s = " << s << " is " << rho;
    double need = M_PI * rho * rho;
    // Sweep area until `need` is consumed.
    bool reached_end = false;
    while (true) {
      if (seg + 1 >= profile.size()) {
        reached_end = true;
        break;
      }
      const Eigen::Vector2d& p0 = profile[seg];
      const Eigen::Vector2d& p1 = profile[seg + 1];
      const double length = (p1 - p0).norm();
      if (length <= 0.0) {
        ++seg;
        continue;
      }
      const double t0 = (s - seg_start) / length;
      const double x0 = p0.x(), x1 = p1.x();
      const double a0 = SegmentArea(x0, x1, length, t0);
      const double rest = SegmentArea(x0, x1, length, 1.0) - a0;
      if (rest >= need) {
        // Solve pi L (m t^2 + 2 x0 t) = a0 + need for t in [t0, 1].
        const double target = (a0 + need) / (M_PI * length);
        const double m = x1 - x0;
        double t;
        if (std::abs(m) < 1e-14 * std::max(1.0, std::abs(x0))) {
          t = target / (2.0 * x0);
        } else {
          const double disc = std::max(0.0, x0 * x0 + m * target);
          // Numerically stable root of m t^2 + 2 x0 t - target = 0.
          t = target / (x0 + std::sqrt(disc));
        }
        t = std::min(1.0, std::max(t0, t));
        s = seg_start + t * length;
        break;
      }
      need -= rest;
      seg_start += length;
      s = seg_start;
      ++seg;
    }
    if (reached_end || s > s_end) break;
    FilledOrgan organ;
    organ.arc_length = s;
    const Eigen::Vector2d& p0 = profile[seg];
    const Eigen::Vector2d& p1 = profile[seg + 1];
    const double length = (p1 - p0).norm();
    const double t = length > 0.0 ? (s - seg_start) / length : 0.0;
    const Eigen::Vector2d p = p0 + t * (p1 - p0);
    organ.radius = p.x();
    organ.height = p.y();
    organ.angle = start + divergence * static_cast<double>(organs.size());
    organ.organ_radius = rho;
    organs.push_back(organ);
  }
  return organs;
}

}  // namespace flower
}  // namespace plantkit
