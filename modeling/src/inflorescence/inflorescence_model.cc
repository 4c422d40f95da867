#include "plantkit/modeling/inflorescence/inflorescence_model.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>
#include <sstream>

#include "flower/mesh_util.h"
#include "plantkit/data_formats/check.h"
#include "plantkit/geometry/rotation_minimizing_frames.h"
#include "plantkit/modeling/flower/flower_description.h"
#include "plantkit/modeling/flower/flower_model.h"
#include "plantkit/modeling/flower/organ_filling.h"
#include "plantkit/modeling/flower/receptacle.h"
#include "plantkit/modeling/flower/stroke_lift.h"

namespace plantkit {
namespace inflorescence {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr int kPedicelSegments = 6;

// Rotation taking unit a to unit b by the smallest angle.
Eigen::Matrix3d MinimalRotation(const Eigen::Vector3d& a,
                                const Eigen::Vector3d& b) {
  return Eigen::Quaterniond::FromTwoVectors(a, b).toRotationMatrix();
}

// A frame whose Z is `z`, carrying `x_hint` (made orthogonal) as X.
Eigen::Matrix3d FrameFrom(const Eigen::Vector3d& z_in,
                          const Eigen::Vector3d& x_hint) {
  const Eigen::Vector3d z = z_in.normalized();
  Eigen::Vector3d x = x_hint - x_hint.dot(z) * z;
  if (x.norm() < 1e-9) x = AnyPerpendicular(z);
  x.normalize();
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = z.cross(x);
  r.col(2) = z;
  return r;
}

// Rotates `d` toward `target` by `angle` [rad] (at most onto it).
Eigen::Vector3d TurnToward(const Eigen::Vector3d& d,
                           const Eigen::Vector3d& target,
                           double angle) {
  const Eigen::Vector3d t = target.normalized();
  const double between = std::acos(std::max(-1.0, std::min(1.0, d.dot(t))));
  if (between < 1e-12 || angle <= 0.0) return d;
  Eigen::Vector3d axis = d.cross(t);
  if (axis.norm() < 1e-12) axis = AnyPerpendicular(d);
  return Eigen::AngleAxisd(std::min(angle, between), axis.normalized()) * d;
}

// A polyline along which positions and frames are looked up by arc fraction.
struct Axis {
  std::vector<Eigen::Vector3d> points;
  std::vector<CurveFrame> frames;
  std::vector<double> arc;

  void Build(std::vector<Eigen::Vector3d> p, const Eigen::Vector3d& normal) {
    points = std::move(p);
    const int n = static_cast<int>(points.size());
    std::vector<Eigen::Vector3d> tangents(n);
    arc.assign(n, 0.0);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d d =
          points[std::min(i + 1, n - 1)] - points[std::max(i - 1, 0)];
      tangents[i] = d.norm() > 0 ? Eigen::Vector3d(d.normalized())
                                 : Eigen::Vector3d::UnitZ();
      if (i) arc[i] = arc[i - 1] + (points[i] - points[i - 1]).norm();
    }
    frames = ComputeRotationMinimizingFrames(points, tangents, normal);
  }
  double length() const { return arc.back(); }
  // Point and frame (X = normal, Y = binormal, Z = tangent) at arc fraction f.
  void At(double f, Eigen::Vector3d* p, Eigen::Matrix3d* r) const {
    const double s = std::min(1.0, std::max(0.0, f)) * length();
    size_t i = std::upper_bound(arc.begin(), arc.end(), s) - arc.begin();
    i = std::min(std::max<size_t>(i, 1), points.size() - 1);
    const double span = arc[i] - arc[i - 1];
    const double a = span > 0 ? (s - arc[i - 1]) / span : 0.0;
    *p = points[i - 1] + a * (points[i] - points[i - 1]);
    const CurveFrame& f0 = a < 0.5 ? frames[i - 1] : frames[i];
    r->col(0) = f0.normal;
    r->col(1) = f0.binormal;
    r->col(2) = f0.tangent;
  }
};

class Layouter {
 public:
  Layouter(const InflorescencePattern& p, int max_flowers)
      : p_(p), max_flowers_(max_flowers) {}

