#include "plantkit/modeling/canopy/organ_template.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "plantkit/data_formats/scene.h"
#include "plantkit/data_formats/scene_io.h"
#include "plantkit/modeling/flower/flower_description.h"
#include "plantkit/modeling/flower/flower_model.h"
#include "plantkit/modeling/inflorescence/inflorescence_model.h"
#include "plantkit/modeling/inflorescence/inflorescence_pattern.h"
#include "plantkit/modeling/inflorescence/inflorescence_spec.h"

namespace plantkit {
namespace canopy {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Vertex normals as the area-weighted mean of the face normals.
void ComputeNormals(TriangleMesh* m) {
  m->normals.assign(m->positions.size(), Eigen::Vector3f::Zero());
  for (size_t t = 0; t + 2 < m->indices.size(); t += 3) {
    const uint32_t a = m->indices[t], b = m->indices[t + 1],
                   c = m->indices[t + 2];
    const Eigen::Vector3f n = (m->positions[b] - m->positions[a])
                                  .cross(m->positions[c] - m->positions[a]);
    m->normals[a] += n;
    m->normals[b] += n;
    m->normals[c] += n;
  }
  for (Eigen::Vector3f& n : m->normals) {
    const float len = n.norm();
    n = len > 0 ? Eigen::Vector3f(n / len) : Eigen::Vector3f::UnitZ();
  }
}

// Closed surfaces must face outward: flip every triangle when the signed
// volume is negative (whatever order the rings were laid in).
void OrientOutward(TriangleMesh* m) {
  double volume = 0.0;
  for (size_t t = 0; t + 2 < m->indices.size(); t += 3) {
    const Eigen::Vector3d a = m->positions[m->indices[t]].cast<double>();
    const Eigen::Vector3d b = m->positions[m->indices[t + 1]].cast<double>();
    const Eigen::Vector3d c = m->positions[m->indices[t + 2]].cast<double>();
    volume += a.dot(b.cross(c));
  }
  if (volume < 0)
    for (size_t t = 0; t + 2 < m->indices.size(); t += 3)
      std::swap(m->indices[t + 1], m->indices[t + 2]);
}

// Beta-like outline s^a (1 - s)^b normalised to a greatest width of 1.
double BetaOutline(double s, double a, double b) {
  if (s <= 0 || s >= 1) return 0.0;
  const double peak = a / (a + b);
  const double max = std::pow(peak, a) * std::pow(1 - peak, b);
  return std::pow(s, a) * std::pow(1 - s, b) / max;
}

Status Bad(const std::string& source,
           size_t index,
           const std::string& key,
           const std::string& what) {
  return Status::InvalidInput(source + ": /organs/templates/" +
                              std::to_string(index) + "/" + key + ": " + what);
}

// Applies the linear map `r` to positions and normals (a rotation: normals
// turn with the positions).
void Rotate(const Eigen::Matrix3f& r, TriangleMesh* m) {
  for (Eigen::Vector3f& p : m->positions) p = r * p;
  for (Eigen::Vector3f& n : m->normals) n = r * n;
}

// The modellers build flowers and inflorescences facing +Z; the organ frame
// faces +X: (x, y, z) -> (z, y, -x), a quarter turn about +Y.
const Eigen::Matrix3f& ZToX() {
  static const Eigen::Matrix3f r = [] {
    Eigen::Matrix3f m;
    m << 0, 0, 1, 0, 1, 0, -1, 0, 0;
    return m;
  }();
  return r;
}

// Moves positions by `offset` (organ frame) in the whole mesh and each part.
void Shift(const Eigen::Vector3f& offset, OrganTemplate* t) {
  for (Eigen::Vector3f& p : t->mesh.positions) p += offset;
  for (OrganPart& part : t->parts)
    for (Eigen::Vector3f& p : part.mesh.positions) p += offset;
}

void RotateAll(const Eigen::Matrix3f& r, OrganTemplate* t) {
  Rotate(r, &t->mesh);
  for (OrganPart& part : t->parts) Rotate(r, &part.mesh);
}

// A modeller's scene as the template's whole mesh and parts (parts only
// when there are two materials or more: one material is one mesh).
void TakeScene(const Scene& scene, OrganTemplate* t) {
  t->mesh = scene.Merged();
  t->parts = PartsOfScene(scene);
  if (t->parts.size() < 2) t->parts.clear();
}

// A file template in the organ frame.
Status LoadFileTemplate(const OrganTemplateSpec& spec,
                        const std::string& path,
                        const std::string& source,
                        size_t index,
                        OrganTemplate* t) {
  const bool is_json =
      path.size() > 5 && (path.rfind(".json") == path.size() - 5);
  if (is_json) {
    // A flower description, each organ kind keeping its colour.
    flower::FlowerDescription description;
    Status s = flower::ReadFlowerDescription(path, &description);
    if (!s.ok())
      return Bad(source, index, "file", "'" + spec.file + "': " + s.message());
    Scene scene;
    s = flower::BuildFlower(description, flower::FlowerOptions(), &scene);
    if (!s.ok())
      return Bad(source, index, "file", "'" + spec.file + "': " + s.message());
    TakeScene(scene, t);
    // The receptacle's pedicel end hangs below the flower's origin: it is
    // the insertion, so it goes to x = 0.
    float base = 0.0f;
    for (const Eigen::Vector3f& p : t->mesh.positions)
      base = std::min(base, p.z());
    RotateAll(ZToX(), t);
    Shift(Eigen::Vector3f(-base, 0, 0), t);
  } else {
    Scene scene;
    const Status s = ReadScene(path, &scene);
    if (!s.ok())
      return Bad(source, index, "file",
                 "cannot read '" + spec.file + "': " + s.message());
    t->mesh = scene.Merged();
  }
  if (t->mesh.empty())
    return Bad(source, index, "file", "'" + spec.file + "' has no triangle");
  if (spec.file_scale != 1.0) {
    const float k = static_cast<float>(spec.file_scale);
    for (Eigen::Vector3f& p : t->mesh.positions) p *= k;
    for (OrganPart& part : t->parts)
      for (Eigen::Vector3f& p : part.mesh.positions) p *= k;
  }
  return Status::Ok();
}

// An inflorescence (spec JSON or preset) in the organ frame: its main axis,
// base to tip, turned onto +X with the base at the origin.
Status LoadInflorescenceTemplate(const OrganTemplateSpec& spec,
                                 const std::string& base_directory,
                                 const std::string& source,
                                 size_t index,
                                 OrganTemplate* t) {
  const std::string& name = spec.inflorescence;
  const bool is_json =
      name.size() > 5 && (name.rfind(".json") == name.size() - 5);
  inflorescence::InflorescenceSpec infl;
  std::vector<inflorescence::FlowerModel> models;
  if (is_json) {
    const std::string path = name[0] == '/' || base_directory.empty()
                                 ? name
                                 : base_directory + "/" + name;
    Status s = inflorescence::ReadInflorescenceSpec(path, &infl);
    if (s.ok()) s = inflorescence::LoadFlowerModels(infl.flowers, &models);
    if (!s.ok())
      return Bad(source, index, "inflorescence",
                 "'" + name + "': " + s.message());
  } else {
    if (!inflorescence::InflorescencePreset(name, &infl.pattern))
      return Bad(source, index, "inflorescence",
                 "unknown preset '" + name +
                     "' (a spec file ends in .json; presets: plantkit "
                     "inflorescence --list-presets)");
    models = inflorescence::DefaultFlowerModels();
  }
  Scene scene;
  inflorescence::InflorescenceSummary summary;
  const Status s = inflorescence::BuildInflorescence(
      infl.pattern, models, inflorescence::InflorescenceOptions(), &scene,
      &summary);
  if (!s.ok())
    return Bad(source, index, "inflorescence",
               "'" + name + "': " + s.message());
  // The main axis is the layout's first piece (monopodial axis or first
  // cyme unit), from the origin.
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  inflorescence::InflorescenceLayout layout;
  try {
    layout = inflorescence::LayoutInflorescence(
        infl.pattern, static_cast<int>(models.size()));
  } catch (const std::invalid_argument& e) {
    return Bad(source, index, "inflorescence", "'" + name + "': " + e.what());
  }
  if (!layout.axes.empty() && layout.axes[0].points.size() > 1) {
    const Eigen::Vector3d d =
        layout.axes[0].points.back() - layout.axes[0].points.front();
    if (d.norm() > 1e-12) axis = d.normalized();
  }
  TakeScene(scene, t);
  t->flowers = summary.flowers;
  const Eigen::Matrix3d turn =
      ZToX().cast<double>() *
      Eigen::Quaterniond::FromTwoVectors(axis, Eigen::Vector3d::UnitZ())
          .toRotationMatrix();
  RotateAll(turn.cast<float>(), t);
  for (const inflorescence::FlowerPlacement& f : layout.flowers)
    t->flower_bases.push_back(turn * f.position);
  return Status::Ok();
}

}  // namespace

std::vector<OrganPart> PartsOfScene(const Scene& scene) {
  const std::vector<Eigen::Affine3d> world = scene.WorldTransforms();
  std::map<int, size_t> by_material;
  std::vector<int> material_of;
  std::vector<OrganPart> parts;
  for (size_t k = 0; k < scene.nodes.size(); ++k) {
    if (scene.nodes[k].mesh < 0) continue;
    const int material = scene.MaterialOf(static_cast<int>(k));
    auto it = by_material.find(material);
    if (it == by_material.end()) {
      it = by_material.emplace(material, parts.size()).first;
      parts.emplace_back();
      material_of.push_back(material);
      if (material >= 0)
        parts.back().color = scene.materials[material].base_color;
    }
    parts[it->second].mesh.Append(scene.WorldMesh(static_cast<int>(k), world));
  }
  // Names: the organ word of the material ("Malus blossom/petal" -> petal),
  // with its first segment when two materials end alike ("bud/.../petal").
  auto segment = [&](int material, bool last) -> std::string {
    if (material < 0) return "part";
    const std::string& n = scene.materials[material].name;
    const size_t cut = last ? n.find_last_of('/') : n.find('/');
    if (cut == std::string::npos) return n;
    return last ? n.substr(cut + 1) : n.substr(0, cut);
  };
  std::map<std::string, int> uses;
  for (int m : material_of) ++uses[segment(m, true)];
  for (size_t i = 0; i < parts.size(); ++i) {
    const std::string last = segment(material_of[i], true);
    parts[i].name =
        uses[last] > 1 ? segment(material_of[i], false) + "/" + last : last;
  }
  return parts;
}

bool OutlineWidth(const std::string& outline, double s, double* width) {
  double a = 0.5, b = 0.5;
  if (outline == "elliptic") {
    a = b = 0.5;
  } else if (outline == "ovate") {
    a = 0.5, b = 1.0;  // widest at a third from the base
  } else if (outline == "obovate") {
    a = 1.0, b = 0.5;
  } else if (outline == "lanceolate") {
    a = 0.45, b = 1.4;
  } else if (outline == "linear") {
    a = 0.08, b = 0.08;
  } else if (outline == "cordate") {
    a = 0.3, b = 1.1;
  } else {
    return false;
  }
  *width = BetaOutline(s, a, b);
  return true;
}

TriangleMesh LeafBladeMesh(double length,
                           double length_width_ratio,
                           const std::string& outline,
                           double midrib_bend_deg,
                           int segments) {
  TriangleMesh m;
  segments = std::max(2, segments);
  const double half_width = 0.5 * length / length_width_ratio;
  const double bend = midrib_bend_deg * kPi / 180.0;
  constexpr int kAcross = 4;  // margin, half, midrib, half, margin
  for (int i = 0; i <= segments; ++i) {
    const double s = static_cast<double>(i) / segments;
    // Midrib on a circular arc of total turn `bend`, tip toward -Z.
    double x = s * length, z = 0.0;
    if (std::fabs(bend) > 1e-9) {
      const double r = length / bend;
      x = r * std::sin(bend * s);
      z = -r * (1.0 - std::cos(bend * s));
    }
    double w = 0.0;
    OutlineWidth(outline, s, &w);
    // The tip and base keep a hair of width so no triangle is degenerate.
    w = std::max(w, 1e-3);
    for (int j = 0; j <= kAcross; ++j) {
      const double t = 2.0 * j / kAcross - 1.0;  // -1 .. 1 across
      m.positions.emplace_back(static_cast<float>(x),
                               static_cast<float>(t * w * half_width),
                               static_cast<float>(z));
      m.uvs.emplace_back(static_cast<float>(0.5 * (t + 1.0)),
                         static_cast<float>(s));
    }
  }
  const int row = kAcross + 1;
  for (int i = 0; i < segments; ++i) {
    for (int j = 0; j < kAcross; ++j) {
      const uint32_t a = i * row + j, b = a + 1, c = a + row, d = c + 1;
      // Upper face (+Z) counter-clockwise: x forward, y to the left.
      m.indices.insert(m.indices.end(), {a, d, b, a, c, d});
    }
  }
  ComputeNormals(&m);
  return m;
}

TriangleMesh RevolutionMesh(const std::vector<Eigen::Vector2d>& profile,
                            int segments) {
  TriangleMesh m;
  segments = std::max(3, segments);
  std::vector<int> first(profile.size());
  std::vector<bool> apex(profile.size());
  for (size_t k = 0; k < profile.size(); ++k) {
    first[k] = m.num_vertices();
    apex[k] = profile[k].y() < 1e-9;
    const int n = apex[k] ? 1 : segments;
    for (int j = 0; j < n; ++j) {
      const double phi = 2.0 * kPi * j / segments;
      const double r = apex[k] ? 0.0 : profile[k].y();
      m.positions.emplace_back(static_cast<float>(profile[k].x()),
                               static_cast<float>(r * std::cos(phi)),
                               static_cast<float>(r * std::sin(phi)));
      m.uvs.emplace_back(
          static_cast<float>(static_cast<double>(j) / segments),
          static_cast<float>(static_cast<double>(k) / (profile.size() - 1)));
    }
  }
  for (size_t k = 0; k + 1 < profile.size(); ++k) {
    if (apex[k] && apex[k + 1]) continue;
    for (int j = 0; j < segments; ++j) {
      const uint32_t j1 = (j + 1) % segments;
      if (apex[k]) {
        m.indices.insert(m.indices.end(),
                         {static_cast<uint32_t>(first[k]), first[k + 1] + j1,
                          first[k + 1] + uint32_t(j)});
      } else if (apex[k + 1]) {
        m.indices.insert(m.indices.end(),
                         {first[k] + uint32_t(j), first[k] + j1,
                          static_cast<uint32_t>(first[k + 1])});
      } else {
        const uint32_t a = first[k] + j, b = first[k] + j1,
                       c = first[k + 1] + j, d = first[k + 1] + j1;
        m.indices.insert(m.indices.end(), {a, b, d, a, d, c});
      }
    }
  }
  OrientOutward(&m);
  ComputeNormals(&m);
  return m;
}

TriangleMesh BudMesh(double length,
                     double radius,
                     const std::string& kind,
                     int segments) {
  // Ogive: a short cylinder-like base then an elliptic taper to the point.
  double c = 0.35, r = radius;
  if (kind == "flower") c = 0.45, r = radius * 1.4;
  if (kind == "axillary") r = radius * 0.7;
  std::vector<Eigen::Vector2d> profile = {{0.0, 0.0}};
  const int n = std::max(4, segments);
  for (int i = 0; i <= n; ++i) {
    const double s = static_cast<double>(i) / n;
    double rad = s < c ? r * (0.7 + 0.3 * s / c)
                       : r * std::sqrt(std::max(
                                 0.0, 1.0 - std::pow((s - c) / (1.0 - c), 2)));
    profile.emplace_back(s * length, i == n ? 0.0 : rad);
  }
  return RevolutionMesh(profile, segments);
}

std::vector<Eigen::Vector2d> PomeProfile(double length, double radius) {
  std::vector<Eigen::Vector2d> profile;
  constexpr int kSteps = 12;
  for (int i = 0; i <= kSteps; ++i) {
    const double s = static_cast<double>(i) / kSteps;
    const double r = radius * std::pow(std::sin(kPi * s), 0.6);
    profile.emplace_back(s * length, (i == 0 || i == kSteps) ? 0.0 : r);
  }
  return profile;
}

TriangleMesh PlaceholderFlowerMesh(double radius, int petals, int segments) {
  // A short receptacle, then petals cupped 25 deg toward +X.
  const double x0 = 0.15 * radius;
  TriangleMesh m = RevolutionMesh(
      {{0.0, 0.0}, {0.0, 0.08 * radius}, {x0, 0.15 * radius}, {x0, 0.0}},
      std::max(3, segments));
  const double cup = 25.0 * kPi / 180.0;
  const int n = std::max(6, segments);
  for (int k = 0; k < petals; ++k) {
    const double phi = 2.0 * kPi * k / petals;
    const Eigen::Vector3d radial(0, std::cos(phi), std::sin(phi));
    const Eigen::Vector3d tangent(0, -std::sin(phi), std::cos(phi));
    auto at = [&](double u, double v) {
      Eigen::Vector3d p = radial * (u * std::cos(cup)) + tangent * v;
      p.x() += x0 + u * std::sin(cup);
      return p;
    };
    TriangleMesh petal;
    petal.positions.push_back(at(0.5 * radius, 0).cast<float>());
    petal.uvs.emplace_back(0.5f, 0.5f);
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * kPi * i / n;
      petal.positions.push_back(
          at(0.5 * radius * (1 + std::cos(a)), 0.25 * radius * std::sin(a))
              .cast<float>());
      petal.uvs.emplace_back(static_cast<float>(0.5 + 0.5 * std::cos(a)),
                             static_cast<float>(0.5 + 0.5 * std::sin(a)));
    }
    for (int i = 0; i < n; ++i)
      petal.indices.insert(petal.indices.end(),
                           {0u, static_cast<uint32_t>(1 + i),
                            static_cast<uint32_t>(1 + (i + 1) % n)});
    // The petal faces +X (toward where the flower looks).
    const Eigen::Vector3f n0 =
        (petal.positions[1] - petal.positions[0])
            .cross(petal.positions[2] - petal.positions[0]);
    if (n0.x() < 0)
      for (size_t t = 0; t < petal.indices.size(); t += 3)
        std::swap(petal.indices[t + 1], petal.indices[t + 2]);
    ComputeNormals(&petal);
    m.Append(petal);
  }
  return m;
}

