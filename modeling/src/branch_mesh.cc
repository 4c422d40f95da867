#include "plantkit/modeling/branch_mesh.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "plantkit/data_formats/check.h"
#include "plantkit/modeling/bspline_curve.h"
#include "plantkit/modeling/pipe_model_radii.h"
#include "plantkit/modeling/rotation_minimizing_frames.h"

namespace plantkit {

static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float),
              "TriangleMesh positions are written as packed floats");
static_assert(sizeof(Eigen::Vector2f) == 2 * sizeof(float),
              "TriangleMesh uvs are written as packed floats");

const char* ToString(BranchPosture posture) {
  return posture == BranchPosture::kBend ? "bend" : "straight";
}

bool FromString(const std::string& name, BranchPosture* posture) {
  if (name == "bend") {
    *posture = BranchPosture::kBend;
  } else if (name == "straight") {
    *posture = BranchPosture::kStraight;
  } else {
    return false;
  }
  return true;
}

const char* ToString(TipPosture tip) {
  return tip == TipPosture::kOblique ? "oblique" : "cuspidal";
}

bool FromString(const std::string& name, TipPosture* tip) {
  if (name == "oblique") {
    *tip = TipPosture::kOblique;
  } else if (name == "cuspidal") {
    *tip = TipPosture::kCuspidal;
  } else {
    return false;
  }
  return true;
}

bool BranchMeshOptions::IsValid(std::string* error) const {
  std::ostringstream why;
  // Upper bounds keep the per-axis vertex counts far from 32-bit indices.
  if (vertical_division < 1 || vertical_division > 1000) {
    why << "vertical_division = " << vertical_division
        << " (must be in [1, 1000])";
  } else if (horizon_division < 3 || horizon_division > 1000) {
    why << "horizon_division = " << horizon_division
        << " (must be in [3, 1000])";
  } else if (!(convex_ratio >= 0.0 && convex_ratio <= 1.0)) {
    why << "convex_ratio = " << convex_ratio << " (must be in [0, 1])";
  } else if (!(tip_cut_angle_deg >= 0.0 && tip_cut_angle_deg < 80.0)) {
    why << "tip_cut_angle_deg = " << tip_cut_angle_deg
        << " (must be in [0, 80))";
  }
  if (why.str().empty()) return true;
  if (error) *error = why.str();
  return false;
}

Status BranchMeshOptionsFromSpecies(const SpeciesParameters& species,
                                    BranchMeshOptions* options) {
  BranchMeshOptions out = *options;
  auto bad = [&](const std::string& key, const std::string& what) {
    return Status::InvalidInput("species '" + species.name +
                                "': field 'meshing/" + key + "': " + what);
  };
  for (const auto& [key, value] : species.meshing_strings) {
    if (key == "posture") {
      if (!FromString(value, &out.posture))
        return bad(key, "'" + value + "' (must be bend or straight)");
    } else if (key == "tip") {
      if (!FromString(value, &out.tip))
        return bad(key, "'" + value + "' (must be oblique or cuspidal)");
    } else if (key == "vertical_division" || key == "horizon_division" ||
               key == "convex_ratio" || key == "tip_cut_angle_deg" ||
               key == "cap_trunk_base" || key == "merged" ||
               key == "texture_coordinates" || key == "fill_missing_radii") {
      return bad(key, "'" + value + "' must be a number or boolean");
    }
  }
  for (const auto& [key, value] : species.meshing) {
    auto as_int = [&](int* field) {
      if (!(std::isfinite(value) && value == std::floor(value) &&
            std::abs(value) < 1e6))
        return false;
      *field = static_cast<int>(value);
      return true;
    };
    auto as_bool = [&](bool* field) {
      if (value != 0.0 && value != 1.0) return false;
      *field = value != 0.0;
      return true;
    };
    std::ostringstream v;
    v << value;
    if (key == "vertical_division") {
      if (!as_int(&out.vertical_division))
        return bad(key, v.str() + " (must be an integer)");
    } else if (key == "horizon_division") {
      if (!as_int(&out.horizon_division))
        return bad(key, v.str() + " (must be an integer)");
    } else if (key == "convex_ratio") {
      out.convex_ratio = value;
    } else if (key == "tip_cut_angle_deg") {
      out.tip_cut_angle_deg = value;
    } else if (key == "cap_trunk_base") {
      if (!as_bool(&out.cap_trunk_base))
        return bad(key, v.str() + " (must be a boolean)");
    } else if (key == "merged") {
      if (!as_bool(&out.merged))
        return bad(key, v.str() + " (must be a boolean)");
    } else if (key == "texture_coordinates") {
      if (!as_bool(&out.texture_coordinates))
        return bad(key, v.str() + " (must be a boolean)");
    } else if (key == "fill_missing_radii") {
      if (!as_bool(&out.fill_missing_radii))
        return bad(key, v.str() + " (must be a boolean)");
    } else if (key == "posture" || key == "tip") {
      return bad(key, v.str() + " (must be a string)");
    }
  }
  std::string error;
  if (!out.IsValid(&error)) {
    // The message starts with the field name.
    const std::string field = error.substr(0, error.find(' '));
    return bad(field, error);
  }
  *options = std::move(out);
  return Status::Ok();
}

