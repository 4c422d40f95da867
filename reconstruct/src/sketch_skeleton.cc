#include "plantkit/reconstruct/sketch_skeleton.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

namespace plantkit {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Branch order a typed stroke stands at; user-defined types have none (-1).
int OrderOfType(BranchType t) {
  switch (t) {
    case BranchType::kTrunk:
      return 0;
    case BranchType::kMainBranch:
      return 1;
    case BranchType::kLateralBranch:
      return 2;
    case BranchType::kLeafClusterBranch:
      return 3;
    case BranchType::kShoot:
      return 4;
    default:
      return -1;
  }
}

struct Nearest {
  double distance = std::numeric_limits<double>::infinity();
  int stroke = -1;
  int segment = 0;  // segment index on that stroke
  double t = 0.0;   // parameter on the segment
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
};

void NearestOn(const std::vector<Eigen::Vector2d>& pts,
               int stroke,
               const Eigen::Vector2d& q,
               Nearest* best) {
  for (size_t i = 0; i + 1 < pts.size(); ++i) {
    const Eigen::Vector2d a = pts[i], ab = pts[i + 1] - pts[i];
    const double len2 = ab.squaredNorm();
    double t = len2 > 0 ? std::clamp((q - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const Eigen::Vector2d p = a + t * ab;
    const double d = (q - p).norm();
    if (d < best->distance) {
      *best = Nearest{d, stroke, static_cast<int>(i), t, p};
    }
  }
}

Eigen::Vector3d To3d(const Eigen::Vector2d& p, const Eigen::Vector2d& origin) {
  return Eigen::Vector3d(p.x() - origin.x(), 0.0, p.y() - origin.y());
}

struct Insertion {
  int segment;
  double t;
  int child;  // index into the processed strokes
};

}  // namespace

bool SketchSkeletonOptions::IsValid(std::string* error) const {
  if (!(attach_tolerance >= 0) || !std::isfinite(attach_tolerance)) {
    if (error)
      *error = "attach_tolerance must be >= 0 (0 = 3% of the sketch size)";
    return false;
  }
  return true;
}

bool LiftOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(random_share >= 0 && random_share <= 1))
    return fail("random_share must be in [0, 1]");
  if (!(random_bound_deg >= 0 && random_bound_deg <= 180))
    return fail("random_bound_deg must be in [0, 180]");
  return true;
}

