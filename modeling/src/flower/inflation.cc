// The only flower file that includes CGAL (kept out of every header).
#include "plantkit/modeling/flower/inflation.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>

#include "mesh_util.h"

namespace plantkit {
namespace flower {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<int, Kernel>;
using FaceBase = CGAL::Constrained_triangulation_face_base_2<Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
using Cdt =
    CGAL::Constrained_Delaunay_triangulation_2<Kernel,
                                               Tds,
                                               CGAL::Exact_predicates_tag>;

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

bool SegmentsCross(const Eigen::Vector2d& a,
                   const Eigen::Vector2d& b,
                   const Eigen::Vector2d& c,
                   const Eigen::Vector2d& d) {
  const double d1 = Cross(b - a, c - a), d2 = Cross(b - a, d - a);
  const double d3 = Cross(d - c, a - c), d4 = Cross(d - c, b - c);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) &&
      ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) {
    return true;
  }
  auto on = [](const Eigen::Vector2d& p, const Eigen::Vector2d& q,
               const Eigen::Vector2d& r, double cr) {
    return cr == 0.0 && std::min(p.x(), q.x()) <= r.x() &&
           r.x() <= std::max(p.x(), q.x()) && std::min(p.y(), q.y()) <= r.y() &&
           r.y() <= std::max(p.y(), q.y());
  };
  return on(a, b, c, d1) || on(a, b, d, d2) || on(c, d, a, d3) ||
         on(c, d, b, d4);
}

bool Inside(const std::vector<Eigen::Vector2d>& poly,
            const Eigen::Vector2d& p) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      in = !in;
    }
  }
  return in;
}

double SegmentDistance(const Eigen::Vector2d& p,
                       const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b,
                       double* t_out) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  double t = len2 > 0.0 ? (p - a).dot(ab) / len2 : 0.0;
  t = std::min(1.0, std::max(0.0, t));
  if (t_out) *t_out = t;
  return (p - (a + t * ab)).norm();
}

struct SpinePoint {
  Eigen::Vector2d p;
  double height;
};

}  // namespace

bool InflationOptions::IsValid(std::string* error) const {
  if (subdivisions < 0 || subdivisions > 4) {
    if (error)
      *error = "subdivisions: " + std::to_string(subdivisions) +
               " (must be in [0, 4])";
    return false;
  }
  if (!(thickness > 0.0 && thickness <= 10.0)) {
    if (error) *error = "thickness: must be in (0, 10]";
    return false;
  }
  return true;
}