std::string BranchMeshSummary::BriefReport() const {
  std::ostringstream out;
  out << "branch mesh: " << num_meshed_axes << " of " << num_axes
      << " axes meshed, " << num_vertices << " vertices, " << num_triangles
      << " triangles, " << num_scene_nodes << " scene nodes";
  if (num_radii_filled > 0)
    out << ", " << num_radii_filled << " radii from the pipe model";
  if (cancelled) out << ", CANCELLED";
  return out.str();
}

long long BranchTubeTriangleCount(const BranchMeshOptions& options,
                                  int num_internodes,
                                  bool base_cap) {
  PLANTKIT_CHECK(num_internodes >= 1)
      << "num_internodes = " << num_internodes << " (must be >= 1)";
  const long long h = options.horizon_division;
  const long long rings =
      static_cast<long long>(num_internodes) * options.vertical_division + 1;
  long long n = options.tip == TipPosture::kOblique ? 2 * h * (rings - 1) + h
                                                    : 2 * h * (rings - 2) + h;
  if (base_cap) n += h;
  return n;
}

namespace {

constexpr double kBulgeHalfWidth = 0.25;  // internode fraction
constexpr double kPi = 3.14159265358979323846;

// One cross-section of a tube, in the plantkit frame.
struct Ring {
  Eigen::Vector3d center;
  Eigen::Vector3d tangent;
  Eigen::Vector3d normal;  // rotation minimizing; binormal = tangent x normal
  double radius;           // [m]
  double radius_slope;     // dr/ds, s the arc length
  double arc;              // [m] arc length from the axis base
};

// Geometry of one axis before it is written: its rings and caps.
struct AxisTube {
  int num_rings = 0;  // including the tip ring (the apex when cuspidal)
  bool base_cap = false;
  bool cuspidal = false;
  double tip_tan = 0.0;  // tangent of the effective oblique cut angle
  long long num_vertices = 0;
  long long num_triangles = 0;
};

// Scratch reused across axes so the per-axis work does not allocate once warm.
struct Workspace {
  std::vector<Eigen::Vector3d> points;
  std::vector<double> radii;
  std::vector<Ring> rings;
  BSplineCurve curve;
  std::vector<float> cos_table;
  std::vector<float> sin_table;
};

// Asks the kernel to back a large, not yet touched buffer with huge pages: the
// first touch of a fresh 4 KiB page costs microseconds on virtual machines
// (16 us measured on the 2-core development VM), which dominated meshing into
// a merged mesh. Advice only; failure changes nothing.
template <typename T>
void ReserveWithHugePages(std::vector<T>* v, size_t n) {
  v->reserve(n);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr uintptr_t kHuge = uintptr_t{2} << 20;
  const uintptr_t begin = reinterpret_cast<uintptr_t>(v->data());
  const uintptr_t end = begin + v->capacity() * sizeof(T);
  const uintptr_t first = (begin + kHuge - 1) & ~(kHuge - 1);
  const uintptr_t last = end & ~(kHuge - 1);
  if (last > first) {
    madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
  }
#endif
  v->resize(n);
}

double Bulge(double d) {
  if (d >= kBulgeHalfWidth) return 0.0;
  return 0.5 * (1.0 + std::cos(kPi * d / kBulgeHalfWidth));
}

double BulgeDerivative(double d) {
  if (d >= kBulgeHalfWidth) return 0.0;
  return -0.5 * kPi / kBulgeHalfWidth * std::sin(kPi * d / kBulgeHalfWidth);
}

// Samples the curve of one axis into ws->rings. ws->points and ws->radii hold
// the deduplicated points (>= 2). Returns the tube's counts.
AxisTube SampleAxis(const BranchMeshOptions& options,
                    bool base_cap,
                    Workspace* ws) {
  const int m = static_cast<int>(ws->points.size());
  const int vd = options.vertical_division;
  BSplineCurve& curve = ws->curve;
  curve.Interpolate(ws->points,
                    options.posture == BranchPosture::kBend ? 3 : 1);
  const bool cuspidal = options.tip == TipPosture::kCuspidal;
  const double c = options.convex_ratio;
  const int num_rings = (m - 1) * vd + 1;
  ws->rings.resize(num_rings);
  int ring = 0;
  for (int k = 0; k < m - 1; ++k) {
    const double t0 = curve.parameter(k);
    const double dt = curve.parameter(k + 1) - t0;
    const bool last_internode = k == m - 2;
    const bool bulge_k = c > 0.0 && k >= 1;
    const bool bulge_k1 = c > 0.0 && k + 1 <= m - 2;
    const double r0 = ws->radii[k];
    const double r1 = (cuspidal && last_internode) ? 0.0 : ws->radii[k + 1];
    const int j_end = last_internode ? vd : vd - 1;
    for (int j = 0; j <= j_end; ++j) {
      const double s = static_cast<double>(j) / vd;
      Ring& g = ws->rings[ring++];
      Eigen::Vector3d d;
      curve.Evaluate(t0 + dt * s, &g.center, &d);
      const double speed = d.norm();
      if (speed > 1e-12) {
        g.tangent = d / speed;
      } else {
        g.tangent = curve.Tangent(t0 + dt * s);
      }
      // Linear radius between the nodes times the bulge factor, and its
      // derivative with respect to the internode fraction s.
      const double r_lin = r0 + (r1 - r0) * s;
      double f = 1.0;
      double df = 0.0;
      if (bulge_k) {
        f += c * Bulge(s);
        df += c * BulgeDerivative(s);
      }
      if (bulge_k1) {
        f += c * Bulge(1.0 - s);
        df -= c * BulgeDerivative(1.0 - s);
      }
      g.radius = r_lin * f;
      const double dr_ds = (r1 - r0) * f + r_lin * df;
      const double ds_arc = speed * dt;  // d(arc length) / d(s)
      g.radius_slope = ds_arc > 1e-15 ? dr_ds / ds_arc : 0.0;
    }
  }
  // Frames and arc length.
  Eigen::Vector3d normal = AnyPerpendicular(ws->rings[0].tangent);
  ws->rings[0].normal = normal;
  ws->rings[0].arc = 0.0;
  for (int i = 1; i < num_rings; ++i) {
    Ring& a = ws->rings[i - 1];
    Ring& b = ws->rings[i];
    b.normal = DoubleReflectionStep(a.center, a.tangent, a.normal, b.center,
                                    b.tangent);
    b.arc = a.arc + (b.center - a.center).norm();
  }

  AxisTube tube;
  tube.num_rings = num_rings;
  tube.base_cap = base_cap;
  tube.cuspidal = cuspidal;
  const long long h = options.horizon_division;
  if (!cuspidal) {
    const Ring& tip = ws->rings[num_rings - 1];
    const double spacing =
        (tip.center - ws->rings[num_rings - 2].center).norm();
    double tan_cut = std::tan(options.tip_cut_angle_deg * kPi / 180.0);
    if (tip.radius > 0.0)
      tan_cut = std::min(tan_cut, 0.5 * spacing / tip.radius);
    tube.tip_tan = tan_cut;
    tube.num_vertices = num_rings * (h + 1) + (1 + h);
  } else {
    tube.num_vertices = (num_rings - 1) * (h + 1) + h;
  }
  if (base_cap) tube.num_vertices += 1 + h;
  tube.num_triangles = BranchTubeTriangleCount(options, m - 1, base_cap);
  return tube;
}

// Output cursors into a mesh whose buffers are already sized.
struct MeshWriter {
  float* pos;
  float* nrm;
  float* uv;  // nullptr when no texture coordinates
  std::uint32_t* idx;
  std::uint32_t next_vertex;  // index of the next vertex written
};

inline void PutVertex(MeshWriter* w,
                      float px,
                      float py,
                      float pz,
                      float nx,
                      float ny,
                      float nz,
                      float u,
                      float v) {
  w->pos[0] = px;
  w->pos[1] = py;
  w->pos[2] = pz;
  w->pos += 3;
  w->nrm[0] = nx;
  w->nrm[1] = ny;
  w->nrm[2] = nz;
  w->nrm += 3;
  if (w->uv) {
    w->uv[0] = u;
    w->uv[1] = v;
    w->uv += 2;
  }
  ++w->next_vertex;
}

inline void PutTriangle(MeshWriter* w,
                        std::uint32_t a,
                        std::uint32_t b,
                        std::uint32_t c) {
  w->idx[0] = a;
  w->idx[1] = b;
  w->idx[2] = c;
  w->idx += 3;
}

// Writes the tube sampled in ws->rings. v_scale maps arc length to v.
void WriteTube(const AxisTube& tube,
               const Workspace& ws,
               int h,
               double v_scale,
               MeshWriter* w) {
  const float* cs = ws.cos_table.data();
  const float* sn = ws.sin_table.data();
  const int side_rings = tube.cuspidal ? tube.num_rings - 1 : tube.num_rings;
  const float inv_h = 1.0f / static_cast<float>(h);

  // Base cap (trunk): centre then h rim vertices, normal -T, seen from below.
  if (tube.base_cap) {
    const Ring& g = ws.rings[0];
    const Eigen::Vector3f c = g.center.cast<float>();
    const Eigen::Vector3f t = g.tangent.cast<float>();
    const Eigen::Vector3f n = g.normal.cast<float>();
    const Eigen::Vector3f b = g.tangent.cross(g.normal).cast<float>();
    const float r = static_cast<float>(g.radius);
    const std::uint32_t center = w->next_vertex;
    PutVertex(w, c.x(), c.y(), c.z(), -t.x(), -t.y(), -t.z(), 0.5f, 0.0f);
    for (int j = 0; j < h; ++j) {
      const Eigen::Vector3f d = cs[j] * n + sn[j] * b;
      PutVertex(w, c.x() + r * d.x(), c.y() + r * d.y(), c.z() + r * d.z(),
                -t.x(), -t.y(), -t.z(), j * inv_h, 0.0f);
    }
    for (int j = 0; j < h; ++j) {
      const std::uint32_t a = center + 1 + j;
      const std::uint32_t next = center + 1 + (j + 1) % h;
      PutTriangle(w, center, next, a);
    }
  }

  // Side rings: h + 1 vertices each (the seam is duplicated for u = 1).
  const std::uint32_t first_ring = w->next_vertex;
  const int last = tube.num_rings - 1;
  for (int i = 0; i < side_rings; ++i) {
    const Ring& g = ws.rings[i];
    const float cx = static_cast<float>(g.center.x());
    const float cy = static_cast<float>(g.center.y());
    const float cz = static_cast<float>(g.center.z());
    const Eigen::Vector3d bd = g.tangent.cross(g.normal);
    const float nx = static_cast<float>(g.normal.x());
    const float ny = static_cast<float>(g.normal.y());
    const float nz = static_cast<float>(g.normal.z());
    const float bx = static_cast<float>(bd.x());
    const float by = static_cast<float>(bd.y());
    const float bz = static_cast<float>(bd.z());
    const float r = static_cast<float>(g.radius);
    const float rp = static_cast<float>(g.radius_slope);
    // Normal of the swept tube: (dir - r' T) / sqrt(1 + r'^2).
    const float inv = 1.0f / std::sqrt(1.0f + rp * rp);
    const float tx = static_cast<float>(g.tangent.x());
    const float ty = static_cast<float>(g.tangent.y());
    const float tz = static_cast<float>(g.tangent.z());
    const float ntx = -rp * tx;
    const float nty = -rp * ty;
    const float ntz = -rp * tz;
    // The oblique cut moves the tip ring's points along T by r tan cosθ.
    const float cut = (i == last && !tube.cuspidal)
                          ? static_cast<float>(tube.tip_tan) * r
                          : 0.0f;
    const float v = static_cast<float>(g.arc * v_scale);
    float* pos = w->pos;
    float* nrm = w->nrm;
    for (int j = 0; j <= h; ++j) {
      const float dx = cs[j] * nx + sn[j] * bx;
      const float dy = cs[j] * ny + sn[j] * by;
      const float dz = cs[j] * nz + sn[j] * bz;
      const float ct = cut * cs[j];
      pos[0] = cx + r * dx + ct * tx;
      pos[1] = cy + r * dy + ct * ty;
      pos[2] = cz + r * dz + ct * tz;
      nrm[0] = (dx + ntx) * inv;
      nrm[1] = (dy + nty) * inv;
      nrm[2] = (dz + ntz) * inv;
      pos += 3;
      nrm += 3;
    }
    w->pos = pos;
    w->nrm = nrm;
    if (w->uv) {
      float* uv = w->uv;
      for (int j = 0; j <= h; ++j) {
        uv[0] = j * inv_h;
        uv[1] = v;
        uv += 2;
      }
      w->uv = uv;
    }
    w->next_vertex += h + 1;
  }
  {
    const std::uint32_t stride = h + 1;
    std::uint32_t* idx = w->idx;
    for (int i = 0; i + 1 < side_rings; ++i) {
      const std::uint32_t row = first_ring + i * stride;
      for (int j = 0; j < h; ++j) {
        const std::uint32_t v00 = row + j;
        const std::uint32_t v01 = v00 + 1;
        const std::uint32_t v10 = v00 + stride;
        const std::uint32_t v11 = v10 + 1;
        idx[0] = v00;
        idx[1] = v01;
        idx[2] = v11;
        idx[3] = v00;
        idx[4] = v11;
        idx[5] = v10;
        idx += 6;
      }
    }
    w->idx = idx;
  }

  const Ring& tip = ws.rings[last];
  const float v_tip = static_cast<float>(tip.arc * v_scale);
  if (tube.cuspidal) {
    // Apex: one vertex per side face so each carries its face's cone normal.
    const Ring& g = ws.rings[last - 1];
    const Eigen::Vector3d bd = g.tangent.cross(g.normal);
    const double rp = g.radius_slope;
    const double inv = 1.0 / std::sqrt(1.0 + rp * rp);
    const std::uint32_t ring = first_ring + (side_rings - 1) * (h + 1);
    const std::uint32_t apex = w->next_vertex;
    for (int j = 0; j < h; ++j) {
      const double a = 2.0 * kPi * (j + 0.5) / h;
      const Eigen::Vector3d n =
          (std::cos(a) * g.normal + std::sin(a) * bd - rp * g.tangent) * inv;
      PutVertex(w, static_cast<float>(tip.center.x()),
                static_cast<float>(tip.center.y()),
                static_cast<float>(tip.center.z()), static_cast<float>(n.x()),
                static_cast<float>(n.y()), static_cast<float>(n.z()),
                (j + 0.5f) * inv_h, v_tip);
    }
    for (int j = 0; j < h; ++j) {
      PutTriangle(w, ring + j, ring + j + 1, apex + j);
    }
  } else {
    // Oblique cap: plane through the tip centre with normal T - tan N.
    const Eigen::Vector3d nd =
        (tip.tangent - tube.tip_tan * tip.normal).normalized();
    const Eigen::Vector3f n = nd.cast<float>();
    const std::uint32_t center = w->next_vertex;
    PutVertex(w, static_cast<float>(tip.center.x()),
              static_cast<float>(tip.center.y()),
              static_cast<float>(tip.center.z()), n.x(), n.y(), n.z(), 0.5f,
              v_tip);
    // Rim: copies of the tip ring's positions with the flat cap normal.
    const float* rim = w->pos - 3 * (1 + (h + 1));  // start of the tip ring
    for (int j = 0; j < h; ++j) {
      PutVertex(w, rim[3 * j], rim[3 * j + 1], rim[3 * j + 2], n.x(), n.y(),
                n.z(), j * inv_h, v_tip);
    }
    for (int j = 0; j < h; ++j) {
      PutTriangle(w, center, center + 1 + j, center + 1 + (j + 1) % h);
    }
  }
}

// Collects the deduplicated points and radii of an axis into ws. Returns false
// when fewer than two distinct points remain.
bool GatherAxisPoints(const PlantGraph& plant,
                      const Axis& axis,
                      Workspace* ws) {
  ws->points.clear();
  ws->radii.clear();
  auto add = [&](const Eigen::Vector3d& p, double r) {
    if (!ws->points.empty() && (p - ws->points.back()).norm() <= 1e-9) return;
    ws->points.push_back(p);
    ws->radii.push_back(r);
  };
  const double first_radius = plant.node(axis.nodes.front()).radius;
  if (axis.base_node >= 0)
    add(plant.node(axis.base_node).position, first_radius);
  for (int k : axis.nodes) {
    const PlantNode& n = plant.node(k);
    add(n.position, n.radius);
  }
  return ws->points.size() >= 2;
}

}  // namespace