Status SkeletonFromStrokes(const std::vector<SketchStroke>& input,
                           const std::string& source,
                           const SketchSkeletonOptions& options,
                           PlantGraph* graph,
                           SketchSkeletonSummary* summary) {
  std::string why;
  if (!options.IsValid(&why))
    return Status::InvalidInput("sketch skeleton options: " + why);
  if (input.empty()) return Status::InvalidInput(source + ": no strokes");
  SketchSkeletonSummary local;
  SketchSkeletonSummary* sum = summary ? summary : &local;
  *sum = SketchSkeletonSummary();

  // The trunk is the stroke typed trunk, else the first stroke.
  int trunk = -1;
  for (size_t i = 0; i < input.size(); ++i) {
    if (input[i].has_type && input[i].branch_type == BranchType::kTrunk) {
      if (trunk >= 0) {
        return Status::InvalidInput(
            source + ": " + input[i].Describe() +
            " is a second trunk (draw the trunk as one stroke; the first is " +
            input[trunk].Describe() + ")");
      }
      trunk = static_cast<int>(i);
    }
  }
  if (trunk < 0) trunk = 0;
  std::vector<int> order_of_input;  // processing order: trunk, then the rest in
                                    // document order
  order_of_input.push_back(trunk);
  for (size_t i = 0; i < input.size(); ++i)
    if (static_cast<int>(i) != trunk)
      order_of_input.push_back(static_cast<int>(i));

  double tol = options.attach_tolerance;
  if (tol == 0) {
    Eigen::Vector2d lo = input[0].points[0], hi = lo;
    for (const auto& s : input)
      for (const auto& p : s.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    tol = 0.03 * (hi - lo).norm();
  }
  sum->attach_tolerance = tol;

  std::vector<SketchStroke>
      strokes;  // in processing order, reversed where drawn tip first
  std::vector<int> order, parent;
  std::vector<BranchType> type;
  std::vector<std::vector<Insertion>> insertions;
  std::vector<Nearest> attach;
  for (int k = 0; k < static_cast<int>(order_of_input.size()); ++k) {
    SketchStroke s = input[order_of_input[k]];
    if (k == 0) {
      if (s.has_type && s.branch_type != BranchType::kTrunk) {
        return Status::InvalidInput(
            source + ": " + s.Describe() + " is the first stroke but typed " +
            ToString(s.branch_type) + "; the trunk must come first");
      }
      strokes.push_back(s);
      order.push_back(0);
      parent.push_back(-1);
      type.push_back(BranchType::kTrunk);
      insertions.emplace_back();
      attach.emplace_back();
      if (!s.has_type) ++sum->typed_by_order;
      continue;
    }
    const int own_order = s.has_type ? OrderOfType(s.branch_type) : -1;
    if (s.has_type && own_order == 0) {
      return Status::InvalidInput(source + ": " + s.Describe() +
                                  " is a second trunk");
    }
    Nearest at_start, at_end;
    for (int p = 0; p < k; ++p) {
      if (own_order >= 0 && order[p] >= own_order)
        continue;  // lower order only
      NearestOn(strokes[p].points, p, s.points.front(), &at_start);
      NearestOn(strokes[p].points, p, s.points.back(), &at_end);
    }
    Nearest use = at_start;
    if (!(at_start.distance <= tol) && at_end.distance <= tol) {
      std::reverse(s.points.begin(), s.points.end());
      use = at_end;
      ++sum->reversed_strokes;
    }
    if (!(use.distance <= tol)) {
      if (at_start.stroke < 0) {
        return Status::InvalidInput(
            source + ": " + s.Describe() +
            " has no earlier stroke of lower order to attach to");
      }
      return Status::InvalidInput(
          source + ": " + s.Describe() + " does not attach: its start is " +
          std::to_string(at_start.distance) +
          " m from the nearest earlier stroke of lower order (" +
          strokes[at_start.stroke].Describe() +
          "), beyond the attach tolerance of " + std::to_string(tol) + " m");
    }
    const int o =
        s.has_type && own_order > 0 ? own_order : order[use.stroke] + 1;
    if (!s.has_type) ++sum->typed_by_order;
    type.push_back(s.has_type ? s.branch_type : DefaultBranchTypeForOrder(o));
    order.push_back(o);
    parent.push_back(use.stroke);
    insertions[use.stroke].push_back({use.segment, use.t, k});
    insertions.emplace_back();
    attach.push_back(use);
    strokes.push_back(std::move(s));
  }

  // Build the graph stroke by stroke; bearers come first, so their insertion
  // nodes exist when a branch needs them.
  PlantGraph g;
  const Eigen::Vector2d origin = strokes[0].points.front();
  std::vector<int> child_base(strokes.size(), -1);  // node a branch is borne on
  constexpr double kEps = 1e-9;
  // [m] a stroke starting this close to its bearer starts on it (a drawing's
  // precision, far below any internode).
  constexpr double kOnBearer = 1e-4;
  for (size_t k = 0; k < strokes.size(); ++k) {
    const SketchStroke& s = strokes[k];
    const int last = static_cast<int>(s.points.size()) - 1;
    // Insertions as (point i, t in [0, 1)): t == 1 is point i + 1.
    std::vector<Insertion> ins = insertions[k];
    for (Insertion& in : ins) {
      if (in.t >= 1.0 - kEps) in.segment += 1, in.t = 0.0;
      if (in.t <= kEps) in.t = 0.0;
      if (in.segment >= last) in.segment = last, in.t = 0.0;
    }
    std::stable_sort(
        ins.begin(), ins.end(), [](const Insertion& a, const Insertion& b) {
          return a.segment != b.segment ? a.segment < b.segment : a.t < b.t;
        });
    const double radius = options.width_as_radius ? s.width / 2 : 0.0;
    int prev = -1;
    auto add = [&](const Eigen::Vector2d& p, double r) {
      const Eigen::Vector3d pos = To3d(p, origin);
      if (prev < 0 && k == 0) {
        prev = g.AddRoot(pos, r, type[k]);
      } else if (prev < 0) {
        prev = g.AddNode(child_base[k], EdgeType::kBranch, pos, r, type[k]);
      } else {
        prev = g.AddNode(prev, EdgeType::kSuccessor, pos, r, type[k]);
      }
      return prev;
    };
    Eigen::Vector2d base_point = s.points.front();
    if (k > 0) {
      const auto& bp = strokes[parent[k]].points;
      const int seg = attach[k].segment;
      base_point = bp[seg] + attach[k].t * (bp[seg + 1] - bp[seg]);
    }
    size_t next = 0;
    for (int i = 0; i <= last; ++i) {
      const Eigen::Vector2d& p = s.points[i];
      int node;
      if (k > 0 && i == 0 && (p - base_point).norm() <= kOnBearer) {
        node = child_base[k];  // drawn from the bearer itself
      } else {
        node = add(p, prev < 0 ? radius : 0.0);
      }
      for (; next < ins.size() && ins[next].segment == i && ins[next].t == 0.0;
           ++next) {
        child_base[ins[next].child] = node;
      }
      for (; next < ins.size() && ins[next].segment == i; ++next) {
        const Eigen::Vector2d q = p + ins[next].t * (s.points[i + 1] - p);
        child_base[ins[next].child] = add(q, prev < 0 ? radius : 0.0);
      }
    }
    if (k > 0 && prev < 0) {
      return Status::InvalidInput(source + ": " + s.Describe() +
                                  " has no length");
    }
  }
  std::string invalid;
  if (!g.IsValid(&invalid)) {
    return Status::Internal(
        source + ": sketch skeleton is not a valid tree: " + invalid);
  }
  sum->axes = static_cast<int>(strokes.size());
  *graph = std::move(g);
  return Status::Ok();
}

namespace {

// Deterministic across standard libraries (std::uniform_*_distribution is not).
double Uniform01(std::mt19937* rng) { return (*rng)() / 4294967296.0; }

Eigen::Vector3d AnyPerpendicular(const Eigen::Vector3d& t) {
  // The sketch plane's normal (Y) first: for a flat skeleton it is
  // perpendicular to every drawn axis.
  Eigen::Vector3d u =
      Eigen::Vector3d::UnitY() - t.dot(Eigen::Vector3d::UnitY()) * t;
  if (u.norm() < 1e-6)
    u = Eigen::Vector3d::UnitX() - t.dot(Eigen::Vector3d::UnitX()) * t;
  return u.normalized();
}

}  // namespace

Status LiftSketchSkeleton(const LiftOptions& options,
                          PlantGraph* graph,
                          LiftSummary* summary) {
  std::string why;
  if (!options.IsValid(&why))
    return Status::InvalidInput("lift options: " + why);
  LiftSummary local;
  LiftSummary* sum = summary ? summary : &local;
  *sum = LiftSummary();
  if (graph->empty()) return Status::Ok();
  const std::vector<Axis> axes = graph->Axes();
  std::vector<std::vector<int>> children(axes.size());
  int max_order = 0;
  for (size_t a = 0; a < axes.size(); ++a) {
    if (axes[a].parent_axis >= 0)
      children[axes[a].parent_axis].push_back(static_cast<int>(a));
    max_order = std::max(max_order, axes[a].order);
  }
  const std::vector<int> axis_of = graph->AxisOfNodes();
  std::mt19937 rng(options.seed);

  for (int level = 0; level <= max_order; ++level) {
    for (size_t a = 0; a < axes.size(); ++a) {
      if (axes[a].order != level || children[a].empty()) continue;
      // The bearer as a polyline: its insertion node, then its own nodes.
      std::vector<int> poly;
      if (axes[a].base_node >= 0) poly.push_back(axes[a].base_node);
      poly.insert(poly.end(), axes[a].nodes.begin(), axes[a].nodes.end());
      const int m = static_cast<int>(poly.size());
      auto P = [&](int j) { return graph->node(poly[j]).position; };
      std::vector<Eigen::Vector3d> tangent(m);
      for (int j = 0; j < m; ++j) {
        Eigen::Vector3d t = Eigen::Vector3d::Zero();
        if (j > 0 && (P(j) - P(j - 1)).norm() > 0)
          t += (P(j) - P(j - 1)).normalized();
        if (j + 1 < m && (P(j + 1) - P(j)).norm() > 0)
          t += (P(j + 1) - P(j)).normalized();
        tangent[j] =
            t.norm() > 1e-12 ? t.normalized() : Eigen::Vector3d::UnitZ();
      }
      // Parallel transport of a reference direction along the bearer.
      std::vector<Eigen::Vector3d> u(m);
      u[0] = AnyPerpendicular(tangent[0]);
      for (int j = 1; j < m; ++j) {
        const Eigen::Quaterniond q =
            Eigen::Quaterniond::FromTwoVectors(tangent[j - 1], tangent[j]);
        Eigen::Vector3d v = q * u[j - 1];
        v -= v.dot(tangent[j]) * tangent[j];
        u[j] = v.norm() > 1e-9 ? v.normalized() : AnyPerpendicular(tangent[j]);
      }
      std::vector<int> index_on_poly(graph->size(), -1);
      for (int j = 0; j < m; ++j) index_on_poly[poly[j]] = j;

      struct Branch {
        int axis, j;
        double azimuth;
      };
      std::vector<Branch> branches;
      for (int c : children[a]) {
        const int j = index_on_poly[axes[c].base_node];
        if (j < 0) continue;
        const Eigen::Vector3d base = P(j);
        // The branch's direction at its base: toward its first node at least
        // 2 % of its length away, so a first point drawn a hair off the bearer
        // does not decide the azimuth.
        double length = 0;
        Eigen::Vector3d prev_p = base;
        for (int n : axes[c].nodes) {
          length += (graph->node(n).position - prev_p).norm();
          prev_p = graph->node(n).position;
        }
        Eigen::Vector3d d = Eigen::Vector3d::Zero();
        for (int n : axes[c].nodes) {
          const Eigen::Vector3d off = graph->node(n).position - base;
          if (off.norm() > 1e-12 && off.norm() >= 0.02 * length) {
            d = off.normalized();
            break;
          }
        }
        const Eigen::Vector3d proj = d - d.dot(tangent[j]) * tangent[j];
        if (proj.norm() < 1e-9) {
          ++sum->degenerate_branches;
          continue;
        }
        const Eigen::Vector3d v = tangent[j].cross(u[j]);
        branches.push_back({c, j, std::atan2(proj.dot(v), proj.dot(u[j]))});
      }
      std::stable_sort(
          branches.begin(), branches.end(),
          [](const Branch& x, const Branch& y) { return x.j < y.j; });
      const int n = static_cast<int>(branches.size());
      if (n == 0) continue;
      std::vector<double> jitter(n, 0.0);
      // share x N rounded stochastically (seeded): floor or ceil, with the
      // fraction as the chance of ceil, so a bearer of 5 branches still gets a
      // turned branch half the time instead of never.
      const double wanted = options.random_share * n;
      int random_count = static_cast<int>(std::floor(wanted + 1e-9));
      if (wanted - random_count > 1e-9 &&
          Uniform01(&rng) < wanted - random_count)
        ++random_count;
      if (random_count > 0 && options.random_bound_deg > 0) {
        std::vector<int> idx(n);
        for (int i = 0; i < n; ++i) idx[i] = i;
        for (int i = n - 1; i > 0; --i) {  // Fisher-Yates, portable
          const int r = static_cast<int>(Uniform01(&rng) * (i + 1));
          std::swap(idx[i], idx[std::min(r, i)]);
        }
        for (int i = 0; i < random_count; ++i) {
          jitter[idx[i]] =
              (2 * Uniform01(&rng) - 1) * options.random_bound_deg * kPi / 180;
        }
        sum->randomized_branches += random_count;
      }
      const double first =
          options.keep_first_azimuth ? branches[0].azimuth : 0.0;
      for (int i = 0; i < n; ++i) {
        const double target = first + 2 * kPi * i / n + jitter[i];
        const double delta = target - branches[i].azimuth;
        if (std::abs(std::remainder(delta, 2 * kPi)) < 1e-12) continue;
        const Eigen::Vector3d base = P(branches[i].j);
        const Eigen::Matrix3d R =
            Eigen::AngleAxisd(delta, tangent[branches[i].j]).toRotationMatrix();
        // The branch's whole subtree turns with it (iterative walk).
        std::vector<int> stack{axes[branches[i].axis].nodes.front()};
        while (!stack.empty()) {
          const int node = stack.back();
          stack.pop_back();
          PlantNode& pn = graph->mutable_node(node);
          pn.position = base + R * (pn.position - base);
          for (int ch : graph->Children(node)) stack.push_back(ch);
        }
        ++sum->rotated_branches;
      }
    }
  }
  (void)axis_of;
  return Status::Ok();
}

}  // namespace plantkit
