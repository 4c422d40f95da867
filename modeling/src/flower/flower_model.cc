#include "plantkit/modeling/flower/flower_model.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <sstream>

#include "mesh_util.h"
#include "plantkit/modeling/flower/organ_filling.h"
#include "plantkit/modeling/flower/receptacle.h"

namespace plantkit {
namespace flower {
namespace {

// Organ frame at a receptacle point: Z along the organ (the normal tilted by
// tilt about the parallel; positive opens outward), X the parallel, Y adaxial.
Eigen::Matrix3d OrganFrame(const ReceptacleFrame& f, double tilt_deg) {
  const double t = tilt_deg * M_PI / 180.0;
  const Eigen::Vector3d z =
      (std::cos(t) * f.normal + std::sin(t) * f.meridian).normalized();
  const Eigen::Vector3d x = f.parallel;
  const Eigen::Vector3d y = z.cross(x).normalized();
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = z;
  return r;
}

const LaminaShape& LaminaFor(const FlowerDescription& d, const Whorl& w) {
  if (w.tepal) return d.tepal;
  switch (w.kind) {
    case OrganKind::kSepal:
      return d.sepal;
    case OrganKind::kBract:
      return d.bract;
    default:
      return d.petal;
  }
}

std::string FusedName(const Whorl& w) {
  if (w.tepal) return "perianth";
  switch (w.kind) {
    case OrganKind::kSepal:
      return "calyx";
    case OrganKind::kPetal:
      return "corolla";
    case OrganKind::kStamen:
      return "androecium";
    case OrganKind::kBract:
      return "involucre";
    default:
      return "gynoecium";
  }
}

// A placed lamina: its world frame and evaluated surface (hosts of adnation).
struct PlacedLamina {
  Eigen::Matrix3d rotation;
  Eigen::Vector3d origin;
  double scale = 1.0;
  double angle = 0.0;
  LaminaSurface surface;  // organ frame, unscaled
  LaminaSurface
      world;  // connate laminae: the fused surface in the flower frame
  Eigen::Vector3d World(double u, double v) const {
    if (!world.points.empty()) return LaminaPoint(world, u, v);
    return origin + rotation * (scale * LaminaPoint(surface, u, v));
  }
};

struct Builder {
  const FlowerDescription& d;
  const FlowerOptions& o;
  Scene* scene;
  FlowerSummary summary;
  std::map<std::string, int> materials;
  std::map<int, std::vector<PlacedLamina>> placed;  // by whorl

  int Material(const std::string& name, const Eigen::Vector4f& color) {
    auto it = materials.find(name);
    if (it != materials.end()) return it->second;
    const int m = scene->FindOrAddMaterial(d.name + "/" + name, color);
    scene->materials[m].base_color = color;
    materials[name] = m;
    return m;
  }

  void AddNode(const std::string& name,
               TriangleMesh mesh,
               int material,
               OrganKind kind,
               int whorl,
               int index,
               const std::map<std::string, double>& numbers = {},
               const std::map<std::string, std::string>& strings = {}) {
    SceneNode node;
    node.name = name;
    summary.vertices += mesh.num_vertices();
    summary.triangles += mesh.num_triangles();
    node.mesh = scene->AddMesh(std::move(mesh), material, name);
    node.string_metadata["organ"] = ToString(kind);
    node.string_metadata["flower"] = d.name;
    for (const auto& kv : strings) node.string_metadata[kv.first] = kv.second;
    node.number_metadata["whorl"] = whorl;
    node.number_metadata["index"] = index;
    for (const auto& kv : numbers) node.number_metadata[kv.first] = kv.second;
    scene->nodes.push_back(std::move(node));
    ++summary.scene_nodes;
  }

