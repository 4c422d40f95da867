#include "plantkit/modeling/texture/scene_textures.h"

#include <cstdio>
#include <map>

#include "plantkit/data_formats/texture_image.h"
#include "plantkit/modeling/texture/procedural_texture.h"

namespace plantkit {
namespace texture {
namespace {

// FNV-1a: a seed per material name that does not depend on the material's
// place in the scene or on the standard library's hash.
std::uint64_t NameHash(const std::string& name) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : name) h = (h ^ c) * 1099511628211ULL;
  return h;
}

bool StartsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

// What one material is drawn from.
struct Source {
  enum Kind { kNone, kBark, kLeaf, kPetal, kFruit } kind = kNone;
  std::string file;   ///< species-relative image path, "" = procedural
  std::string where;  ///< JSON path of the file member, for errors
  bool species_relative = true;  ///< else as given (cwd or absolute)
  BranchType branch = BranchType::kTrunk;
  const OrganTemplateSpec* spec = nullptr;
};

Source SourceOf(const Species& species, const Material& m) {
  Source s;
  if (StartsWith(m.name, "bark_")) {
    // "bark_<type>" or an edited axis' "bark_<type>/<colour>/<image>".
    if (!FromString(m.name.substr(5, m.name.find('/') - 5), &s.branch))
      return s;
    s.kind = Source::kBark;
    if (!m.image_file.empty()) {
      s.file = m.image_file;
      s.species_relative = false;
      return s;
    }
    for (size_t i = 0; i < species.branch_types.size(); ++i) {
      if (species.branch_types[i].type != s.branch || m.procedural_image)
        continue;
      s.file = species.branch_types[i].texture;
      s.where = "/branch_types/" + std::to_string(i) + "/texture";
    }
    return s;
  }
  if (!StartsWith(m.name, "organ_")) return s;
  std::string name = m.name.substr(6);
  std::string part;  // a part of a template of several materials
  const size_t slash = name.find('/');
  if (slash != std::string::npos) {
    part = name.substr(name.rfind('/') + 1);  // "bud/petal" -> petal
    name.resize(slash);
  }
  const std::vector<OrganTemplateSpec>& list = species.canopy.templates;
  for (size_t i = 0; i < list.size(); ++i) {
    if (list[i].name != name) continue;
    s.spec = &list[i];
    if (!part.empty()) {
      // A flower's (or cluster's) petals and sepals get the petal gradient
      // in their own colour; stamens, pistils and stalks stay plain. The
      // template's image is drawn for a whole organ, not for one part.
      s.kind = part == "petal" || part == "sepal" || part == "tepal"
                   ? Source::kPetal
                   : Source::kNone;
      return s;
    }
    s.file = list[i].texture;
    s.where = "/organs/templates/" + std::to_string(i) + "/texture";
    const std::string& organ = list[i].organ;
    if (organ == "leaf" || organ == "leaflet")
      s.kind = list[i].shape == "leaf" || !s.file.empty() ? Source::kLeaf
                                                          : Source::kFruit;
    else if (organ == "flower")
      s.kind = Source::kPetal;
    else
      s.kind = Source::kFruit;
    return s;
  }
  return s;
}

std::string Resolve(const Species& species, const std::string& file) {
  const std::string& dir = species.canopy.base_directory;
  if (file.empty() || file[0] == '/' || dir.empty()) return file;
  return dir == "/" ? "/" + file : dir + "/" + file;
}

Status Draw(const Source& src,
            const Material& m,
            const ProceduralTextureOptions& o,
            TextureImage* image) {
  const Eigen::Vector3f color = m.base_color.head<3>();
  switch (src.kind) {
    case Source::kBark:
      return BarkTexture(BarkParametersFor(src.branch, color), o, image);
    case Source::kLeaf: {
      LeafParameters leaf;
      leaf.color = color;
      if (src.spec) leaf.outline = src.spec->outline;
      return LeafTexture(leaf, o, image);
    }
    case Source::kPetal:
      return PetalTexture(color, o, image);
    default:
      return FruitTexture(color, o, image);
  }
}

}  // namespace

bool SceneTextureOptions::IsValid(std::string* error) const {
  if (size < 4 || size > 4096 || !IsPowerOfTwo(size)) {
    if (error)
      *error = "texture size = " + std::to_string(size) +
               " (must be a power of two in [4, 4096])";
    return false;
  }
  return true;
}

std::string SceneTextureSummary::BriefReport() const {
  char mb[32];
  std::snprintf(mb, sizeof(mb), "%.2f MB", bytes / 1e6);
  std::string out = std::to_string(procedural + from_files) + " textures (" +
                    std::to_string(procedural) + " procedural, " +
                    std::to_string(from_files) + " from files) on " +
                    std::to_string(materials) + " materials, " + mb;
  if (skipped_no_uvs > 0)
    out += "; " + std::to_string(skipped_no_uvs) +
           " materials without UVs left plain";
  return out;
}