TriangleMesh PetioleMesh(double length, double radius) {
  TriangleMesh m;
  constexpr int kSides = 4;
  for (int ring = 0; ring < 2; ++ring) {
    for (int j = 0; j < kSides; ++j) {
      const double phi = 2.0 * kPi * (j + 0.5) / kSides;
      m.positions.emplace_back(static_cast<float>(ring * length),
                               static_cast<float>(radius * std::cos(phi)),
                               static_cast<float>(radius * std::sin(phi)));
      m.uvs.emplace_back(static_cast<float>(static_cast<double>(j) / kSides),
                         static_cast<float>(ring));
    }
  }
  for (uint32_t j = 0; j < kSides; ++j) {
    const uint32_t j1 = (j + 1) % kSides;
    m.indices.insert(m.indices.end(),
                     {j, j1, kSides + j1, j, kSides + j1, kSides + j});
  }
  // Outward: the side normal must point away from the axis.
  const Eigen::Vector3f a = m.positions[m.indices[0]],
                        b = m.positions[m.indices[1]],
                        c = m.positions[m.indices[2]];
  const Eigen::Vector3f centre = (a + b + c) / 3.0f;
  if ((b - a).cross(c - a).dot(Eigen::Vector3f(0, centre.y(), centre.z())) < 0)
    for (size_t t = 0; t < m.indices.size(); t += 3)
      std::swap(m.indices[t + 1], m.indices[t + 2]);
  ComputeNormals(&m);
  return m;
}