  void Count(OrganKind kind, int n) {
    switch (kind) {
      case OrganKind::kPistil:
        summary.pistils += n;
        break;
      case OrganKind::kStamen:
        summary.stamens += n;
        break;
      case OrganKind::kPetal:
        summary.petals += n;
        break;
      case OrganKind::kSepal:
        summary.sepals += n;
        break;
      case OrganKind::kBract:
        summary.bracts += n;
        break;
    }
    summary.organs += n;
  }
};

std::string OrganName(OrganKind kind, int whorl, int index) {
  return std::string(ToString(kind)) + "_w" + std::to_string(whorl) + "_" +
         std::to_string(index);
}

// Free laminae of one whorl: one template mesh, moved per organ (a fresh
// surface per organ only when noise makes them differ).
void BuildFreeLaminae(Builder& b,
                      const Receptacle& rec,
                      const Whorl& whorl,
                      int w,
                      const std::vector<DiagramOrgan>& organs) {
  const LaminaShape& shape = LaminaFor(b.d, whorl);
  const OrganResolution& res = b.o.resolution;
  const std::string material_name =
      whorl.tepal ? "tepal" : ToString(whorl.kind);
  const int material = b.Material(material_name, shape.color);
  TriangleMesh templ;
  LaminaSurface surface;
  if (shape.noise == 0.0) {
    templ = LaminaMesh(shape, res, b.d.seed);
    surface =
        EvaluateLamina(shape, res.lamina_along, res.lamina_across, b.d.seed);
  }
  for (const DiagramOrgan& organ : organs) {
    const ReceptacleFrame f = rec.FrameAtDiagram(organ.radius, organ.angle);
    PlacedLamina p;
    p.rotation = OrganFrame(f, shape.tilt_deg);
    p.origin = f.point;
    p.scale = organ.size;
    p.angle = organ.angle;
    TriangleMesh mesh;
    if (shape.noise == 0.0) {
      mesh = templ;
      p.surface = surface;
    } else {
      const std::uint64_t seed = b.d.seed * 1000003ull +
                                 static_cast<std::uint64_t>(w) * 7919ull +
                                 organ.index;
      mesh = LaminaMesh(shape, res, seed);
      p.surface =
          EvaluateLamina(shape, res.lamina_along, res.lamina_across, seed);
    }
    internal::Transform(p.rotation, p.scale, p.origin, &mesh);
    std::map<std::string, std::string> strings;
    if (whorl.tepal) strings["tepal"] = "1";
    std::map<std::string, double> numbers;
    if (whorl.adnate_to >= 0) numbers["adnate_to"] = whorl.adnate_to;
    b.AddNode(OrganName(whorl.kind, w, organ.index), std::move(mesh), material,
              whorl.kind, w, organ.index, numbers, strings);
    b.placed[w].push_back(std::move(p));
  }
  b.Count(whorl.kind, static_cast<int>(organs.size()));
}

// A connate whorl: the laminae's lower `tube_fraction` bends onto a tube whose
// neighbouring edges coincide; those edge vertices are shared, so the tube is
// one watertight band, and the free lobes above blend out of it.
void BuildConnateLaminae(Builder& b,
                         const Receptacle& rec,
                         const Whorl& whorl,
                         int w,
                         const std::vector<DiagramOrgan>& organs) {
  const LaminaShape& shape = LaminaFor(b.d, whorl);
  const OrganResolution& res = b.o.resolution;
  const int n = static_cast<int>(organs.size());
  const int rows = res.lamina_along, cols = res.lamina_across;
  const double tube = shape.tube_fraction;
  const double blend = 0.2;  // fraction of the length over which lobes separate
  std::vector<PlacedLamina> laminae(n);
  std::vector<std::vector<Eigen::Vector3d>> world(n);
  for (int k = 0; k < n; ++k) {
    const DiagramOrgan& organ = organs[k];
    const ReceptacleFrame f = rec.FrameAtDiagram(organ.radius, organ.angle);
    PlacedLamina& p = laminae[k];
    p.rotation = OrganFrame(f, shape.tilt_deg);
    p.origin = f.point;
    p.scale = organ.size;
    p.angle = organ.angle;
    const std::uint64_t seed = b.d.seed * 1000003ull +
                               static_cast<std::uint64_t>(w) * 7919ull +
                               organ.index;
    p.surface = EvaluateLamina(shape, rows, cols, seed);
    world[k].resize(static_cast<size_t>(rows) * cols);
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) {
        world[k][r * cols + c] =
            p.origin + p.rotation * (p.scale * p.surface.at(r, c));
      }
    }
  }
  // Tube: each row's midline point defines a circle (radius, height) about
  // the flower axis; across the lamina the row spans its share of it.
  const double half_share = M_PI / n;
  for (int r = 0; r < rows; ++r) {
    const double v = static_cast<double>(r) / (rows - 1);
    const double beta = v <= tube ? 1.0
                        : v >= tube + blend
                            ? 0.0
                            : 0.5 * (1.0 + std::cos(M_PI * (v - tube) / blend));
    if (beta <= 0.0) continue;
    double radius = 0.0, height = 0.0;
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector3d m = world[k][r * cols + cols / 2];
      radius += std::hypot(m.x(), m.y()) / n;
      height += m.z() / n;
    }
    for (int k = 0; k < n; ++k) {
      for (int c = 0; c < cols; ++c) {
        const double u = 2.0 * c / (cols - 1) - 1.0;
        const double a = organs[k].angle + u * half_share;
        const Eigen::Vector3d t(radius * std::cos(a), radius * std::sin(a),
                                height);
        Eigen::Vector3d& q = world[k][r * cols + c];
        q = beta * t + (1.0 - beta) * q;
      }
    }
  }
  for (int k = 0; k < n; ++k) {
    laminae[k].world.rows = rows;
    laminae[k].world.cols = cols;
    laminae[k].world.points = world[k];
  }
  // One mesh; tube rows share the seam vertices of neighbours.
  TriangleMesh mesh;
  std::vector<std::uint32_t> index(static_cast<size_t>(n) * rows * cols);
  for (int k = 0; k < n; ++k) {
    for (int r = 0; r < rows; ++r) {
      const double v = static_cast<double>(r) / (rows - 1);
      for (int c = 0; c < cols; ++c) {
        const size_t id = (static_cast<size_t>(k) * rows + r) * cols + c;
        if (c == cols - 1 && v <= tube + 1e-12 && n > 1) {
          index[id] =
              std::numeric_limits<std::uint32_t>::max();  // resolved below
          continue;
        }
        index[id] = static_cast<std::uint32_t>(mesh.positions.size());
        mesh.positions.push_back(world[k][r * cols + c].cast<float>());
        mesh.uvs.emplace_back(static_cast<float>(c) / (cols - 1),
                              static_cast<float>(v));
      }
    }
  }
  for (int k = 0; k < n; ++k) {
    for (int r = 0; r < rows; ++r) {
      const size_t id = (static_cast<size_t>(k) * rows + r) * cols + cols - 1;
      if (index[id] == std::numeric_limits<std::uint32_t>::max()) {
        index[id] = index[(static_cast<size_t>((k + 1) % n) * rows + r) * cols];
      }
    }
  }
  for (int k = 0; k < n; ++k) {
    for (int r = 0; r + 1 < rows; ++r) {
      for (int c = 0; c + 1 < cols; ++c) {
        auto at = [&](int rr, int cc) {
          return index[(static_cast<size_t>(k) * rows + rr) * cols + cc];
        };
        const std::uint32_t a = at(r, c), bb = at(r + 1, c),
                            cc = at(r + 1, c + 1), dd = at(r, c + 1);
        mesh.indices.insert(mesh.indices.end(), {a, bb, cc, a, cc, dd});
      }
    }
  }
  internal::ComputeNormals(&mesh);
  if (res.two_sided) internal::AddBackSide(&mesh);
  const std::string material_name =
      whorl.tepal ? "tepal" : ToString(whorl.kind);
  const int material = b.Material(material_name, shape.color);
  std::map<std::string, double> numbers{
      {"connate", 1}, {"count", n}, {"tube_fraction", tube}};
  std::map<std::string, std::string> strings;
  if (whorl.tepal) strings["tepal"] = "1";
  b.AddNode(FusedName(whorl) + "_w" + std::to_string(w), std::move(mesh),
            material, whorl.kind, w, 0, numbers, strings);
  b.placed[w] = std::move(laminae);
  b.Count(whorl.kind, n);
}