  InflorescenceLayout Run() {
    const PatternLevel& l0 = p_.levels[0];
    const Eigen::Matrix3d up = Eigen::Matrix3d::Identity();
    if (l0.branching == Branching::kSympodial) {
      Unit(0, Eigen::Vector3d::Zero(), up, l0.unit_length, 1.0, 0, {},
           p_.stem_radius);
    } else {
      std::vector<Eigen::Vector3d> axis;
      if (!p_.axis_stroke.empty()) {
        const flower::LiftedStroke lifted = flower::LiftStroke(p_.axis_stroke);
        for (const Eigen::Vector3d& q : lifted.points)
          axis.push_back(q - lifted.points.front());
      } else {
        axis = {Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, l0.axis_length)};
      }
      Monopodial(0, axis, up, {}, p_.stem_radius);
    }
    return std::move(out_);
  }

 private:
  void AddFlower(const Eigen::Vector3d& at,
                 const Eigen::Vector3d& direction,
                 const Eigen::Vector3d& x_hint,
                 double size,
                 int level,
                 int generation,
                 bool terminal,
                 double azimuth,
                 std::vector<double> key) {
    PLANTKIT_CHECK(static_cast<int>(out_.flowers.size()) < max_flowers_)
        << "the pattern makes more than " << max_flowers_ << " flowers";
    FlowerPlacement f;
    f.position = at;
    Eigen::Vector3d d = direction.normalized();
    d = TurnToward(d, p_.light,
                   p_.phototropism *
                       std::acos(std::max(
                           -1.0, std::min(1.0, d.dot(p_.light.normalized())))));
    f.rotation = FrameFrom(d, x_hint);
    f.size = size;
    f.level = level;
    f.generation = generation;
    f.terminal = terminal;
    f.azimuth = azimuth;
    f.bloom_key = std::move(key);
    out_.flowers.push_back(std::move(f));
  }

  // A pedicel or lateral axis from `base` along `d`: droops under the flower
  // weight (softness) and turns to the light. Returns the polyline.
  std::vector<Eigen::Vector3d> Stalk(const Eigen::Vector3d& base,
                                     const Eigen::Vector3d& d0,
                                     double length,
                                     double size,
                                     bool bend) const {
    std::vector<Eigen::Vector3d> pts{base};
    if (length <= 0) return pts;
    Eigen::Vector3d d = d0.normalized();
    const double droop =
        bend ? std::min(M_PI / 2, p_.softness * size * length / 0.02) : 0.0;
    for (int s = 0; s < kPedicelSegments; ++s) {
      if (droop > 0)
        d = TurnToward(d, -Eigen::Vector3d::UnitZ(), droop / kPedicelSegments);
      if (p_.phototropism > 0 && bend) {
        const double a = std::acos(
            std::max(-1.0, std::min(1.0, d.dot(p_.light.normalized()))));
        d = TurnToward(d, p_.light, p_.phototropism * a / kPedicelSegments);
      }
      pts.push_back(pts.back() + d * (length / kPedicelSegments));
    }
    return pts;
  }

  void AddPiece(std::vector<Eigen::Vector3d> pts,
                double radius,
                int level,
                bool pedicel) {
    if (pts.size() < 2) return;
    AxisPiece a;
    a.points = std::move(pts);
    a.radius = radius;
    a.level = level;
    a.pedicel = pedicel;
    out_.axes.push_back(std::move(a));
  }

  // What a lateral of `level` carries at `base` in direction `d`: a flower on
  // its pedicel, or the next level.
  void Lateral(int level,
               const Eigen::Vector3d& base,
               const Eigen::Vector3d& d,
               const Eigen::Vector3d& x_hint,
               double length,
               double size,
               double azimuth,
               const std::vector<double>& key,
               bool bend) {
    if (level + 1 < static_cast<int>(p_.levels.size())) {
      const PatternLevel& next = p_.levels[level + 1];
      if (next.branching == Branching::kSympodial) {
        std::vector<Eigen::Vector3d> stalk = Stalk(base, d, length, size, bend);
        const Eigen::Vector3d tip = stalk.back();
        const Eigen::Vector3d dir =
            stalk.size() > 1
                ? Eigen::Vector3d(
                      (stalk.back() - stalk[stalk.size() - 2]).normalized())
                : d;
        AddPiece(std::move(stalk), p_.pedicel_radius * 1.5, level, false);
        Unit(level + 1, tip, FrameFrom(dir, x_hint), next.unit_length, size, 0,
             key, p_.pedicel_radius * 1.5);
      } else {
        std::vector<Eigen::Vector3d> stalk =
            Stalk(base, d, std::max(length, 1e-4), size, bend);
        Monopodial(level + 1, stalk, FrameFrom(d, x_hint), key,
                   p_.pedicel_radius * 1.5);
      }
      return;
    }
    if (length <= 0) {
      AddFlower(base, d, x_hint, size, level, 0, false, azimuth, key);
      return;
    }
    std::vector<Eigen::Vector3d> stalk = Stalk(base, d, length, size, bend);
    const Eigen::Vector3d dir =
        (stalk.back() - stalk[stalk.size() - 2]).normalized();
    const Eigen::Vector3d tip = stalk.back();
    AddPiece(std::move(stalk), p_.pedicel_radius, level, true);
    AddFlower(tip, dir, x_hint, size, level, 0, false, azimuth, key);
  }

