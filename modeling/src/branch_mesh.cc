#include "plantkit/modeling/branch_mesh.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "plantkit/data_formats/check.h"
#include "plantkit/geometry/bspline_curve.h"
#include "plantkit/geometry/rotation_minimizing_frames.h"
#include "plantkit/geometry/tube_sweep.h"
#include "plantkit/modeling/pipe_model_radii.h"
#include "plantkit/modeling/texture/procedural_texture.h"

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
  } else if (max_triangles < 1) {
    why << "max_triangles = " << max_triangles << " (must be >= 1)";
  }
  if (why.str().empty()) return true;
  if (error) *error = why.str();
  return false;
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
  TubeSweepOptions sweep;
  sweep.horizon_division = options.horizon_division;
  sweep.base_cap = base_cap;
  sweep.tip = options.tip == TipPosture::kOblique ? TubeTip::kObliqueCap
                                                  : TubeTip::kApex;
  return TubeTriangleCount(sweep,
                           num_internodes * options.vertical_division + 1);
}

namespace {

// "#rrggbb" (sRGB, as an edit or a drawing gives it) -> linear RGBA.
bool ParseHexColour(const std::string& hex, Eigen::Vector4f* rgba) {
  if (hex.size() != 7 || hex[0] != '#') return false;
  for (int k = 0; k < 3; ++k) {
    int v = 0;
    for (int d = 0; d < 2; ++d) {
      const char c = static_cast<char>(
          std::tolower(static_cast<unsigned char>(hex[1 + 2 * k + d])));
      const int digit = c >= '0' && c <= '9'   ? c - '0'
                        : c >= 'a' && c <= 'f' ? c - 'a' + 10
                                               : -1;
      if (digit < 0) return false;
      v = 16 * v + digit;
    }
    (*rgba)[k] = texture::SrgbToLinear(v / 255.0f);
  }
  (*rgba)[3] = 1.0f;
  return true;
}

// The last component of a path as one token for a material name.
std::string FileNameToken(const std::string& path) {
  std::string name = path.substr(path.find_last_of('/') + 1);
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-')
      c = '_';
  }
  return name;
}

constexpr double kBulgeHalfWidth = 0.25;  // internode fraction
constexpr double kBulgeFullLengthRadii = 8.0;
constexpr int kMaxUnfoldPasses = 200;
constexpr double kPi = 3.14159265358979323846;

// Geometry of one axis before it is written: its sweep and counts.
struct AxisTube {
  int num_rings = 0;  // including the tip ring (the apex when cuspidal)
  TubeSweepOptions sweep;
  long long num_vertices = 0;
  long long num_triangles = 0;
};