void BuildStamens(Builder& b,
                  const Receptacle& rec,
                  const FloralDiagram& diagram,
                  const Whorl& whorl,
                  int w,
                  const std::vector<DiagramOrgan>& organs) {
  const StamenShape& shape = b.d.stamen;
  TriangleMesh filament, anther;
  StamenMeshes(shape, b.o.resolution, &filament, &anther);
  const int m_filament = b.Material("filament", shape.color);
  const int m_anther = b.Material("anther", shape.anther_color);
  const std::vector<PlacedLamina>* hosts = nullptr;
  bool host_connate = false;
  if (whorl.adnate_to >= 0) {
    auto it = b.placed.find(whorl.adnate_to);
    if (it != b.placed.end() && !it->second.empty()) hosts = &it->second;
    host_connate = diagram.whorls[whorl.adnate_to].connate;
  }
  for (const DiagramOrgan& organ : organs) {
    Eigen::Matrix3d rotation;
    Eigen::Vector3d origin;
    if (hosts) {
      // Borne on the host lamina of nearest azimuth, at adnation_height of
      // its length, on its adaxial face.
      const PlacedLamina* host = &(*hosts)[0];
      double best = 1e300, delta = 0.0;
      for (const PlacedLamina& h : *hosts) {
        const double dd = std::remainder(organ.angle - h.angle, 2.0 * M_PI);
        if (std::abs(dd) < best) best = std::abs(dd), delta = dd, host = &h;
      }
      const double share = M_PI / hosts->size();
      const double u =
          host_connate ? std::max(-1.0, std::min(1.0, delta / share)) : 0.0;
      origin = host->World(u, shape.adnation_height) +
               host->rotation.col(1) * shape.filament_radius;
      const double t = shape.tilt_deg * M_PI / 180.0;
      const Eigen::Vector3d z = (std::cos(t) * host->rotation.col(2) -
                                 std::sin(t) * host->rotation.col(1))
                                    .normalized();
      const Eigen::Vector3d x = host->rotation.col(0);
      rotation.col(0) = x;
      rotation.col(1) = z.cross(x).normalized();
      rotation.col(2) = z;
    } else {
      const ReceptacleFrame f = rec.FrameAtDiagram(organ.radius, organ.angle);
      rotation = OrganFrame(f, shape.tilt_deg);
      origin = f.point;
    }
    TriangleMesh fm = filament, am = anther;
    internal::Transform(rotation, organ.size, origin, &fm);
    internal::Transform(rotation, organ.size, origin, &am);
    std::map<std::string, double> numbers;
    if (whorl.adnate_to >= 0) numbers["adnate_to"] = whorl.adnate_to;
    const std::string name = OrganName(OrganKind::kStamen, w, organ.index);
    b.AddNode(name, std::move(fm), m_filament, OrganKind::kStamen, w,
              organ.index, numbers, {{"part", "filament"}});
    b.AddNode(name + "_anther", std::move(am), m_anther, OrganKind::kStamen, w,
              organ.index, numbers, {{"part", "anther"}});
  }
  b.Count(OrganKind::kStamen, static_cast<int>(organs.size()));
}