  // A monopodial level along the polyline `axis` (world points); `frame`
  // supplies the initial normal.
  void Monopodial(int level,
                  const std::vector<Eigen::Vector3d>& axis_points,
                  const Eigen::Matrix3d& frame,
                  const std::vector<double>& key,
                  double radius) {
    const PatternLevel& l = p_.levels[level];
    Axis axis;
    axis.Build(axis_points, frame.col(0));
    if (axis.length() <= 0) return;
    AddPiece(axis_points, radius, level, false);
    auto child_key = [&key](double k) {
      std::vector<double> out = key;
      out.push_back(k);
      return out;
    };
    if (l.arrangement == Arrangement::kHead ||
        l.arrangement == Arrangement::kSpadix) {
      Filled(level, axis, l, child_key);
      return;
    }
    const int n = l.laterals;
    const int nodes = (n + l.per_node - 1) / l.per_node;
    struct Pending {
      Eigen::Vector3d base, dir, x;
      double length, size, azimuth, t;
    };
    std::vector<Pending> pending;
    for (int i = 0; i < n; ++i) {
      const int node = i / l.per_node, j = i % l.per_node;
      const double t =
          nodes > 1 ? static_cast<double>(node) / (nodes - 1) : 1.0;
      const double f = l.arrangement == Arrangement::kUmbel
                           ? 1.0
                           : l.start + (1.0 - l.start) * (nodes > 1 ? t : 1.0);
      Eigen::Vector3d p;
      Eigen::Matrix3d r;
      axis.At(f, &p, &r);
      // Umbel rays share one node: spread them over the azimuths by index.
      const double phi = (l.arrangement == Arrangement::kUmbel ? i : node) *
                             l.divergence_deg * kDeg +
                         j * 2.0 * M_PI / l.per_node;
      const double alpha = l.branch_angle_deg.At(t) * kDeg;
      const Eigen::Vector3d radial =
          std::cos(phi) * r.col(0) + std::sin(phi) * r.col(1);
      const Eigen::Vector3d d =
          std::cos(alpha) * r.col(2) + std::sin(alpha) * radial;
      pending.push_back(
          {p, d, radial, l.branch_length.At(t), l.flower_size.At(t), phi, t});
    }
    if (l.level_tops && level + 1 == static_cast<int>(p_.levels.size())) {
      // Corymb: pedicel i ends at the height of the highest flower,
      // L = (h_top - h_i) / d_i.z along the inflorescence axis.
      const Eigen::Vector3d up = frame.col(2);
      double top = -1e300;
      for (const Pending& q : pending)
        top = std::max(top, (q.base + q.length * q.dir).dot(up));
      for (Pending& q : pending) {
        const double dz = q.dir.dot(up);
        if (dz > 0.05) q.length = (top - q.base.dot(up)) / dz;
      }
    } else if (l.level_tops) {
      // Compound corymb: the sub-patterns start at a common height.
      const Eigen::Vector3d up = frame.col(2);
      double top = -1e300;
      for (const Pending& q : pending)
        top = std::max(top, (q.base + q.length * q.dir).dot(up));
      for (Pending& q : pending) {
        const double dz = q.dir.dot(up);
        if (dz > 0.05) q.length = (top - q.base.dot(up)) / dz;
      }
    }
    const bool bend = !l.level_tops;
    for (const Pending& q : pending) {
      Lateral(level, q.base, q.dir, q.x, q.length, q.size, q.azimuth,
              child_key(q.t), bend);
    }
    if (l.terminal_flower) {
      Eigen::Vector3d p;
      Eigen::Matrix3d r;
      axis.At(1.0, &p, &r);
      AddFlower(p, r.col(2), r.col(0), l.flower_size.top, level, 0, true, 0.0,
                child_key(-1.0));
    }
  }