Status BuildBranchMesh(const PlantGraph& input,
                       const SpeciesParameters& species,
                       const BranchMeshOptions& options,
                       Scene* scene,
                       BranchMeshSummary* summary) {
  const auto start = std::chrono::steady_clock::now();
  PLANTKIT_CHECK(scene != nullptr) << "scene is null";
  BranchMeshSummary local_summary;
  BranchMeshSummary& sum = summary ? *summary : local_summary;
  sum = BranchMeshSummary();
  std::string error;
  if (!options.IsValid(&error))
    return Status::InvalidInput("BranchMeshOptions: " + error);
  if (!input.IsValid(&error)) return Status::InvalidInput("plant: " + error);
  if (input.empty())
    return Status::InvalidInput("plant: the skeleton is empty");

  // Radii: fill unknown ones from the pipe model on a copy.
  const PlantGraph* plant = &input;
  PlantGraph filled;
  bool missing = false;
  for (const PlantNode& n : input.nodes()) missing |= !(n.radius > 0.0);
  if (missing) {
    if (!options.fill_missing_radii) {
      for (int i = 0; i < input.size(); ++i) {
        if (!(input.node(i).radius > 0.0))
          return Status::InvalidInput("plant: node " + std::to_string(i) +
                                      " has no radius (fill_missing_radii is "
                                      "off)");
      }
    }
    filled = input;
    PipeModelOptions pipe = PipeModelOptions::FromSpecies(species);
    pipe.keep_measured_radii = true;
    if (!pipe.IsValid(&error))
      return Status::InvalidInput("species '" + species.name + "': " + error);
    sum.num_radii_filled = AssignPipeModelRadii(pipe, &filled).num_assigned;
    plant = &filled;
  }

  const std::vector<Axis> axes = plant->Axes();
  sum.num_axes = static_cast<int>(axes.size());
  const int h = options.horizon_division;

  Workspace ws;
  ws.cos_table.resize(h + 1);
  ws.sin_table.resize(h + 1);
  for (int j = 0; j <= h; ++j) {
    const double a = 2.0 * kPi * j / h;
    ws.cos_table[j] = static_cast<float>(std::cos(a));
    ws.sin_table[j] = static_cast<float>(std::sin(a));
  }
  ws.cos_table[h] = ws.cos_table[0];  // exact seam
  ws.sin_table[h] = ws.sin_table[0];

  // Materials and texture mapping per branch type.
  Scene out;
  out.materials = scene->materials;
  auto properties = [&](BranchType type) {
    const BranchTypeProperties* p = species.FindBranchType(type);
    if (p) return *p;
    BranchTypeProperties d;
    d.type = type;
    d.name = ToString(type);
    return d;
  };
  auto material_of = [&](BranchType type) {
    const BranchTypeProperties p = properties(type);
    return out.FindOrAddMaterial("bark_" + ToString(type), p.color);
  };

  SceneNode merged_node;
  if (options.merged) {
    merged_node.name = "branches";
    merged_node.string_metadata["organ"] = "branch";
    merged_node.number_metadata["num_axes"] = static_cast<double>(axes.size());
    merged_node.material = material_of(axes.front().branch_type);
  }
  // Merged: size the buffers once (first pass counts), then write.
  std::vector<long long> vertex_counts;
  if (options.merged) {
    long long nv = 0, nt = 0;
    for (const Axis& axis : axes) {
      if (!GatherAxisPoints(*plant, axis, &ws)) continue;
      const int internodes = static_cast<int>(ws.points.size()) - 1;
      const bool cap = axis.base_node < 0 && options.cap_trunk_base;
      const long long h1 = h + 1;
      const long long rings =
          static_cast<long long>(internodes) * options.vertical_division + 1;
      long long v = options.tip == TipPosture::kOblique ? rings * h1 + 1 + h
                                                        : (rings - 1) * h1 + h;
      if (cap) v += 1 + h;
      nv += v;
      nt += BranchTubeTriangleCount(options, internodes, cap);
    }
    if (nv >= (1LL << 32))
      return Status::InvalidInput(
          "plant: merged mesh would exceed 2^32 vertices; use one mesh per "
          "axis or fewer divisions");
    TriangleMesh& m = merged_node.mesh;
    ReserveWithHugePages(&m.positions, nv);
    ReserveWithHugePages(&m.normals, nv);
    if (options.texture_coordinates) ReserveWithHugePages(&m.uvs, nv);
    ReserveWithHugePages(&m.indices, 3 * nt);
  }
  MeshWriter merged_writer{};
  if (options.merged) {
    TriangleMesh& m = merged_node.mesh;
    merged_writer.pos = m.positions.empty() ? nullptr : m.positions[0].data();
    merged_writer.nrm = m.normals.empty() ? nullptr : m.normals[0].data();
    merged_writer.uv = m.uvs.empty() ? nullptr : m.uvs[0].data();
    merged_writer.idx = m.indices.data();
    merged_writer.next_vertex = 0;
  }

  const int num_axes = static_cast<int>(axes.size());
  for (int a = 0; a < num_axes; ++a) {
    if (options.progress &&
        !options.progress(static_cast<double>(a) / num_axes)) {
      sum = BranchMeshSummary();
      sum.num_axes = num_axes;
      sum.cancelled = true;
      return Status::Ok();
    }
    const Axis& axis = axes[a];
    if (!GatherAxisPoints(*plant, axis, &ws)) {
      ++sum.num_skipped_axes;
      continue;
    }
    const bool cap = axis.base_node < 0 && options.cap_trunk_base;
    const AxisTube tube = SampleAxis(options, cap, &ws);
    if (!options.merged && tube.num_vertices >= (1LL << 32))
      return Status::InvalidInput("plant: axis " + std::to_string(a) +
                                  " would exceed 2^32 vertices; use fewer "
                                  "divisions");
    const BranchTypeProperties props = properties(axis.branch_type);
    const double total_arc = ws.rings[tube.num_rings - 1].arc;
    double v_scale = 1.0 / props.texture_length;
    if (props.texture_mode == "repeat")
      v_scale = total_arc > 0.0 ? props.texture_repeat / total_arc : 0.0;

    if (options.merged) {
      WriteTube(tube, ws, h, v_scale, &merged_writer);
    } else {
      SceneNode node;
      node.name = "axis_" + std::to_string(a);
      node.material = material_of(axis.branch_type);
      node.string_metadata["organ"] = "branch";
      node.string_metadata["branch_type"] = ToString(axis.branch_type);
      node.number_metadata["order"] = axis.order;
      node.number_metadata["axis_id"] = a;
      TriangleMesh& m = node.mesh;
      m.positions.resize(tube.num_vertices);
      m.normals.resize(tube.num_vertices);
      if (options.texture_coordinates) m.uvs.resize(tube.num_vertices);
      m.indices.resize(3 * tube.num_triangles);
      MeshWriter w{m.positions[0].data(), m.normals[0].data(),
                   options.texture_coordinates ? m.uvs[0].data() : nullptr,
                   m.indices.data(), 0};
      WriteTube(tube, ws, h, v_scale, &w);
      out.nodes.push_back(std::move(node));
    }
    ++sum.num_meshed_axes;
    sum.num_vertices += tube.num_vertices;
    sum.num_triangles += tube.num_triangles;
  }
  if (options.merged && sum.num_meshed_axes > 0)
    out.nodes.push_back(std::move(merged_node));
  if (options.progress) options.progress(1.0);

  // Commit: materials (possibly extended) and the new nodes.
  scene->materials = std::move(out.materials);
  sum.num_scene_nodes = static_cast<int>(out.nodes.size());
  scene->nodes.reserve(scene->nodes.size() + out.nodes.size());
  for (SceneNode& n : out.nodes) scene->nodes.push_back(std::move(n));
  sum.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  return Status::Ok();
}

}  // namespace plantkit