void BuildPistils(Builder& b,
                  const Receptacle& rec,
                  const Whorl& whorl,
                  int w,
                  const std::vector<DiagramOrgan>& organs) {
  const PistilShape& shape = b.d.pistil;
  const TriangleMesh templ = PistilMesh(shape, b.o.resolution);
  const int material = b.Material("pistil", shape.color);
  for (const DiagramOrgan& organ : organs) {
    const ReceptacleFrame f = rec.FrameAtDiagram(organ.radius, organ.angle);
    const Eigen::Matrix3d rotation = OrganFrame(f, shape.tilt_deg);
    TriangleMesh mesh = templ;
    internal::Transform(rotation, organ.size, f.point, &mesh);
    std::map<std::string, double> numbers;
    if (whorl.connate) numbers["carpels"] = whorl.count;
    b.AddNode(OrganName(OrganKind::kPistil, w, organ.index), std::move(mesh),
              material, OrganKind::kPistil, w, organ.index, numbers);
  }
  b.Count(OrganKind::kPistil, static_cast<int>(organs.size()));
}

}  // namespace

bool FlowerDescription::IsValid(std::string* error) const {
  std::string e;
  auto fail = [error](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!diagram.IsValid(&e)) return fail("diagram." + e);
  if (!flower::IsValid(sepal, &e)) return fail("sepal." + e);
  if (!flower::IsValid(petal, &e)) return fail("petal." + e);
  if (!flower::IsValid(tepal, &e)) return fail("tepal." + e);
  if (!flower::IsValid(bract, &e)) return fail("bract." + e);
  if (!flower::IsValid(stamen, &e)) return fail("stamen." + e);
  if (!flower::IsValid(pistil, &e)) return fail("pistil." + e);
  const ReceptacleShape& r = receptacle;
  if (!(std::isfinite(r.radius) && r.radius >= 1e-5 && r.radius <= 10.0)) {
    return fail("receptacle.radius: must be in [1e-5, 10] m");
  }
  if (!(std::isfinite(r.height) && r.height >= 1e-5 && r.height <= 10.0)) {
    return fail("receptacle.height: must be in [1e-5, 10] m");
  }
  if (!r.profile.empty()) {
    if (r.profile.size() < 2 || r.profile.size() > 10000)
      return fail("receptacle.profile: 2 to 10000 points");
    bool off_axis = false;
    for (const Eigen::Vector2d& p : r.profile) {
      if (!p.allFinite() || p.x() < 0.0 || p.cwiseAbs().maxCoeff() > 10.0) {
        return fail("receptacle.profile: points (x >= 0, y) within 10 m");
      }
      off_axis |= p.x() > 0.0;
    }
    if (!off_axis)
      return fail("receptacle.profile: every point is on the axis (x = 0)");
  }
  for (int k = 0; k < 4; ++k) {
    if (!(r.color[k] >= 0.0f && r.color[k] <= 1.0f))
      return fail("receptacle.color: components in [0, 1]");
  }
  return true;
}