  // Head and spadix: flowers on a receptacle by the floral-diagram filling.
  template <typename KeyFn>
  void Filled(int level,
              const Axis& axis,
              const PatternLevel& l,
              KeyFn child_key) {
    Eigen::Vector3d tip;
    Eigen::Matrix3d r;
    axis.At(1.0, &tip, &r);
    std::vector<Eigen::Vector2d> profile;
    double s_end;
    Eigen::Vector3d origin;
    if (l.arrangement == Arrangement::kHead) {
      for (int i = 0; i <= 12; ++i) {
        const double a = 0.5 * M_PI * i / 12;
        profile.emplace_back(l.head_radius * std::sin(a),
                             l.head_height * std::cos(a));
      }
      s_end = 0.0;
      for (size_t i = 1; i < profile.size(); ++i)
        s_end += (profile[i] - profile[i - 1]).norm();
      origin = tip;
      AxisPiece rec;
      rec.receptacle_profile = profile;
      rec.receptacle_profile.emplace_back(0.3 * l.head_radius,
                                          -0.3 * l.head_radius);
      rec.receptacle_rotation = r;
      rec.points = {tip};
      rec.level = level;
      out_.axes.push_back(rec);
    } else {
      // The spadix is the top `head_height` fraction of the axis, thickened.
      const double length = axis.length() * l.head_height;
      profile = {{0.0, length}, {l.head_radius, length}, {l.head_radius, 0.0}};
      s_end = l.head_radius + length;
      Eigen::Vector3d base;
      Eigen::Matrix3d rb;
      axis.At(1.0 - l.head_height, &base, &rb);
      origin = base;
      r = rb;
      AxisPiece rec;
      rec.receptacle_profile = {{0.0, length},
                                {l.head_radius, length},
                                {l.head_radius, 0.0},
                                {0.3 * l.head_radius, -0.1 * length}};
      rec.receptacle_rotation = r;
      rec.points = {base};
      rec.level = level;
      out_.axes.push_back(rec);
    }
    flower::OrganFillingOptions fill;
    fill.max_organs = l.laterals;
    fill.limit = max_flowers_ + 1;
    const double rho = l.floret_radius;
    const std::vector<flower::FilledOrgan> filled =
        flower::FillSurfaceOfRevolution(
            profile, 0.0, s_end, [rho](double) { return rho; }, fill);
    const flower::Receptacle rec(profile);
    const int n = static_cast<int>(filled.size());
    for (int i = 0; i < n; ++i) {
      const flower::ReceptacleFrame f =
          rec.FrameAt(filled[i].arc_length, filled[i].angle);
      const Eigen::Vector3d at = origin + r * f.point;
      const Eigen::Vector3d normal = r * f.normal;
      // Filling runs from the apex: the margin (or the bottom) blooms first.
      const double t = n > 1 ? 1.0 - static_cast<double>(i) / (n - 1) : 0.0;
      const double size = l.flower_size.At(t);
      if (level + 1 < static_cast<int>(p_.levels.size())) {
        Lateral(level, at, normal, r * f.parallel, l.branch_length.At(t), size,
                filled[i].angle, child_key(t), true);
      } else {
        AddFlower(at, normal, r * f.meridian, size, level, 0, false,
                  filled[i].angle, child_key(t));
      }
    }
  }