Status AddSceneTextures(const Species& species,
                        const std::vector<canopy::OrganTemplate>& templates,
                        const std::string& source,
                        const SceneTextureOptions& options,
                        Scene* scene,
                        SceneTextureSummary* summary) {
  std::string error;
  if (!options.IsValid(&error))
    return Status::InvalidInput("AddSceneTextures: " + error);
  Scene out = *scene;
  SceneTextureSummary sum;
  // Materials whose every mesh has UVs (a texture needs TEXCOORD_0).
  std::vector<int> meshes_of(out.materials.size(), 0);
  std::vector<bool> has_uvs(out.materials.size(), true);
  for (const SceneMesh& mesh : out.meshes) {
    if (mesh.material < 0 ||
        mesh.material >= static_cast<int>(out.materials.size()))
      continue;
    ++meshes_of[mesh.material];
    if (mesh.geometry.uvs.size() != mesh.geometry.positions.size())
      has_uvs[mesh.material] = false;
  }
  std::map<std::string, int> file_texture;  // resolved path -> texture
  std::vector<bool> textured_now(out.materials.size(), false);
  for (size_t k = 0; k < out.materials.size(); ++k) {
    Material& m = out.materials[k];
    if (m.base_color_texture >= 0 || meshes_of[k] == 0) continue;
    const Source src = SourceOf(species, m);
    if (src.kind == Source::kNone) continue;
    if (!has_uvs[k]) {
      ++sum.skipped_no_uvs;
      continue;
    }
    TextureImage image;
    bool alpha = false;
    if (!src.file.empty()) {
      const std::string path =
          src.species_relative ? Resolve(species, src.file) : src.file;
      auto found = file_texture.find(path);
      if (found == file_texture.end()) {
        SceneTexture t;
        Status s = ReadImageFile(path, &image, &t.data);
        if (!s.ok() && !src.species_relative)
          return Status::InvalidInput("plant: texture '" + src.file +
                                      "' set on " + ToString(src.branch) +
                                      " branches: " + s.message());
        if (!s.ok())
          return Status::InvalidInput(source + ": " + src.where + ": '" +
                                      src.file + "': " + s.message());
        t.name = m.name;
        t.mime_type = ImageMimeType(t.data);
        t.width = image.width;
        t.height = image.height;
        t.repeat = src.kind == Source::kBark;
        sum.bytes += static_cast<std::int64_t>(t.data.size());
        ++sum.from_files;
        out.textures.push_back(std::move(t));
        found = file_texture.emplace(path, out.textures.size() - 1).first;
        alpha = image.HasTransparency();
      } else {
        alpha = false;
        // The same image already read: its transparency decides again.
        TextureImage again;
        if (DecodeImage(out.textures[found->second].data, path, &again).ok())
          alpha = again.HasTransparency();
      }
      m.base_color_texture = found->second;
    } else {
      ProceduralTextureOptions o;
      o.width = o.height = options.size;
      o.seed = options.seed ^ NameHash(m.name);
      Status s = Draw(src, m, o, &image);
      if (!s.ok()) return Status::Internal(m.name + ": " + s.message());
      SceneTexture t;
      t.name = m.name;
      s = EncodePng(image, &t.data);
      if (!s.ok()) return s;
      t.width = image.width;
      t.height = image.height;
      t.repeat = src.kind == Source::kBark;
      alpha = image.HasTransparency();
      sum.bytes += static_cast<std::int64_t>(t.data.size());
      ++sum.procedural;
      out.textures.push_back(std::move(t));
      m.base_color_texture = static_cast<int>(out.textures.size()) - 1;
    }
    ++sum.materials;
    textured_now[k] = true;
    // The colour is in the image; the factor would darken it twice.
    m.base_color = Eigen::Vector4f(1.0f, 1.0f, 1.0f, 1.0f);
    m.alpha_mask = alpha;
    m.double_sided = src.kind == Source::kLeaf || src.kind == Source::kPetal;
  }
  // Parametric blades sample a leaf picture (LeafImageUv), so the image's
  // alpha draws the outline; a petiole in front of the blade
  // (TemplateWithPetiole puts its vertices first) samples the base of the
  // midrib, not the transparent surround.
  std::map<std::string, size_t> template_vertices;
  for (const canopy::OrganTemplate& t : templates)
    template_vertices["organ_" + t.name] = t.mesh.positions.size();
  for (SceneMesh& mesh : out.meshes) {
    if (mesh.material < 0 ||
        mesh.material >= static_cast<int>(textured_now.size()) ||
        !textured_now[mesh.material])
      continue;
    const Material& m = out.materials[mesh.material];
    const Source src = SourceOf(species, m);
    if (src.kind != Source::kLeaf || !src.spec || src.spec->shape != "leaf")
      continue;
    const size_t n = mesh.geometry.positions.size();
    auto it = template_vertices.find(m.name);
    const size_t blade = it != template_vertices.end() ? it->second : n;
    const size_t petiole = n > blade ? n - blade : 0;
    for (size_t v = 0; v < n; ++v) {
      Eigen::Vector2f& uv = mesh.geometry.uvs[v];
      if (v < petiole)
        uv = Eigen::Vector2f(0.5f, 0.03f);
      else
        LeafImageUv(src.spec->outline, uv, &uv);
    }
  }
  *scene = std::move(out);
  if (summary) *summary = sum;
  return Status::Ok();
}

Status SpeciesTextures(const Species& species,
                       const std::string& source,
                       const SceneTextureOptions& options,
                       std::vector<SceneTexture>* textures,
                       SceneTextureSummary* summary) {
  // One UV-mapped triangle per material stands in for the plant.
  TriangleMesh triangle;
  triangle.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  triangle.uvs = {{0, 0}, {1, 0}, {0, 1}};
  triangle.indices = {0, 1, 2};
  Scene scene;
  for (const BranchTypeProperties& p : species.branch_types)
    scene.AddMeshNode(
        "bark", triangle,
        scene.FindOrAddMaterial("bark_" + ToString(p.type), p.color));
  for (const OrganTemplateSpec& t : species.canopy.templates)
    scene.AddMeshNode("organ", triangle,
                      scene.FindOrAddMaterial("organ_" + t.name, t.color));
  Status s = AddSceneTextures(species, {}, source, options, &scene, summary);
  if (!s.ok()) return s;
  *textures = std::move(scene.textures);
  return Status::Ok();
}

}  // namespace texture
}  // namespace plantkit