FlowerDescription DefaultFlowerDescription(const FloralDiagram& diagram) {
  FlowerDescription d;
  d.diagram = diagram;
  d.sepal.length = 0.012;
  d.sepal.width = 0.007;
  d.sepal.widest_at = 0.4;
  d.sepal.tilt_deg = 10.0;
  d.sepal.color = Eigen::Vector4f(0.35f, 0.6f, 0.25f, 1.0f);
  d.petal.length = 0.02;
  d.petal.width = 0.014;
  d.petal.tilt_deg = -15.0;
  d.petal.strokes.push_back({CrossSectionStroke::Direction::kAcross,
                             {{-1.0, 0.0015}, {0.0, 0.0}, {1.0, 0.0015}},
                             0.6,
                             false,
                             0.25});
  d.tepal = d.petal;
  d.tepal.length = 0.03;
  d.tepal.width = 0.012;
  d.tepal.widest_at = 0.45;
  d.bract = d.sepal;
  d.bract.length = 0.015;
  d.bract.tilt_deg = 30.0;
  d.stamen.tilt_deg = -20.0;
  d.receptacle.radius = 0.003;
  d.receptacle.height = 0.002;
  return d;
}

bool FlowerOptions::IsValid(std::string* error) const {
  if (!resolution.IsValid(error)) return false;
  if (receptacle_segments < 3 || receptacle_segments > 1000) {
    if (error) *error = "receptacle_segments: must be in [3, 1000]";
    return false;
  }
  return true;
}

std::string FlowerSummary::BriefReport() const {
  std::ostringstream s;
  s << organs << " organs (" << sepals << " sepals, " << petals << " petals, "
    << stamens << " stamens, " << pistils << " pistils";
  if (bracts) s << ", " << bracts << " bracts";
  s << "), " << scene_nodes << " nodes, " << vertices << " vertices, "
    << triangles << " triangles, " << seconds * 1e3 << " ms";
  return s.str();
}