  // A sympodial unit: an internode ending in a terminal flower, and k
  // lateral units below that flower, to the level's depth.
  void Unit(int level,
            const Eigen::Vector3d& base,
            const Eigen::Matrix3d& frame,
            double length,
            double size,
            int generation,
            const std::vector<double>& key,
            double radius) {
    const PatternLevel& l = p_.levels[level];
    std::vector<Eigen::Vector3d> stalk =
        Stalk(base, frame.col(2), length, size, true);
    const Eigen::Vector3d end = stalk.back();
    const Eigen::Vector3d dir =
        stalk.size() > 1
            ? Eigen::Vector3d(
                  (stalk.back() - stalk[stalk.size() - 2]).normalized())
            : Eigen::Vector3d(frame.col(2));
    const Eigen::Matrix3d end_frame = FrameFrom(dir, frame.col(0));
    AddPiece(std::move(stalk), radius, level, false);
    std::vector<double> own = key;
    own.push_back(static_cast<double>(generation));
    // Terminal flower on a short pedicel along the unit.
    if (level + 1 < static_cast<int>(p_.levels.size())) {
      Lateral(level, end, dir, end_frame.col(0), l.pedicel_length, size, 0.0,
              own, true);
    } else if (l.pedicel_length > 0) {
      std::vector<Eigen::Vector3d> ped =
          Stalk(end, dir, l.pedicel_length, size, true);
      const Eigen::Vector3d tip = ped.back();
      const Eigen::Vector3d fdir =
          (ped.back() - ped[ped.size() - 2]).normalized();
      AddPiece(std::move(ped), p_.pedicel_radius, level, true);
      AddFlower(tip, fdir, end_frame.col(0), size, level, generation, true, 0.0,
                own);
    } else {
      AddFlower(end, dir, end_frame.col(0), size, level, generation, true, 0.0,
                own);
    }
    if (generation >= l.depth) return;
    const double a = l.lateral_angle_deg * kDeg;
    for (int j = 0; j < l.k; ++j) {
      // Side rule: k = 1 laterals on the same side, or alternately on the
      // opposite one; k >= 2 spread evenly. Plane rule: planar patterns keep
      // the parent's plane, transverse ones turn each unit's frame a quarter
      // about its axis (Strasburger's median vs transverse monochasia).
      const double phi =
          l.k == 1
              ? ((l.side == SideRule::kAlternate && generation % 2 == 1) ? M_PI
                                                                         : 0.0)
              : 2.0 * M_PI * j / l.k;
      const Eigen::Vector3d radial =
          std::cos(phi) * end_frame.col(0) + std::sin(phi) * end_frame.col(1);
      const Eigen::Vector3d d =
          std::cos(a) * end_frame.col(2) + std::sin(a) * radial;
      Eigen::Matrix3d child = MinimalRotation(end_frame.col(2), d) * end_frame;
      if (!l.planar)
        child = child * Eigen::AngleAxisd(0.5 * M_PI, Eigen::Vector3d::UnitZ())
                            .toRotationMatrix();
      Unit(level, end, child, length * l.child_ratio, size * l.size_ratio,
           generation + 1, key, radius * 0.8);
    }
  }

  const InflorescencePattern& p_;
  int max_flowers_;
  InflorescenceLayout out_;
};

double CountLevel(const InflorescencePattern& p, int level) {
  const PatternLevel& l = p.levels[level];
  const double below = level + 1 < static_cast<int>(p.levels.size())
                           ? CountLevel(p, level + 1)
                           : 1.0;
  if (l.branching == Branching::kSympodial) {
    // Units: 1 + k + k^2 + ... + k^depth, each with one terminal flower or
    // sub-pattern.
    double units = 0.0, power = 1.0;
    for (int d = 0; d <= l.depth; ++d) {
      units += power;
      power *= l.k;
      if (units > 1e12) return 1e12;
    }
    return std::min(1e12, units * below);
  }
  double laterals = l.laterals;
  if (l.arrangement == Arrangement::kHead ||
      l.arrangement == Arrangement::kSpadix) {
    // Area rule: surface over pi rho^2.
    const double area =
        l.arrangement == Arrangement::kHead
            ? 2.0 * M_PI * l.head_radius *
                  std::max(l.head_radius, l.head_height)
            : 2.0 * M_PI * l.head_radius * (l.head_radius + 10.0);
    const double fit = area / (M_PI * l.floret_radius * l.floret_radius) + 1.0;
    laterals = l.laterals > 0 ? std::min<double>(l.laterals, fit) : fit;
  }
  return std::min(1e12, laterals * below + (l.terminal_flower ? 1.0 : 0.0));
}

}  // namespace

double CountFlowers(const InflorescencePattern& pattern) {
  return CountLevel(pattern, 0);
}