Status BuildOrganTemplates(const CanopySpec& canopy,
                           const std::string& source,
                           std::vector<OrganTemplate>* templates) {
  std::vector<OrganTemplate> out;
  for (size_t i = 0; i < canopy.templates.size(); ++i) {
    const OrganTemplateSpec& spec = canopy.templates[i];
    OrganTemplate t;
    t.name = spec.name;
    t.organ = spec.organ;
    t.position = spec.position;
    t.stage = spec.stage;
    t.color = spec.color;
    if (spec.shape == "leaf") {
      t.mesh = LeafBladeMesh(spec.length, spec.length_width_ratio, spec.outline,
                             spec.midrib_bend_deg, spec.segments);
    } else if (spec.shape == "bud") {
      t.mesh = BudMesh(spec.length, spec.radius, spec.bud_kind, spec.segments);
    } else if (spec.shape == "fruit") {
      t.mesh = RevolutionMesh(spec.profile.empty()
                                  ? PomeProfile(spec.length, spec.radius)
                                  : spec.profile,
                              spec.segments);
    } else if (spec.shape == "flower") {
      t.mesh = PlaceholderFlowerMesh(spec.radius, spec.petals, spec.segments);
    } else if (spec.shape == "inflorescence") {
      const Status s =
          LoadInflorescenceTemplate(spec, canopy.base_directory, source, i, &t);
      if (!s.ok()) return s;
    } else {
      const std::string path = spec.file.empty() || spec.file[0] == '/' ||
                                       canopy.base_directory.empty()
                                   ? spec.file
                                   : canopy.base_directory + "/" + spec.file;
      const Status s = LoadFileTemplate(spec, path, source, i, &t);
      if (!s.ok()) return s;
    }
    Eigen::Vector3f lo, hi;
    t.mesh.Bounds(&lo, &hi);
    // Parametric blades keep their midrib length (the arc, not the chord);
    // other shapes measure their extent along +X.
    t.length = spec.shape == "leaf" ? spec.length : hi.x();
    t.width = hi.y() - lo.y();
    if (!(t.length > 0) || t.mesh.empty())
      return Bad(source, i,
                 spec.shape == "file"            ? "file"
                 : spec.shape == "inflorescence" ? "inflorescence"
                                                 : "shape",
                 "template '" + spec.name +
                     "' has no extent along +X (the organ axis)");
    out.push_back(std::move(t));
  }
  *templates = std::move(out);
  return Status::Ok();
}

}  // namespace canopy
}  // namespace plantkit