Status BuildFlower(const FlowerDescription& description,
                   const FlowerOptions& options,
                   Scene* scene,
                   FlowerSummary* summary) {
  const auto start = std::chrono::steady_clock::now();
  std::string error;
  if (!description.IsValid(&error)) return Status::InvalidInput(error);
  if (!options.IsValid(&error)) return Status::InvalidInput("options." + error);
  const FloralDiagram& diagram = description.diagram;
  const Receptacle rec =
      description.receptacle.profile.empty()
          ? Receptacle::Default(diagram.ovary, description.receptacle.radius,
                                description.receptacle.height)
          : Receptacle(description.receptacle.profile);
  DiagramLayout layout = LayoutFloralDiagram(diagram);
  // Indefinite whorls are filled on the receptacle surface itself (equal
  // areas on the dome), in the whorl's band.
  const std::vector<Eigen::Vector2d> profile = rec.DiagramProfile();
  const double rim = rec.rim_arc_length();
  std::map<int, std::vector<DiagramOrgan>> by_whorl;
  for (const DiagramOrgan& organ : layout.organs)
    by_whorl[organ.whorl].push_back(organ);
  for (size_t w = 0; w < diagram.whorls.size(); ++w) {
    const Whorl& whorl = diagram.whorls[w];
    if (whorl.layout != WhorlLayout::kIndefinite) continue;
    const WhorlBand& band = layout.bands[w];
    OrganFillingOptions fill;
    fill.max_organs = whorl.count;
    fill.start_angle_deg = std::isnan(whorl.phase_deg) ? 0.0 : whorl.phase_deg;
    double rho = whorl.organ_radius * rim;
    const double s0 = band.inner * rim, s1 = band.outer * rim;
    std::vector<FilledOrgan> filled = FillSurfaceOfRevolution(
        profile, s0, s1, [rho](double) { return rho; }, fill);
    if (static_cast<int>(filled.size()) < whorl.min_count) {
      rho = std::sqrt(SurfaceOfRevolutionArea(profile, s0, s1) /
                      (M_PI * whorl.min_count)) *
            0.999;
      filled = FillSurfaceOfRevolution(
          profile, s0, s1, [rho](double) { return rho; }, fill);
    }
    std::vector<DiagramOrgan>& organs = by_whorl[static_cast<int>(w)];
    organs.clear();
    for (size_t i = 0; i < filled.size(); ++i) {
      DiagramOrgan o;
      o.kind = whorl.kind;
      o.whorl = static_cast<int>(w);
      o.index = static_cast<int>(i);
      o.radius = filled[i].arc_length / rim;
      o.angle = filled[i].angle;
      o.size = whorl.size;
      organs.push_back(o);
    }
  }
  Builder b{description, options, scene, FlowerSummary(), {}, {}};
  try {
    for (int w : WhorlsOutsideIn(diagram)) {
      const Whorl& whorl = diagram.whorls[w];
      const std::vector<DiagramOrgan>& organs = by_whorl[w];
      if (organs.empty()) continue;
      switch (whorl.kind) {
        case OrganKind::kBract:
        case OrganKind::kSepal:
        case OrganKind::kPetal:
          if (whorl.connate && organs.size() > 1) {
            BuildConnateLaminae(b, rec, whorl, w, organs);
          } else {
            BuildFreeLaminae(b, rec, whorl, w, organs);
          }
          break;
        case OrganKind::kStamen:
          BuildStamens(b, rec, diagram, whorl, w, organs);
          break;
        case OrganKind::kPistil:
          BuildPistils(b, rec, whorl, w, organs);
          break;
      }
    }
  } catch (const std::invalid_argument& e) {
    return Status::InvalidInput(e.what());
  }
  SceneNode receptacle;
  receptacle.name = "receptacle";
  const TriangleMesh receptacle_mesh = rec.Mesh(options.receptacle_segments, 1);
  b.summary.vertices += receptacle_mesh.num_vertices();
  b.summary.triangles += receptacle_mesh.num_triangles();
  receptacle.mesh = scene->AddMesh(
      receptacle_mesh, b.Material("receptacle", description.receptacle.color),
      "receptacle");
  receptacle.string_metadata["organ"] = "receptacle";
  receptacle.string_metadata["flower"] = description.name;
  receptacle.number_metadata["whorl"] = -1;
  receptacle.number_metadata["index"] = 0;
  ++b.summary.scene_nodes;
  scene->nodes.push_back(std::move(receptacle));
  scene->metadata["flower"] = description.name;
  if (!description.formula.empty())
    scene->metadata["floral_formula"] = description.formula;
  scene->metadata["ovary"] = ToString(diagram.ovary);
  scene->metadata["symmetry"] = ToString(diagram.symmetry);
  b.summary.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  if (summary) *summary = b.summary;
  return Status::Ok();
}

Status BuildFlowerMesh(const FlowerDescription& description,
                       const FlowerOptions& options,
                       TriangleMesh* mesh,
                       FlowerSummary* summary) {
  Scene scene;
  const Status s = BuildFlower(description, options, &scene, summary);
  if (!s.ok()) return s;
  *mesh = scene.Merged();
  return Status::Ok();
}

}  // namespace flower
}  // namespace plantkit