InflorescenceLayout LayoutInflorescence(const InflorescencePattern& pattern,
                                        int num_models,
                                        int max_flowers) {
  std::string error;
  PLANTKIT_CHECK(pattern.IsValid(&error)) << error;
  PLANTKIT_CHECK(num_models >= 1) << "num_models = " << num_models;
  PLANTKIT_CHECK(max_flowers >= 1) << "max_flowers = " << max_flowers;
  // A cheap upper bound first, so a huge cyme never starts building. (Head
  // and spadix bounds are generous; the build checks again.)
  bool filled = false;
  for (const PatternLevel& l : pattern.levels)
    filled |= l.arrangement == Arrangement::kHead ||
              l.arrangement == Arrangement::kSpadix;
  const double predicted = CountFlowers(pattern);
  PLANTKIT_CHECK(filled || predicted <= max_flowers)
      << "the pattern makes " << predicted
      << " flowers, more than max_flowers = " << max_flowers;
  Layouter layouter(pattern, max_flowers);
  InflorescenceLayout layout = layouter.Run();
  // Blooming order: lexicographic on the per-level keys, ties by creation.
  const int n = static_cast<int>(layout.flowers.size());
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&layout](int a, int b) {
    return layout.flowers[a].bloom_key < layout.flowers[b].bloom_key;
  });
  for (int rank = 0; rank < n; ++rank) layout.flowers[order[rank]].order = rank;
  for (FlowerPlacement& f : layout.flowers) {
    if (std::isnan(pattern.time)) {
      f.age = n > 1 ? 1.0 - static_cast<double>(f.order) / (n - 1) : 1.0;
    } else {
      // Each flower lasts a window of half the flowering period after it opens.
      const double window = 0.5 * std::max(1, n - 1);
      f.age = std::min(
          1.0,
          std::max(0.0, (pattern.time * (n - 1 + window) - f.order) / window));
    }
    f.model = std::min(num_models - 1,
                       static_cast<int>(std::floor(f.age * num_models)));
  }
  return layout;
}

std::vector<FlowerModel> DefaultFlowerModels() {
  std::vector<FlowerModel> models;
  for (int stage = 0; stage < 2; ++stage) {
    flower::FlowerDescription d;
    flower::FlowerDescriptionFromFormula("* K5 C5 A5 G1", &d);
    d.name = stage == 0 ? "bud" : "open";
    d.petal.length = 0.008;
    d.petal.width = 0.006;
    d.sepal.length = 0.005;
    d.sepal.width = 0.003;
    d.stamen.length = 0.004;
    d.pistil.style_length = 0.003;
    d.receptacle.radius = 0.0015;
    d.receptacle.height = 0.001;
    if (stage == 0) {
      d.petal.tilt_deg = -75.0;  // closed over the centre
      d.petal.length = 0.005;
      d.sepal.tilt_deg = -60.0;
      d.petal.color = Eigen::Vector4f(0.7f, 0.75f, 0.5f, 1.0f);
    } else {
      d.petal.tilt_deg = 40.0;
    }
    flower::FlowerOptions options;
    options.resolution.lamina_across = 5;
    options.resolution.lamina_along = 6;
    options.resolution.stamen_sides = 4;
    options.resolution.stamen_segments = 3;
    options.resolution.pistil_subdivisions = 0;
    options.receptacle_segments = 8;
    FlowerModel m;
    m.name = d.name;
    flower::BuildFlower(d, options, &m.scene);
    models.push_back(std::move(m));
  }
  return models;
}

bool InflorescenceOptions::IsValid(std::string* error) const {
  if (stem_sides < 3 || stem_sides > 64) {
    if (error) *error = "stem_sides: must be in [3, 64]";
    return false;
  }
  if (max_flowers < 1 || max_flowers > 10000000) {
    if (error) *error = "max_flowers: must be in [1, 10000000]";
    return false;
  }
  return true;
}

std::string InflorescenceSummary::BriefReport() const {
  std::ostringstream s;
  s << flowers << " flowers (";
  for (size_t i = 0; i < flowers_per_model.size(); ++i)
    s << (i ? ", " : "") << flowers_per_model[i];
  s << " per model), " << axes << " axes, " << vertices << " vertices, "
    << triangles << " triangles (" << templates << " flower template meshes, "
    << stored_triangles << " triangles stored), " << seconds * 1e3 << " ms";
  return s.str();
}