Status InflateOutline(const std::vector<Eigen::Vector2d>& outline_in,
                      const InflationOptions& options,
                      TriangleMesh* mesh,
                      InflationSummary* summary) {
  std::string error;
  if (!options.IsValid(&error))
    return Status::InvalidInput("inflation options: " + error);
  std::vector<Eigen::Vector2d> poly;
  for (const Eigen::Vector2d& p : outline_in) {
    if (!p.allFinite())
      return Status::InvalidInput("outline: non-finite point");
    if (poly.empty() || (p - poly.back()).norm() > 0.0) poly.push_back(p);
  }
  while (poly.size() > 1 && poly.front() == poly.back()) poly.pop_back();
  if (poly.size() < 3)
    return Status::InvalidInput("outline: fewer than 3 distinct points");
  if (poly.size() > 20000)
    return Status::InvalidInput("outline: more than 20000 points");
  double area = 0.0;
  for (size_t i = 0; i < poly.size(); ++i)
    area += Cross(poly[i], poly[(i + 1) % poly.size()]);
  if (std::abs(area) <= 1e-18) return Status::InvalidInput("outline: no area");
  if (area < 0.0) std::reverse(poly.begin(), poly.end());
  const size_t n = poly.size();
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      if (j == i || (j + 1) % n == i || (i + 1) % n == j) continue;
      if (SegmentsCross(poly[i], poly[(i + 1) % n], poly[j],
                        poly[(j + 1) % n])) {
        return Status::InvalidInput("outline: edges " + std::to_string(i) +
                                    " and " + std::to_string(j) +
                                    " cross (not a simple polygon)");
      }
    }
  }

  // Constrained Delaunay triangulation of the outline.
  Cdt cdt;
  std::vector<Cdt::Vertex_handle> handles(n);
  for (size_t i = 0; i < n; ++i) {
    handles[i] = cdt.insert(Cdt::Point(poly[i].x(), poly[i].y()));
    handles[i]->info() = static_cast<int>(i);
  }
  for (size_t i = 0; i < n; ++i)
    cdt.insert_constraint(handles[i], handles[(i + 1) % n]);
  if (cdt.number_of_vertices() != n) {
    return Status::InvalidInput("outline: points coincide after triangulation");
  }

  InflationSummary local;
  local.outline_points = static_cast<int>(n);
  std::vector<std::array<int, 3>> tris;
  std::vector<SpinePoint> spine;  // nodes
  std::vector<std::pair<int, int>> spine_edges;
  std::map<std::pair<int, int>, int> edge_node;  // internal edge -> spine node
  auto edge_key = [](int a, int b) {
    return std::make_pair(std::min(a, b), std::max(a, b));
  };
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    const Eigen::Vector2d a = poly[f->vertex(0)->info()];
    const Eigen::Vector2d b = poly[f->vertex(1)->info()];
    const Eigen::Vector2d c = poly[f->vertex(2)->info()];
    if (!Inside(poly, (a + b + c) / 3.0)) continue;
    std::array<int, 3> t{f->vertex(0)->info(), f->vertex(1)->info(),
                         f->vertex(2)->info()};
    if (Cross(b - a, c - a) < 0.0) std::swap(t[1], t[2]);
    tris.push_back(t);
    // Internal edges of this face (edge i is opposite vertex i).
    std::vector<int> nodes;
    for (int i = 0; i < 3; ++i) {
      if (cdt.is_constrained(Cdt::Edge(f, i))) continue;
      const int u = f->vertex(cdt.cw(i))->info(),
                v = f->vertex(cdt.ccw(i))->info();
      const auto key = edge_key(u, v);
      auto it = edge_node.find(key);
      if (it == edge_node.end()) {
        it = edge_node.emplace(key, static_cast<int>(spine.size())).first;
        spine.push_back(
            {0.5 * (poly[u] + poly[v]), 0.5 * (poly[u] - poly[v]).norm()});
      }
      nodes.push_back(it->second);
    }
    if (nodes.size() == 1) {
      ++local.terminal;
    } else if (nodes.size() == 2) {
      ++local.sleeve;
      spine_edges.emplace_back(nodes[0], nodes[1]);
    } else {
      // Junction (or a lone triangle): its centroid joins the axis.
      const Eigen::Vector2d g = (a + b + c) / 3.0;
      const double h = ((g - a).norm() + (g - b).norm() + (g - c).norm()) / 3.0;
      const int center = static_cast<int>(spine.size());
      spine.push_back({g, h});
      for (int node : nodes) spine_edges.emplace_back(center, node);
      if (nodes.empty())
        ++local.terminal;
      else
        ++local.junction;
    }
  }
  if (tris.empty())
    return Status::InvalidInput("outline: no triangle inside the outline");
  local.triangles_2d = static_cast<int>(tris.size());
  local.spine_points = static_cast<int>(spine.size());

  // Refine by 1-to-4 splits; vertices created on outline edges stay boundary.
  std::vector<Eigen::Vector2d> verts(poly.begin(), poly.end());
  std::vector<char> boundary(n, 1);
  std::map<std::pair<int, int>, char> outline_edge;
  for (size_t i = 0; i < n; ++i) outline_edge[edge_key(i, (i + 1) % n)] = 1;
  for (int level = 0; level < options.subdivisions; ++level) {
    std::map<std::pair<int, int>, int> mid;
    std::map<std::pair<int, int>, char> next_outline;
    std::vector<std::array<int, 3>> next;
    auto midpoint = [&](int a, int b) {
      const auto key = edge_key(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      const int m = static_cast<int>(verts.size());
      verts.push_back(0.5 * (verts[a] + verts[b]));
      const bool on_outline = outline_edge.count(key) > 0;
      boundary.push_back(on_outline ? 1 : 0);
      if (on_outline) {
        next_outline[edge_key(a, m)] = 1;
        next_outline[edge_key(m, b)] = 1;
      }
      mid.emplace(key, m);
      return m;
    };
    for (const auto& t : tris) {
      const int ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]),
                ca = midpoint(t[2], t[0]);
      next.push_back({t[0], ab, ca});
      next.push_back({ab, t[1], bc});
      next.push_back({ca, bc, t[2]});
      next.push_back({ab, bc, ca});
    }
    tris.swap(next);
    outline_edge.swap(next_outline);
  }

  // An inside edge between two outline vertices would stay at z = 0 on both
  // sides and pinch the surface: split it at its midpoint (which is inflated).
  {
    std::map<std::pair<int, int>, int> mid;
    auto pinched = [&](int a, int b) {
      return boundary[a] && boundary[b] && !outline_edge.count(edge_key(a, b));
    };
    auto midpoint = [&](int a, int b) {
      const auto key = edge_key(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      const int m = static_cast<int>(verts.size());
      verts.push_back(0.5 * (verts[a] + verts[b]));
      boundary.push_back(0);
      mid.emplace(key, m);
      return m;
    };
    std::vector<std::array<int, 3>> next;
    for (const auto& t : tris) {
      int split[3];
      int count = 0;
      for (int k = 0; k < 3; ++k) {
        const int a = t[k], b = t[(k + 1) % 3];
        split[k] = pinched(a, b) ? midpoint(a, b) : -1;
        count += split[k] >= 0;
      }
      if (count == 0) {
        next.push_back(t);
        continue;
      }
      // Fan from the centroid-free split: connect each split midpoint to the
      // opposite corner; for several splits use the 1-to-4 pattern on
      // missing midpoints replaced by the corners.
      if (count == 1) {
        const int k = split[0] >= 0 ? 0 : split[1] >= 0 ? 1 : 2;
        const int a = t[k], b = t[(k + 1) % 3], c = t[(k + 2) % 3],
                  m = split[k];
        next.push_back({a, m, c});
        next.push_back({m, b, c});
      } else {
        // Centre vertex (inflated) joined to every corner and midpoint.
        const int g = static_cast<int>(verts.size());
        verts.push_back((verts[t[0]] + verts[t[1]] + verts[t[2]]) / 3.0);
        boundary.push_back(0);
        for (int k = 0; k < 3; ++k) {
          const int a = t[k], b = t[(k + 1) % 3];
          if (split[k] >= 0) {
            next.push_back({a, split[k], g});
            next.push_back({split[k], b, g});
          } else {
            next.push_back({a, b, g});
          }
        }
      }
    }
    tris.swap(next);
  }

  // Elevation: quarter ellipse from the spine (height h) to the outline (0).
  std::vector<double> z(verts.size(), 0.0);
  for (size_t v = 0; v < verts.size(); ++v) {
    if (boundary[v]) continue;
    const Eigen::Vector2d& p = verts[v];
    double ds = std::numeric_limits<double>::infinity(), h = 0.0;
    if (spine_edges.empty()) {
      for (const SpinePoint& s : spine) {
        const double d = (p - s.p).norm();
        if (d < ds) ds = d, h = s.height;
      }
    } else {
      for (const auto& e : spine_edges) {
        double t;
        const double d =
            SegmentDistance(p, spine[e.first].p, spine[e.second].p, &t);
        if (d < ds)
          ds = d,
          h = (1.0 - t) * spine[e.first].height + t * spine[e.second].height;
      }
    }
    double db = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < n; ++i)
      db =
          std::min(db, SegmentDistance(p, poly[i], poly[(i + 1) % n], nullptr));
    const double t = ds + db > 0.0 ? ds / (ds + db) : 0.0;
    z[v] = options.thickness * h * std::sqrt(std::max(0.0, 1.0 - t * t));
  }

  // Front (+z) and back (-z); boundary vertices shared.
  TriangleMesh out;
  std::vector<std::uint32_t> back(verts.size());
  Eigen::Vector2d lo = poly[0], hi = poly[0];
  for (const Eigen::Vector2d& p : poly)
    lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Eigen::Vector2d extent =
      (hi - lo).cwiseMax(Eigen::Vector2d::Constant(1e-12));
  for (size_t v = 0; v < verts.size(); ++v) {
    out.positions.emplace_back(verts[v].x(), verts[v].y(), z[v]);
    const Eigen::Vector2d uv = (verts[v] - lo).cwiseQuotient(extent);
    out.uvs.emplace_back(0.5f * static_cast<float>(uv.x()),
                         static_cast<float>(uv.y()));
  }
  for (size_t v = 0; v < verts.size(); ++v) {
    if (boundary[v]) {
      back[v] = static_cast<std::uint32_t>(v);
      continue;
    }
    back[v] = static_cast<std::uint32_t>(out.positions.size());
    out.positions.emplace_back(verts[v].x(), verts[v].y(), -z[v]);
    const Eigen::Vector2d uv = (verts[v] - lo).cwiseQuotient(extent);
    out.uvs.emplace_back(0.5f + 0.5f * static_cast<float>(uv.x()),
                         static_cast<float>(uv.y()));
  }
  for (const auto& t : tris) {
    out.indices.insert(out.indices.end(), {static_cast<std::uint32_t>(t[0]),
                                           static_cast<std::uint32_t>(t[1]),
                                           static_cast<std::uint32_t>(t[2])});
    out.indices.insert(out.indices.end(), {back[t[0]], back[t[2]], back[t[1]]});
  }
  internal::ComputeNormals(&out);
  *mesh = std::move(out);
  if (summary) *summary = local;
  return Status::Ok();
}

}  // namespace flower
}  // namespace plantkit