// Scratch reused across axes so the per-axis work does not allocate once warm.
// The rings' v holds the arc length from the axis base [m] until the texture
// scale of the axis is known.
struct Workspace {
  std::vector<Eigen::Vector3d> points;
  std::vector<double> radii;
  std::vector<TubeSection> rings;
  BSplineCurve curve;
  std::vector<double> ring_parameters;
  std::vector<Eigen::Vector3d> ring_centers;
  std::vector<Eigen::Vector3d> ring_derivatives;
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

// Node bulge ratio at interior point k: convex_ratio where the internodes on
// both sides are at least kBulgeFullLengthRadii radii long, scaled down in
// proportion below, so dense nodes do not corrugate the tube (the bulge's
// slope stays under convex_ratio * pi / kBulgeFullLengthRadii).
double NodeBulgeRatio(double convex_ratio, int k, const Workspace& ws) {
  if (!(convex_ratio > 0.0)) return 0.0;
  const double r = ws.radii[k];
  if (!(r > 0.0)) return convex_ratio;
  const double shortest = std::min((ws.points[k] - ws.points[k - 1]).norm(),
                                   (ws.points[k + 1] - ws.points[k]).norm());
  return convex_ratio * std::min(1.0, shortest / (kBulgeFullLengthRadii * r));
}

// True when consecutive rings a, b cross: a point of b's circle behind a's
// plane or a point of a's circle in front of b's (the tube folds, as it does
// where a tight bend or a short internode meets a thick radius).
bool RingsCross(const TubeSection& a, const TubeSection& b) {
  const Eigen::Vector3d chord = b.center - a.center;
  const double sin_angle = a.tangent.cross(b.tangent).norm();
  return chord.dot(a.tangent) <= b.radius * sin_angle ||
         chord.dot(b.tangent) <= a.radius * sin_angle;
}

// Turns ring tangents (not centres) until no two consecutive rings cross:
// each crossing pair is pulled toward the bisector of its tangents, or toward
// its chord when the bisector turns back. A bounded number of passes; the
// tube stays on the curve, only the cross-sections tilt.
void UnfoldRings(std::vector<TubeSection>* rings) {
  const int n = static_cast<int>(rings->size());
  for (int pass = 0; pass < kMaxUnfoldPasses; ++pass) {
    bool crossed = false;
    for (int i = 0; i + 1 < n; ++i) {
      TubeSection& a = (*rings)[i];
      TubeSection& b = (*rings)[i + 1];
      if (!RingsCross(a, b)) continue;
      crossed = true;
      const Eigen::Vector3d chord = b.center - a.center;
      Eigen::Vector3d mid = a.tangent + b.tangent;
      if (mid.dot(chord) <= 0.0 || mid.squaredNorm() < 1e-24) mid = chord;
      if (mid.squaredNorm() < 1e-24) continue;  // coincident centres
      mid.normalize();
      a.tangent = (a.tangent + mid).normalized();
      b.tangent = (b.tangent + mid).normalized();
    }
    if (!crossed) return;
  }
}

// True when the tip ring cut obliquely by tan_cut (its points moved along
// the tangent by r tan_cut cos(a), as TubeSweeper writes them) crosses the
// ring before it. Exact over the whole circles: along a ring a plane's signed
// distance is A + B cos(a) + C sin(a), whose extremes are A -+ sqrt(B^2 + C^2)
// (this runs on every axis; 64 sampled points were a tenth of the meshing).
bool TipCutCrosses(const TubeSection& before,
                   const TubeSection& tip,
                   double tan_cut) {
  const Eigen::Vector3d tip_plane =
      (tip.tangent - tan_cut * tip.normal).normalized();
  const Eigen::Vector3d tip_binormal = tip.tangent.cross(tip.normal);
  const Eigen::Vector3d before_binormal = before.tangent.cross(before.normal);
  // Tip circle against the plane of the ring before: some point behind it?
  const Eigen::Vector3d& t = before.tangent;
  const double a1 = (tip.center - before.center).dot(t);
  const double b1 =
      tip.radius * (tip.normal.dot(t) + tan_cut * tip.tangent.dot(t));
  const double c1 = tip.radius * tip_binormal.dot(t);
  if (a1 - std::sqrt(b1 * b1 + c1 * c1) <= 0.0) return true;
  // Circle before against the cut plane: some point in front of it?
  const double a2 = (before.center - tip.center).dot(tip_plane);
  const double b2 = before.radius * before.normal.dot(tip_plane);
  const double c2 = before.radius * before_binormal.dot(tip_plane);
  return a2 + std::sqrt(b2 * b2 + c2 * c2) >= 0.0;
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
  // The curve at every ring in one sweep (parameters increase along the axis).
  ws->ring_parameters.resize(num_rings);
  ws->ring_centers.resize(num_rings);
  ws->ring_derivatives.resize(num_rings);
  {
    int ring = 0;
    for (int k = 0; k < m - 1; ++k) {
      const double t0 = curve.parameter(k);
      const double dt = curve.parameter(k + 1) - t0;
      const int j_end = k == m - 2 ? vd : vd - 1;
      for (int j = 0; j <= j_end; ++j)
        ws->ring_parameters[ring++] = t0 + dt * (static_cast<double>(j) / vd);
    }
    curve.EvaluateSorted(ws->ring_parameters.data(), num_rings,
                         ws->ring_centers.data(), ws->ring_derivatives.data());
  }
  int ring = 0;
  for (int k = 0; k < m - 1; ++k) {
    const double t0 = curve.parameter(k);
    const double dt = curve.parameter(k + 1) - t0;
    const bool last_internode = k == m - 2;
    const double c_k = k >= 1 ? NodeBulgeRatio(c, k, *ws) : 0.0;
    const double c_k1 = k + 1 <= m - 2 ? NodeBulgeRatio(c, k + 1, *ws) : 0.0;
    const bool bulge_k = c_k > 0.0;
    const bool bulge_k1 = c_k1 > 0.0;
    const double r0 = ws->radii[k];
    const double r1 = (cuspidal && last_internode) ? 0.0 : ws->radii[k + 1];
    const int j_end = last_internode ? vd : vd - 1;
    for (int j = 0; j <= j_end; ++j) {
      const double s = static_cast<double>(j) / vd;
      TubeSection& g = ws->rings[ring];
      const Eigen::Vector3d& d = ws->ring_derivatives[ring];
      g.center = ws->ring_centers[ring];
      const double speed = d.norm();
      if (speed > 1e-12) {
        g.tangent = d / speed;
      } else {
        g.tangent = curve.Tangent(ws->ring_parameters[ring]);
      }
      ++ring;
      // Linear radius between the nodes times the bulge factor, and its
      // derivative with respect to the internode fraction s.
      const double r_lin = r0 + (r1 - r0) * s;
      double f = 1.0;
      double df = 0.0;
      if (bulge_k) {
        f += c_k * Bulge(s);
        df += c_k * BulgeDerivative(s);
      }
      if (bulge_k1) {
        f += c_k1 * Bulge(1.0 - s);
        df -= c_k1 * BulgeDerivative(1.0 - s);
      }
      g.radius = r_lin * f;
      const double dr_ds = (r1 - r0) * f + r_lin * df;
      const double ds_arc = speed * dt;  // d(arc length) / d(s)
      g.radius_slope = ds_arc > 1e-15 ? dr_ds / ds_arc : 0.0;
    }
  }
  UnfoldRings(&ws->rings);
  // Frames and arc length.
  Eigen::Vector3d normal = AnyPerpendicular(ws->rings[0].tangent);
  ws->rings[0].normal = normal;
  ws->rings[0].v = 0.0;
  for (int i = 1; i < num_rings; ++i) {
    TubeSection& a = ws->rings[i - 1];
    TubeSection& b = ws->rings[i];
    b.normal = DoubleReflectionStep(a.center, a.tangent, a.normal, b.center,
                                    b.tangent);
    b.v = a.v + (b.center - a.center).norm();
  }

  AxisTube tube;
  tube.num_rings = num_rings;
  tube.sweep.horizon_division = options.horizon_division;
  tube.sweep.base_cap = base_cap;
  tube.sweep.texture_coordinates = options.texture_coordinates;
  tube.sweep.tip = cuspidal ? TubeTip::kApex : TubeTip::kObliqueCap;
  if (!cuspidal) {
    const TubeSection& tip = ws->rings[num_rings - 1];
    const double spacing =
        (tip.center - ws->rings[num_rings - 2].center).norm();
    double tan_cut = std::tan(options.tip_cut_angle_deg * kPi / 180.0);
    if (tip.radius > 0.0)
      tan_cut = std::min(tan_cut, 0.5 * spacing / tip.radius);
    // The cut tilts the tip ring; halve it while it would cross the ring
    // before (a tilted previous ring leaves less room than the spacing).
    const TubeSection& before = ws->rings[num_rings - 2];
    while (tan_cut > 0.0 && TipCutCrosses(before, tip, tan_cut)) {
      tan_cut = tan_cut > 1e-3 ? 0.5 * tan_cut : 0.0;
    }
    tube.sweep.tip_cut_tan = tan_cut;
  }
  tube.num_vertices = TubeVertexCount(tube.sweep, num_rings);
  tube.num_triangles = TubeTriangleCount(tube.sweep, num_rings);
  return tube;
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

// [m] the farthest a node may lie from the local origin (float32 steps are
// 1 mm at 10^4 m).
constexpr double kMaxMeshExtent = 1e4;

Status BuildBranchMesh(const PlantGraph& input,
                       const Species& species,
                       const BranchMeshOptions& options,
                       Scene* scene,
                       BranchMeshSummary* summary) {
  const auto start = std::chrono::steady_clock::now();
  if (scene == nullptr)
    return Status::InvalidInput("ERROR (BuildBranchMesh): scene is null");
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
    PipeModelOptions pipe = PipeModelOptions::FromSpecies(species);
    pipe.keep_measured_radii = true;
    if (!pipe.IsValid(&error))
      return Status::InvalidInput("species '" + species.name + "': " + error);
    PipeModelSummary pipe_summary;
    const Status s = AssignPipeModelRadii(input, pipe, &filled, &pipe_summary);
    if (!s.ok()) return s;
    sum.num_radii_filled = pipe_summary.num_assigned;
    plant = &filled;
  }

  // Georeferenced plants: mesh relative to a local origin (see the header) so
  // float32 keeps millimetres (at 5e6 m a float step is 0.5 m).
  PlantGraph local;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  {
    const auto it = scene->metadata.find("local_origin_m");
    if (it != scene->metadata.end()) {
      std::istringstream in(it->second);
      in.imbue(std::locale::classic());
      if (!(in >> origin.x() >> origin.y() >> origin.z()) ||
          !origin.allFinite()) {
        return Status::InvalidInput("scene: metadata local_origin_m = '" +
                                    it->second + "' is not 3 numbers");
      }
    } else if (plant->node(0).position.cwiseAbs().maxCoeff() > 1000.0) {
      origin = plant->node(0).position.array().round();
    }
  }
  if (!origin.isZero()) {
    local = *plant;
    for (int i = 0; i < local.size(); ++i)
      local.mutable_node(i).position -= origin;
    plant = &local;
  }
  // float32 vertices keep millimetres only within about 16 km of the local
  // origin; a plant reaching further is a unit or file error, not a plant.
  for (int i = 0; i < plant->size(); ++i) {
    const Eigen::Vector3d& p = plant->node(i).position;
    if (p.cwiseAbs().maxCoeff() > kMaxMeshExtent) {
      std::ostringstream message;
      message << "node " << plant->id_of(i).value << " lies "
              << static_cast<long long>(p.norm())
              << " m from the mesh origin (the root, for a georeferenced "
                 "plant): float32 vertices keep millimetres only within "
              << static_cast<long long>(kMaxMeshExtent)
              << " m (is the unit right?)";
      return Status::InvalidInput(message.str());
    }
  }

  const std::vector<Axis> axes = plant->Axes();
  sum.num_axes = static_cast<int>(axes.size());
  const int h = options.horizon_division;
  {
    // The output budget, from node counts (an upper bound), before anything
    // is allocated.
    long long triangles = 0;
    for (const Axis& axis : axes) {
      const int internodes =
          static_cast<int>(axis.nodes.size()) - (axis.base_node < 0 ? 1 : 0);
      if (internodes < 1) continue;
      triangles += BranchTubeTriangleCount(
          options, internodes, axis.base_node < 0 && options.cap_trunk_base);
      if (triangles > options.max_triangles) {
        return Status::InvalidInput(
            "plant: the branch mesh would have more than " +
            std::to_string(options.max_triangles) +
            " triangles (the output budget; raise it with --max-triangles / "
            "max_triangles, or lower the divisions)");
      }
    }
  }

  Workspace ws;
  const TubeSweeper sweeper(h);

  // Materials and texture mapping per branch type.
  Scene out;
  out.materials = scene->materials;
  if (!options.merged) {
    out.nodes.reserve(axes.size());
    out.meshes.reserve(axes.size());
  }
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
  // An axis edited to its own colour or bark image (a batch property edit
  // stores them as features of its nodes) gets a material of its own.
  auto axis_material = [&](const Axis& axis) {
    const PlantNode& first = plant->node(axis.nodes.front());
    const auto colour = first.features.find("colour");
    const auto texture = first.features.find("texture");
    Eigen::Vector4f rgba = properties(axis.branch_type).color;
    const bool coloured =
        colour != first.features.end() && ParseHexColour(colour->second, &rgba);
    const bool textured =
        texture != first.features.end() && !texture->second.empty();
    if (!coloured && !textured) return material_of(axis.branch_type);
    std::string name = "bark_" + ToString(axis.branch_type);
    if (coloured) name += "/" + colour->second.substr(1);
    if (textured) name += "/" + FileNameToken(texture->second);
    const int k = out.FindOrAddMaterial(name, rgba);
    if (textured) out.materials[k].image_file = texture->second;
    out.materials[k].procedural_image = coloured && !textured;
    return k;
  };

  SceneNode merged_node;
  SceneMesh merged_mesh;
  if (options.merged) {
    merged_node.name = "branches";
    merged_node.organ = OrganType::kBranch;
    merged_node.number_metadata["num_axes"] = static_cast<double>(axes.size());
    merged_mesh.name = merged_node.name;
    merged_mesh.material = material_of(axes.front().branch_type);
  }
  // Merged: size the buffers once (first pass counts), then write.
  std::vector<long long> vertex_counts;
  if (options.merged) {
    long long nv = 0, nt = 0;
    for (const Axis& axis : axes) {
      if (!GatherAxisPoints(*plant, axis, &ws)) continue;
      const int internodes = static_cast<int>(ws.points.size()) - 1;
      TubeSweepOptions sweep;
      sweep.horizon_division = h;
      sweep.base_cap = axis.base_node < 0 ? options.cap_trunk_base
                                          : options.cap_branch_bases;
      sweep.tip = options.tip == TipPosture::kOblique ? TubeTip::kObliqueCap
                                                      : TubeTip::kApex;
      const int rings = internodes * options.vertical_division + 1;
      nv += TubeVertexCount(sweep, rings);
      nt += TubeTriangleCount(sweep, rings);
    }
    if (nv >= (1LL << 32))
      return Status::InvalidInput(
          "plant: merged mesh would exceed 2^32 vertices; use one mesh per "
          "axis or fewer divisions");
    TriangleMesh& m = merged_mesh.geometry;
    ReserveWithHugePages(&m.positions, nv);
    ReserveWithHugePages(&m.normals, nv);
    if (options.texture_coordinates) ReserveWithHugePages(&m.uvs, nv);
    ReserveWithHugePages(&m.indices, 3 * nt);
  }
  std::size_t merged_vertices = 0;  // written so far
  std::size_t merged_indices = 0;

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
    const bool cap =
        axis.base_node < 0 ? options.cap_trunk_base : options.cap_branch_bases;
    const AxisTube tube = SampleAxis(options, cap, &ws);
    if (!options.merged && tube.num_vertices >= (1LL << 32))
      return Status::InvalidInput("plant: axis " + std::to_string(a) +
                                  " would exceed 2^32 vertices; use fewer "
                                  "divisions");
    const BranchTypeProperties props = properties(axis.branch_type);
    const double total_arc = ws.rings[tube.num_rings - 1].v;
    double v_scale = 1.0 / props.texture_length;
    if (props.texture_mode == "repeat")
      v_scale = total_arc > 0.0 ? props.texture_repeat / total_arc : 0.0;
    for (TubeSection& g : ws.rings) g.v *= v_scale;

    if (options.merged) {
      sweeper.Write(ws.rings, tube.sweep, &merged_mesh.geometry,
                    merged_vertices, merged_indices);
      merged_vertices += tube.num_vertices;
      merged_indices += 3 * tube.num_triangles;
    } else {
      SceneNode node;
      node.name = "axis_" + std::to_string(a);
      node.organ = OrganType::kBranch;
      node.string_metadata.emplace("branch_type", ToString(axis.branch_type));
      // In key order, each at the end: no search.
      node.number_metadata.emplace_hint(node.number_metadata.end(), "axis_id",
                                        a);
      node.number_metadata.emplace_hint(node.number_metadata.end(), "order",
                                        axis.order);
      node.mesh = out.AddMesh(TriangleMesh(), axis_material(axis), node.name);
      TriangleMesh& m = out.meshes[node.mesh].geometry;
      m.positions.resize(tube.num_vertices);
      m.normals.resize(tube.num_vertices);
      if (options.texture_coordinates) m.uvs.resize(tube.num_vertices);
      m.indices.resize(3 * tube.num_triangles);
      sweeper.Write(ws.rings, tube.sweep, &m, 0, 0);
      out.nodes.push_back(std::move(node));
    }
    ++sum.num_meshed_axes;
    sum.num_vertices += tube.num_vertices;
    sum.num_triangles += tube.num_triangles;
  }
  if (options.merged && sum.num_meshed_axes > 0) {
    merged_node.mesh = static_cast<int>(out.meshes.size());
    out.meshes.push_back(std::move(merged_mesh));
    out.nodes.push_back(std::move(merged_node));
  }
  if (options.progress) options.progress(1.0);