Status BuildInflorescence(const InflorescencePattern& pattern,
                          const std::vector<FlowerModel>& models,
                          const InflorescenceOptions& options,
                          Scene* scene,
                          InflorescenceSummary* summary) {
  const auto start = std::chrono::steady_clock::now();
  std::string error;
  if (!pattern.IsValid(&error)) return Status::InvalidInput(error);
  if (!options.IsValid(&error)) return Status::InvalidInput("options." + error);
  if (models.empty())
    return Status::InvalidInput("flowers: at least one flower model");
  InflorescenceLayout layout;
  try {
    layout = LayoutInflorescence(pattern, static_cast<int>(models.size()),
                                 options.max_flowers);
  } catch (const std::invalid_argument& e) {
    return Status::InvalidInput(e.what());
  }
  InflorescenceSummary s;
  s.flowers_per_model.assign(models.size(), 0);
  const int stem_material = scene->FindOrAddMaterial(
      pattern.name + "/stem", Eigen::Vector4f(0.35f, 0.55f, 0.2f, 1.0f));
  int piece = 0;
  // Straight pedicels share one unit tube per point count (z in [0, 1],
  // radius 1 tapering to 0.6), scaled (r, r, length) by their node: 10^4
  // pedicels store one mesh instead of 10^4.
  std::map<size_t, int> unit_pedicel;
  for (const AxisPiece& a : layout.axes) {
    SceneNode node;
    TriangleMesh mesh;
    const Eigen::Vector3d chord = a.points.back() - a.points.front();
    const double length = chord.norm();
    bool straight = a.pedicel && a.receptacle_profile.empty() &&
                    a.points.size() >= 2 && length > 0;
    for (size_t i = 0; straight && i < a.points.size(); ++i) {
      const Eigen::Vector3d even =
          a.points.front() +
          chord * (static_cast<double>(i) / (a.points.size() - 1));
      straight = (a.points[i] - even).norm() <= 1e-9 * length;
    }
    if (straight) {
      auto it = unit_pedicel.find(a.points.size());
      if (it == unit_pedicel.end()) {
        const size_t n = a.points.size();
        std::vector<Eigen::Vector3d> unit(n);
        std::vector<double> radii(n);
        for (size_t i = 0; i < n; ++i) {
          unit[i] = Eigen::Vector3d(0, 0, static_cast<double>(i) / (n - 1));
          radii[i] = 1.0 - 0.4 * i / (n - 1);
        }
        TriangleMesh tube = flower::internal::TubeMesh(
            unit, radii, options.stem_sides, false, false);
        s.stored_vertices += tube.num_vertices();
        s.stored_triangles += tube.num_triangles();
        const int pool = scene->AddMesh(std::move(tube), stem_material,
                                        pattern.name + "/pedicel");
        it = unit_pedicel.emplace(n, pool).first;
        ++s.pedicel_templates;
      }
      node.name = "pedicel_" + std::to_string(piece++);
      node.string_metadata["organ"] = "pedicel";
      node.organ = OrganType::kOther;
      node.number_metadata["level"] = a.level;
      node.mesh = it->second;
      node.transform.translation = a.points.front();
      node.transform.rotation =
          Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), chord);
      node.transform.scale = Eigen::Vector3d(a.radius, a.radius, length);
      s.vertices += scene->meshes[it->second].geometry.num_vertices();
      s.triangles += scene->meshes[it->second].geometry.num_triangles();
      scene->nodes.push_back(std::move(node));
      ++s.axes;
      ++s.instanced_pedicels;
      continue;
    }
    if (!a.receptacle_profile.empty()) {
      mesh = flower::Receptacle(a.receptacle_profile).Mesh(24, 1);
      flower::internal::Transform(a.receptacle_rotation, 1.0, a.points.front(),
                                  &mesh);
      node.name = "receptacle_" + std::to_string(piece++);
      node.string_metadata["organ"] = "receptacle";
    } else {
      std::vector<double> radii(a.points.size());
      for (size_t i = 0; i < radii.size(); ++i)
        radii[i] =
            a.radius * (1.0 - 0.4 * i / std::max<size_t>(1, radii.size() - 1));
      mesh = flower::internal::TubeMesh(a.points, radii, options.stem_sides,
                                        !a.pedicel, false);
      node.name = (a.pedicel ? "pedicel_" : "axis_") + std::to_string(piece++);
      node.string_metadata["organ"] = a.pedicel ? "pedicel" : "axis";
    }
    if (mesh.empty()) continue;
    // Receptacle, pedicel and axis are user-defined organ names.
    node.organ = OrganType::kOther;
    node.number_metadata["level"] = a.level;
    s.vertices += mesh.num_vertices();
    s.triangles += mesh.num_triangles();
    s.stored_vertices += mesh.num_vertices();
    s.stored_triangles += mesh.num_triangles();
    node.mesh = scene->AddMesh(std::move(mesh), stem_material, node.name);
    scene->nodes.push_back(std::move(node));
    ++s.axes;
  }
  // Each model grouped by material: one template mesh per group, added to the
  // pool when a flower first uses it and drawn by every flower of that model
  // through the flower node's transform (10^4 flowers store a few meshes).
  struct Group {
    std::string part;
    int material;
    TriangleMesh mesh;
    int pool = -1;  // index into scene->meshes once added
  };
  std::vector<std::vector<Group>> groups(models.size());
  for (size_t m = 0; m < models.size(); ++m) {
    std::map<int, size_t> by_material;
    const Scene& model = models[m].scene;
    const std::vector<Eigen::Affine3d> world = model.WorldTransforms();
    for (size_t k = 0; k < model.nodes.size(); ++k) {
      const SceneNode& n = model.nodes[k];
      if (n.mesh < 0) continue;
      const int material = model.MaterialOf(static_cast<int>(k));
      auto it = by_material.find(material);
      if (it == by_material.end()) {
        Group g;
        const Material mat =
            material >= 0 ? model.materials[material] : Material();
        g.part = n.string_metadata.count("part") ? n.string_metadata.at("part")
                 : n.string_metadata.count("organ")
                     ? n.string_metadata.at("organ")
                     : "flower";
        g.material = scene->FindOrAddMaterial(models[m].name + "/" + mat.name,
                                              mat.base_color);
        it = by_material.emplace(material, groups[m].size()).first;
        groups[m].push_back(std::move(g));
      }
      groups[m][it->second].mesh.Append(
          model.WorldMesh(static_cast<int>(k), world));
    }
    if (groups[m].empty())
      return Status::InvalidInput("flowers[" + std::to_string(m) +
                                  "]: the model has no mesh");
  }
  for (size_t i = 0; i < layout.flowers.size(); ++i) {
    const FlowerPlacement& f = layout.flowers[i];
    if (!(f.size > 0.0) || !std::isfinite(f.size)) {
      return Status::InvalidInput("flower " + std::to_string(i) +
                                  ": size must be positive");
    }
    Transform placement;
    placement.translation = f.position;
    // FrameFrom builds a right-handed orthonormal frame: a rotation.
    placement.rotation = Eigen::Quaterniond(f.rotation).normalized();
    placement.scale = Eigen::Vector3d::Constant(f.size);
    for (size_t g = 0; g < groups[f.model].size(); ++g) {
      Group& group = groups[f.model][g];
      if (group.pool < 0) {
        group.pool = scene->AddMesh(group.mesh, group.material,
                                    models[f.model].name + "/" + group.part);
        s.stored_vertices += group.mesh.num_vertices();
        s.stored_triangles += group.mesh.num_triangles();
        ++s.templates;
      }
      SceneNode node;
      node.name =
          "flower_" + std::to_string(i) + (g == 0 ? "" : "_" + group.part);
      node.transform = placement;
      node.mesh = group.pool;
      node.organ = OrganType::kFlower;
      if (g > 0) node.string_metadata["part"] = group.part;
      node.string_metadata["pattern"] = pattern.name;
      node.string_metadata["model"] = models[f.model].name;
      node.number_metadata["order"] = f.order;
      node.number_metadata["age"] = f.age;
      node.number_metadata["level"] = f.level;
      node.number_metadata["generation"] = f.generation;
      s.vertices += group.mesh.num_vertices();
      s.triangles += group.mesh.num_triangles();
      scene->nodes.push_back(std::move(node));
    }
    ++s.flowers;
    ++s.flowers_per_model[f.model];
  }
  scene->metadata["inflorescence"] = pattern.name;
  s.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  if (summary) *summary = s;
  return Status::Ok();
}

}  // namespace inflorescence
}  // namespace plantkit
