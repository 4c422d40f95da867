#include "plantkit/modeling/flower/organ_shapes.h"

#include <algorithm>
#include <cmath>

#include "mesh_util.h"
#include "plantkit/data_formats/check.h"
#include "plantkit/modeling/flower/inflation.h"
#include "plantkit/modeling/flower/stroke_lift.h"

namespace plantkit {
namespace flower {
namespace {

constexpr int kControlAcross = 7;
constexpr int kControlAlong = 8;

bool Fail(std::string* error, const std::string& message) {
  if (error) *error = message;
  return false;
}

bool InRange(double v, double lo, double hi) {
  return std::isfinite(v) && v >= lo && v <= hi;
}

bool ValidStroke(const std::vector<Eigen::Vector2d>& s, size_t min_points) {
  if (s.empty()) return true;
  if (s.size() < min_points || s.size() > 10000) return false;
  for (const Eigen::Vector2d& p : s) {
    if (!p.allFinite() || p.cwiseAbs().maxCoeff() > 10.0) return false;
  }
  double length = 0.0;
  for (size_t i = 1; i < s.size(); ++i) length += (s[i] - s[i - 1]).norm();
  return length > 0.0;
}

// Point at arc-length fraction t of a polyline.
Eigen::Vector2d AtFraction(const std::vector<Eigen::Vector2d>& s, double t) {
  double total = 0.0;
  for (size_t i = 1; i < s.size(); ++i) total += (s[i] - s[i - 1]).norm();
  double target = std::min(1.0, std::max(0.0, t)) * total;
  for (size_t i = 1; i < s.size(); ++i) {
    const double len = (s[i] - s[i - 1]).norm();
    if (target <= len || i + 1 == s.size()) {
      const double a = len > 0.0 ? std::min(1.0, target / len) : 0.0;
      return s[i - 1] + a * (s[i] - s[i - 1]);
    }
    target -= len;
  }
  return s.back();
}

// Piecewise-linear interpolation of a stroke y(x) with increasing x (clamped).
double Interpolate(const std::vector<Eigen::Vector2d>& s, double x) {
  if (x <= s.front().x()) return s.front().y();
  for (size_t i = 1; i < s.size(); ++i) {
    if (x <= s[i].x()) {
      const double span = s[i].x() - s[i - 1].x();
      const double a = span > 0.0 ? (x - s[i - 1].x()) / span : 1.0;
      return s[i - 1].y() + a * (s[i].y() - s[i - 1].y());
    }
  }
  return s.back().y();
}

// Uniform clamped cubic knots for m control points.
std::vector<double> ClampedKnots(int m) {
  std::vector<double> k(m + 4);
  const int inner = m - 3;
  for (int i = 0; i < m + 4; ++i) {
    k[i] = std::min(1.0, std::max(0.0, static_cast<double>(i - 3) / inner));
  }
  return k;
}

// Cubic B-spline basis values N_{i,3}(t) for all i (Cox-de Boor).
void Basis(const std::vector<double>& knots,
           int m,
           double t,
           std::vector<double>* out) {
  out->assign(m, 0.0);
  t = std::min(std::max(t, 0.0), 1.0);
  int span = 3;
  while (span < m - 1 && t >= knots[span + 1]) ++span;
  double n[4] = {1.0, 0.0, 0.0, 0.0};
  double left[4], right[4];
  for (int j = 1; j <= 3; ++j) {
    left[j] = t - knots[span + 1 - j];
    right[j] = knots[span + j] - t;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      const double denom = right[r + 1] + left[j - r];
      const double temp = denom != 0.0 ? n[r] / denom : 0.0;
      n[r] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    n[j] = saved;
  }
  for (int j = 0; j <= 3; ++j) (*out)[span - 3 + j] = n[j];
}

// Greville abscissa of control point k (where it acts most).
double Greville(const std::vector<double>& knots, int k) {
  return (knots[k + 1] + knots[k + 2] + knots[k + 3]) / 3.0;
}

std::uint64_t Mix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

double HalfWidth(const LaminaShape& s, double v) {
  const double va = s.widest_at;
  double f;
  if (v <= va) {
    f = s.base_width + (1.0 - s.base_width) * std::sin(0.5 * M_PI * v / va);
  } else {
    const double a = (v - va) / (1.0 - va);
    f = s.tip_width +
        (1.0 - s.tip_width) * std::sqrt(std::max(0.0, 1.0 - a * a));
  }
  return 0.5 * s.width * f;
}

}  // namespace

bool OrganResolution::IsValid(std::string* error) const {
  if (lamina_across < 2 || lamina_across > 200)
    return Fail(error, "lamina_across: must be in [2, 200]");
  if (lamina_along < 2 || lamina_along > 400)
    return Fail(error, "lamina_along: must be in [2, 400]");
  if (stamen_sides < 3 || stamen_sides > 64)
    return Fail(error, "stamen_sides: must be in [3, 64]");
  if (stamen_segments < 2 || stamen_segments > 200)
    return Fail(error, "stamen_segments: must be in [2, 200]");
  if (pistil_outline < 8 || pistil_outline > 2000)
    return Fail(error, "pistil_outline: must be in [8, 2000]");
  if (pistil_subdivisions < 0 || pistil_subdivisions > 4)
    return Fail(error, "pistil_subdivisions: must be in [0, 4]");
  return true;
}

bool IsValid(const LaminaShape& s, std::string* error) {
  if (!InRange(s.length, 1e-5, 10.0))
    return Fail(error, "length: must be in [1e-5, 10] m");
  if (!InRange(s.width, 1e-5, 10.0))
    return Fail(error, "width: must be in [1e-5, 10] m");
  if (!(std::isfinite(s.widest_at) && s.widest_at > 0.0 && s.widest_at < 1.0))
    return Fail(error, "widest_at: must be in (0, 1)");
  if (!InRange(s.base_width, 0.0, 1.0))
    return Fail(error, "base_width: must be in [0, 1]");
  if (!InRange(s.tip_width, 0.0, 1.0))
    return Fail(error, "tip_width: must be in [0, 1]");
  if (s.left.empty() != s.right.empty())
    return Fail(error, "left/right: give both outline strokes or neither");
  if (!ValidStroke(s.left, 2))
    return Fail(error,
                "left: a stroke of 2 to 10000 finite points within 10 m, of "
                "non-zero length");
  if (!ValidStroke(s.right, 2))
    return Fail(error,
                "right: a stroke of 2 to 10000 finite points within 10 m, of "
                "non-zero length");
  if (!ValidStroke(s.vein, 2))
    return Fail(error,
                "vein: a stroke of 2 to 10000 finite points within 10 m, of "
                "non-zero length");
  if (!InRange(s.tilt_deg, -180.0, 180.0))
    return Fail(error, "tilt_deg: must be in [-180, 180]");
  if (!InRange(s.noise, 0.0, 1.0))
    return Fail(error, "noise: must be in [0, 1] m");
  if (!(std::isfinite(s.tube_fraction) && s.tube_fraction >= 0.0 &&
        s.tube_fraction < 1.0))
    return Fail(error, "tube_fraction: must be in [0, 1)");
  if (s.strokes.size() > 100) return Fail(error, "strokes: at most 100");
  for (size_t i = 0; i < s.strokes.size(); ++i) {
    const CrossSectionStroke& c = s.strokes[i];
    const std::string f = "strokes[" + std::to_string(i) + "].";
    if (c.points.size() < 2 || c.points.size() > 10000)
      return Fail(error, f + "points: 2 to 10000 points");
    for (size_t k = 0; k < c.points.size(); ++k) {
      if (!c.points[k].allFinite() || std::abs(c.points[k].y()) > 10.0)
        return Fail(error, f + "points: finite, displacement within 10 m");
      if (k > 0 && !(c.points[k].x() > c.points[k - 1].x()))
        return Fail(error, f + "points: the first coordinate must increase");
    }
    if (!InRange(c.at, 0.0, 1.0))
      return Fail(error, f + "at: must be in [0, 1]");
    if (!(std::isfinite(c.local_width) && c.local_width > 0.0 &&
          c.local_width <= 1.0))
      return Fail(error, f + "local_width: must be in (0, 1]");
  }
  for (int k = 0; k < 4; ++k) {
    if (!InRange(s.color[k], 0.0, 1.0))
      return Fail(error, "color: components in [0, 1]");
  }
  return true;
}

bool IsValid(const StamenShape& s, std::string* error) {
  if (!InRange(s.length, 1e-5, 10.0))
    return Fail(error, "length: must be in [1e-5, 10] m");
  if (!InRange(s.filament_radius, 1e-6, 1.0))
    return Fail(error, "filament_radius: must be in [1e-6, 1] m");
  if (!ValidStroke(s.filament, 2))
    return Fail(error,
                "filament: a stroke of 2 to 10000 finite points within 10 m, "
                "of non-zero length");
  if (!ValidStroke(s.anther, 2))
    return Fail(error,
                "anther: a stroke of 2 to 10000 finite points within 10 m, of "
                "non-zero length");
  if (!InRange(s.anther_length, 1e-6, 1.0))
    return Fail(error, "anther_length: must be in [1e-6, 1] m");
  if (!InRange(s.anther_width, 1e-6, 1.0))
    return Fail(error, "anther_width: must be in [1e-6, 1] m");
  if (!InRange(s.tilt_deg, -180.0, 180.0))
    return Fail(error, "tilt_deg: must be in [-180, 180]");
  if (!InRange(s.adnation_height, 0.0, 1.0))
    return Fail(error, "adnation_height: must be in [0, 1]");
  for (int k = 0; k < 4; ++k) {
    if (!InRange(s.color[k], 0.0, 1.0) || !InRange(s.anther_color[k], 0.0, 1.0))
      return Fail(error, "color: components in [0, 1]");
  }
  return true;
}

bool IsValid(const PistilShape& s, std::string* error) {
  if (!InRange(s.ovary_length, 1e-6, 1.0))
    return Fail(error, "ovary_length: must be in [1e-6, 1] m");
  if (!InRange(s.ovary_width, 1e-6, 1.0))
    return Fail(error, "ovary_width: must be in [1e-6, 1] m");
  if (!InRange(s.style_length, 0.0, 1.0))
    return Fail(error, "style_length: must be in [0, 1] m");
  if (!InRange(s.style_width, 1e-6, 1.0))
    return Fail(error, "style_width: must be in [1e-6, 1] m");
  if (!InRange(s.stigma_width, 1e-6, 1.0))
    return Fail(error, "stigma_width: must be in [1e-6, 1] m");
  if (!s.outline.empty() && !ValidStroke(s.outline, 3))
    return Fail(error, "outline: 3 to 10000 finite points within 10 m");
  if (!InRange(s.tilt_deg, -180.0, 180.0))
    return Fail(error, "tilt_deg: must be in [-180, 180]");
  for (int k = 0; k < 4; ++k) {
    if (!InRange(s.color[k], 0.0, 1.0))
      return Fail(error, "color: components in [0, 1]");
  }
  return true;
}

LaminaSurface EvaluateLamina(const LaminaShape& shape,
                             int rows,
                             int cols,
                             std::uint64_t seed) {
  std::string error;
  PLANTKIT_CHECK(IsValid(shape, &error)) << error;
  PLANTKIT_CHECK(rows >= 2 && cols >= 2 && rows <= 4000 && cols <= 4000)
      << rows << " x " << cols;
  const std::vector<double> ku = ClampedKnots(kControlAcross);
  const std::vector<double> kv = ClampedKnots(kControlAlong);
  // Control grid from the outline and the vein, in the base plane (Y = 0).
  Eigen::Vector3d control[kControlAlong][kControlAcross];
  const bool stroke_outline = !shape.left.empty();
  for (int i = 0; i < kControlAlong; ++i) {
    const double v = Greville(kv, i);
    Eigen::Vector2d center, normal(1.0, 0.0);
    if (!shape.vein.empty()) {
      const Eigen::Vector2d base = shape.vein.front();
      center = AtFraction(shape.vein, v) - base;
      const Eigen::Vector2d d =
          AtFraction(shape.vein, std::min(1.0, v + 1e-3)) -
          AtFraction(shape.vein, std::max(0.0, v - 1e-3));
      if (d.norm() > 0.0) normal = Eigen::Vector2d(d.y(), -d.x()).normalized();
    } else {
      center = Eigen::Vector2d(0.0, v * shape.length);
    }
    Eigen::Vector2d left, right;
    if (stroke_outline) {
      const Eigen::Vector2d base =
          shape.vein.empty() ? 0.5 * (shape.left.front() + shape.right.front())
                             : shape.vein.front();
      left = AtFraction(shape.left, v) - base;
      right = AtFraction(shape.right, v) - base;
      if (shape.vein.empty()) center = 0.5 * (left + right);
    } else {
      const double w = HalfWidth(shape, v);
      left = center - w * normal;
      right = center + w * normal;
    }
    for (int j = 0; j < kControlAcross; ++j) {
      const double u = 2.0 * Greville(ku, j) - 1.0;
      const Eigen::Vector2d p = u < 0.0 ? center + (-u) * (left - center)
                                        : center + u * (right - center);
      control[i][j] = Eigen::Vector3d(p.x(), 0.0, p.y());
    }
  }
  // Modifying strokes: displacement perpendicular to the base plane.
  for (const CrossSectionStroke& stroke : shape.strokes) {
    for (int i = 0; i < kControlAlong; ++i) {
      const double v = Greville(kv, i);
      for (int j = 0; j < kControlAcross; ++j) {
        const double u = 2.0 * Greville(ku, j) - 1.0;
        double d;
        if (stroke.direction == CrossSectionStroke::Direction::kAlong) {
          d = Interpolate(stroke.points, v);
        } else {
          const double at = std::min(std::max(stroke.at, 1e-3), 1.0 - 1e-3);
          // Decay toward base and tip, full at the stroke's row.
          double w = v <= at ? std::sin(0.5 * M_PI * v / at)
                             : std::sin(0.5 * M_PI * (1.0 - v) / (1.0 - at));
          if (stroke.local) {
            const double x = std::abs(v - at) / stroke.local_width;
            w *= x < 1.0 ? 0.5 * (1.0 + std::cos(M_PI * x)) : 0.0;
          }
          d = w * Interpolate(stroke.points, u);
        }
        control[i][j].y() += d;
      }
    }
  }
  if (shape.noise > 0.0) {
    for (int i = 1; i < kControlAlong; ++i) {
      for (int j = 0; j < kControlAcross; ++j) {
        const std::uint64_t h =
            Mix(seed ^ Mix(static_cast<std::uint64_t>(i * 131 + j)));
        const double r =
            (static_cast<double>(h >> 11) / 9007199254740992.0) * 2.0 - 1.0;
        control[i][j].y() += shape.noise * r * Greville(kv, i);
      }
    }
  }
  LaminaSurface surface;
  surface.rows = rows;
  surface.cols = cols;
  surface.points.resize(static_cast<size_t>(rows) * cols);
  std::vector<std::vector<double>> bu(cols);
  for (int c = 0; c < cols; ++c)
    Basis(ku, kControlAcross, static_cast<double>(c) / (cols - 1), &bu[c]);
  std::vector<double> bv;
  for (int r = 0; r < rows; ++r) {
    Basis(kv, kControlAlong, static_cast<double>(r) / (rows - 1), &bv);
    // Row curve control points first (rows x 7), then across.
    Eigen::Vector3d row_control[kControlAcross];
    for (int j = 0; j < kControlAcross; ++j) {
      row_control[j].setZero();
      for (int i = 0; i < kControlAlong; ++i) {
        if (bv[i] != 0.0) row_control[j] += bv[i] * control[i][j];
      }
    }
    for (int c = 0; c < cols; ++c) {
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      for (int j = 0; j < kControlAcross; ++j) {
        if (bu[c][j] != 0.0) p += bu[c][j] * row_control[j];
      }
      surface.points[static_cast<size_t>(r) * cols + c] = p;
    }
  }
  return surface;
}

Eigen::Vector3d LaminaPoint(const LaminaSurface& s, double u, double v) {
  const double x = std::min(std::max((u + 1.0) * 0.5, 0.0), 1.0) * (s.cols - 1);
  const double y = std::min(std::max(v, 0.0), 1.0) * (s.rows - 1);
  const int c = std::min(static_cast<int>(x), s.cols - 2);
  const int r = std::min(static_cast<int>(y), s.rows - 2);
  const double a = x - c, b = y - r;
  return (1 - a) * (1 - b) * s.at(r, c) + a * (1 - b) * s.at(r, c + 1) +
         (1 - a) * b * s.at(r + 1, c) + a * b * s.at(r + 1, c + 1);
}

TriangleMesh LaminaMesh(const LaminaShape& shape,
                        const OrganResolution& res,
                        std::uint64_t seed) {
  const LaminaSurface s =
      EvaluateLamina(shape, res.lamina_along, res.lamina_across, seed);
  internal::Grid grid(s.rows, s.cols);
  grid.points = s.points;
  for (int r = 0; r < s.rows; ++r) {
    for (int c = 0; c < s.cols; ++c) {
      grid.uv(r, c) = Eigen::Vector2d(static_cast<double>(c) / (s.cols - 1),
                                      static_cast<double>(r) / (s.rows - 1));
    }
  }
  TriangleMesh mesh = internal::GridToMesh(grid, false, false);
  if (res.two_sided) internal::AddBackSide(&mesh);
  return mesh;
}

namespace {

// Resamples a 3D polyline at `n` arc-length fractions.
std::vector<Eigen::Vector3d> Resample(const std::vector<Eigen::Vector3d>& p,
                                      int n) {
  std::vector<double> arc(p.size(), 0.0);
  for (size_t i = 1; i < p.size(); ++i)
    arc[i] = arc[i - 1] + (p[i] - p[i - 1]).norm();
  std::vector<Eigen::Vector3d> out(n);
  size_t seg = 0;
  for (int k = 0; k < n; ++k) {
    const double t = arc.back() * k / (n - 1);
    while (seg + 2 < p.size() && arc[seg + 1] < t) ++seg;
    const double span = arc[seg + 1] - arc[seg];
    const double a = span > 0.0 ? std::min(1.0, (t - arc[seg]) / span) : 0.0;
    out[k] = p[seg] + a * (p[seg + 1] - p[seg]);
  }
  return out;
}

// A stroke (x outward, y up) lifted and mapped to the organ frame: X depth,
// Y = -x (outward is abaxial), Z = y; starts at the origin.
std::vector<Eigen::Vector3d> StrokeToOrgan(
    const std::vector<Eigen::Vector2d>& stroke) {
  const LiftedStroke lifted = LiftStroke(stroke);
  std::vector<Eigen::Vector3d> out;
  out.reserve(lifted.points.size());
  const Eigen::Vector3d o = lifted.points.front();
  for (const Eigen::Vector3d& q : lifted.points) {
    const Eigen::Vector3d d = q - o;
    out.emplace_back(d.y(), -d.x(), d.z());
  }
  return out;
}

}  // namespace

void StamenMeshes(const StamenShape& shape,
                  const OrganResolution& res,
                  TriangleMesh* filament,
                  TriangleMesh* anther) {
  std::string error;
  PLANTKIT_CHECK(IsValid(shape, &error)) << error;
  std::vector<Eigen::Vector3d> axis;
  if (shape.filament.empty()) {
    axis = {Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, shape.length)};
  } else {
    axis = StrokeToOrgan(shape.filament);
  }
  axis = Resample(axis, res.stamen_segments + 1);
  std::vector<double> radii(axis.size());
  for (size_t i = 0; i < axis.size(); ++i) {
    radii[i] = shape.filament_radius *
               (1.0 - 0.3 * static_cast<double>(i) / (axis.size() - 1));
  }
  *filament = internal::TubeMesh(axis, radii, res.stamen_sides, false, true);
  // Anther: an ellipsoid along its stroke, starting at the filament top and
  // continuing its direction.
  const Eigen::Vector3d top = axis.back();
  Eigen::Vector3d dir = (axis.back() - axis[axis.size() - 2]).normalized();
  std::vector<Eigen::Vector3d> path;
  if (shape.anther.empty()) {
    path = {top - 0.3 * shape.anther_length * dir,
            top + 0.7 * shape.anther_length * dir};
  } else {
    // The stroke's y runs along the filament's end direction, x outward.
    const std::vector<Eigen::Vector3d> local = StrokeToOrgan(shape.anther);
    Eigen::Vector3d out = Eigen::Vector3d(0, -1, 0) - dir.y() * -1.0 * dir;
    out = out - out.dot(dir) * dir;
    if (out.norm() < 1e-9) out = Eigen::Vector3d(1, 0, 0) - dir.x() * dir;
    out.normalize();
    const Eigen::Vector3d side = dir.cross(out);
    for (const Eigen::Vector3d& q : local) {
      path.push_back(top + q.z() * dir - q.y() * out + q.x() * side);
    }
  }
  const int rings = res.stamen_segments + 2;
  std::vector<Eigen::Vector3d> fine = Resample(path, 64);
  std::vector<Eigen::Vector3d> points(rings);
  std::vector<double> anther_radii(rings);
  for (int k = 0; k < rings; ++k) {
    const double phi = M_PI * k / (rings - 1);
    const double t = 0.5 * (1.0 - std::cos(phi));
    const double x = t * 63.0;
    const int i = std::min(62, static_cast<int>(x));
    points[k] = fine[i] + (x - i) * (fine[i + 1] - fine[i]);
    anther_radii[k] = 0.5 * shape.anther_width * std::sin(phi);
  }
  *anther =
      internal::TubeMesh(points, anther_radii, res.stamen_sides, false, false);
}

std::vector<Eigen::Vector2d> PistilOutline(const PistilShape& s, int points) {
  if (!s.outline.empty()) {
    // Teddy lifts the spine by the distance to the outline vertices it is
    // joined to, so a long edge (a straight style drawn as one segment) would
    // inflate into a fin: split every edge longer than perimeter / points.
    const std::vector<Eigen::Vector2d>& o = s.outline;
    double perimeter = 0.0;
    for (size_t i = 0; i < o.size(); ++i)
      perimeter += (o[(i + 1) % o.size()] - o[i]).norm();
    const double step = perimeter / std::max(points, 3);
    std::vector<Eigen::Vector2d> dense;
    for (size_t i = 0; i < o.size(); ++i) {
      const Eigen::Vector2d a = o[i], b = o[(i + 1) % o.size()];
      const int pieces = std::max(
          1, std::min(100000, static_cast<int>(
                                  std::ceil((b - a).norm() / step - 1e-9))));
      for (int k = 0; k < pieces; ++k)
        dense.push_back(a + (b - a) * (static_cast<double>(k) / pieces));
    }
    return dense;
  }
  // Right half from the base up (ovary bulb, style, stigma cap), mirrored.
  const double ol = s.ovary_length, sl = s.style_length;
  const double stigma_h = std::max(0.5 * s.stigma_width, 1e-6);
  const double total = ol + sl + stigma_h;
  const int half = std::max(4, points / 2);
  std::vector<Eigen::Vector2d> right;
  for (int k = 0; k <= half; ++k) {
    const double y = total * k / half;
    double x;
    if (y <= ol) {
      const double a = y / ol;
      x = 0.5 * s.ovary_width *
          std::max(0.35, std::sin(M_PI * (0.15 + 0.85 * a)));
      x = std::max(x, 0.5 * s.style_width);
    } else if (y <= ol + sl) {
      x = 0.5 * s.style_width;
    } else {
      const double a = (y - ol - sl) / stigma_h;  // 0..1 over the stigma
      x = 0.5 * s.stigma_width * std::sqrt(std::max(0.0, 1.0 - a * a));
      x = std::max(x, k == half ? 0.0 : 0.5 * s.style_width * (1.0 - a));
    }
    right.emplace_back(x, y);
  }
  std::vector<Eigen::Vector2d> poly;
  for (const Eigen::Vector2d& p : right) {
    if (p.x() > 0.0) poly.push_back(p);
  }
  poly.emplace_back(0.0, total);
  for (auto it = right.rbegin(); it != right.rend(); ++it) {
    if (it->x() > 0.0) poly.emplace_back(-it->x(), it->y());
  }
  return poly;
}

TriangleMesh PistilMesh(const PistilShape& shape, const OrganResolution& res) {
  std::string error;
  PLANTKIT_CHECK(IsValid(shape, &error)) << error;
  InflationOptions options;
  options.subdivisions = res.pistil_subdivisions;
  TriangleMesh mesh;
  const Status s =
      InflateOutline(PistilOutline(shape, res.pistil_outline), options, &mesh);
  PLANTKIT_CHECK(s.ok()) << "pistil outline: " << s.message();
  // Outline plane (x, y) with depth z -> organ frame (X = x, Y = -z, Z = y).
  Eigen::Matrix3d r;
  r << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  internal::Transform(r, 1.0, Eigen::Vector3d::Zero(), &mesh);
  return mesh;
}

}  // namespace flower
}  // namespace plantkit