  // Commit: materials (possibly extended) and the new nodes.
  scene->materials = std::move(out.materials);
  if (!origin.isZero() && !scene->metadata.count("local_origin_m")) {
    std::ostringstream o;
    o.imbue(std::locale::classic());
    o.precision(17);
    o << origin.x() << " " << origin.y() << " " << origin.z();
    scene->metadata["local_origin_m"] = o.str();
  }
  sum.num_scene_nodes = static_cast<int>(out.nodes.size());
  // New roots and their meshes, indices shifted past what the scene has.
  const int mesh_base = static_cast<int>(scene->meshes.size());
  // Moved whole into an empty scene (the usual case), appended otherwise.
  if (scene->meshes.empty()) {
    scene->meshes = std::move(out.meshes);
  } else {
    scene->meshes.reserve(scene->meshes.size() + out.meshes.size());
    for (SceneMesh& m : out.meshes) scene->meshes.push_back(std::move(m));
  }
  for (SceneNode& n : out.nodes) {
    if (n.mesh >= 0) n.mesh += mesh_base;
  }
  if (scene->nodes.empty()) {
    scene->nodes = std::move(out.nodes);
  } else {
    scene->nodes.reserve(scene->nodes.size() + out.nodes.size());
    for (SceneNode& n : out.nodes) scene->nodes.push_back(std::move(n));
  }
  sum.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  return Status::Ok();
}

}  // namespace plantkit
