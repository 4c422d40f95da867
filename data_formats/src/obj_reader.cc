// Wavefront OBJ + MTL reader. Vertices are de-duplicated per node on their
// (v, vt, vn) triple so each SceneNode gets per-vertex attributes.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "plantkit/data_formats/atomic_file.h"
#include "scene_io_internal.h"

namespace plantkit {
namespace {

using std::string_view;

bool IsSpace(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

string_view Trim(string_view s) {
  while (!s.empty() && IsSpace(s.front())) s.remove_prefix(1);
  while (!s.empty() && IsSpace(s.back())) s.remove_suffix(1);
  return s;
}

// Splits off the next whitespace-separated token of `*rest`.
string_view NextToken(string_view* rest) {
  size_t i = 0;
  while (i < rest->size() && IsSpace((*rest)[i])) ++i;
  size_t j = i;
  while (j < rest->size() && !IsSpace((*rest)[j])) ++j;
  const string_view token = rest->substr(i, j - i);
  rest->remove_prefix(j);
  return token;
}

bool ParseFloat(string_view token, float* value) {
  if (token.empty()) return false;
  if (token.front() == '+') token.remove_prefix(1);
  const auto r =
      std::from_chars(token.data(), token.data() + token.size(), *value);
  return r.ec == std::errc() && r.ptr == token.data() + token.size() &&
         std::isfinite(*value);
}

bool ParseInt(string_view token, long long* value) {
  if (token.empty()) return false;
  if (token.front() == '+') token.remove_prefix(1);
  const auto r =
      std::from_chars(token.data(), token.data() + token.size(), *value);
  return r.ec == std::errc() && r.ptr == token.data() + token.size();
}

struct Triple {
  long long v, t, n;  // 0-based, -1 when absent
  bool operator==(const Triple& o) const {
    return v == o.v && t == o.t && n == o.n;
  }
};
struct TripleHash {
  size_t operator()(const Triple& k) const {
    std::uint64_t h = static_cast<std::uint64_t>(k.v) * 0x9E3779B97F4A7C15ull;
    h ^= static_cast<std::uint64_t>(k.t) + 0x7F4A7C159E3779B9ull + (h << 6) +
         (h >> 2);
    h ^= static_cast<std::uint64_t>(k.n) + 0x94D049BB133111EBull + (h << 6) +
         (h >> 2);
    return static_cast<size_t>(h);
  }
};

// Local vertex ids of one node by (v, vt, vn). Most files use a position with
// one or a few vt/vn, so each position index heads a short chain in flat
// arrays (no allocation per vertex, unlike a node-based map); a position used
// with more than kChain combinations continues in a hash map, so a hostile
// file cannot make the chains quadratic. A generation stamp empties the
// arrays for the next node in O(1).
class VertexIds {
 public:
  // The id of `key` among keys[0 .. next_id), or next_id (inserted = true).
  std::pair<std::uint32_t, bool> FindOrAdd(const Triple& key,
                                           std::uint32_t next_id,
                                           const std::vector<Triple>& keys) {
    const size_t v = static_cast<size_t>(key.v);
    if (v >= head_.size()) {
      const size_t size = std::max(v + 1, 2 * head_.size());
      head_.resize(size, kNone);
      stamp_.resize(size, 0);
      length_.resize(size, 0);
    }
    if (stamp_[v] != generation_) {
      stamp_[v] = generation_;
      head_[v] = kNone;
      length_[v] = 0;
    }
    for (std::uint32_t id = head_[v]; id != kNone; id = next_[id]) {
      if (keys[id] == key) return {id, false};
    }
    if (next_.size() <= next_id) next_.resize(next_id + 1, kNone);
    if (length_[v] >= kChain) {
      const auto [it, inserted] = overflow_.try_emplace(key, next_id);
      return {it->second, inserted};
    }
    next_[next_id] = head_[v];
    head_[v] = next_id;
    ++length_[v];
    return {next_id, true};
  }

  void Clear() {
    if (++generation_ == 0) {  // wrapped: stamps of 0 would look current
      std::fill(stamp_.begin(), stamp_.end(), 0);
      generation_ = 1;
    }
    next_.clear();
    overflow_.clear();
  }

 private:
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  static constexpr std::uint8_t kChain = 8;
  std::uint32_t generation_ = 1;
  std::vector<std::uint32_t> head_, stamp_, next_;
  std::vector<std::uint8_t> length_;
  std::unordered_map<Triple, std::uint32_t, TripleHash> overflow_;
};

class ObjParser {
 public:
  ObjParser(const std::string& source, Scene* scene)
      : source_(source), scene_(scene) {}

  Status Parse(const std::string& text, std::vector<std::string>* mtllibs) {
    size_t start = 0;
    while (start < text.size()) {
      size_t end = text.find('\n', start);
      if (end == std::string::npos) end = text.size();
      ++line_;
      Status status =
          ParseLine(string_view(text).substr(start, end - start), mtllibs);
      if (!status.ok()) return status;
      start = end + 1;
    }
    FinishNode();
    if (positions_.empty() && unknown_statements_ > 0) {
      return Status::InvalidInput(FileLineMessage(
          source_, first_unknown_line_,
          "not an OBJ file: no vertex, and " +
              std::to_string(unknown_statements_) +
              " statement(s) that are not OBJ, the first here"));
    }
    return Status::Ok();
  }

 private:
  static std::string Hex(unsigned char u) {
    const char* digits = "0123456789abcdef";
    return std::string{digits[u >> 4], digits[u & 15]};
  }

  // Every statement of the OBJ and free-form geometry grammar (Wavefront
  // Appendix B1); others are foreign.
  static bool IsKnownStatement(string_view key) {
    static const char* const kKeys[] = {
        "v",      "vt",         "vn",        "vp",    "f",        "l",
        "p",      "o",          "g",         "s",     "mg",       "usemtl",
        "mtllib", "cstype",     "deg",       "bmat",  "step",     "curv",
        "curv2",  "surf",       "parm",      "trim",  "hole",     "scrv",
        "sp",     "end",        "con",       "bevel", "c_interp", "d_interp",
        "lod",    "shadow_obj", "trace_obj", "ctech", "stech",    "maplib",
        "usemap", "call",       "csh"};
    for (const char* k : kKeys) {
      if (key == k) return true;
    }
    return false;
  }
  Status Error(const std::string& message) const {
    return Status::InvalidInput(FileLineMessage(source_, line_, message));
  }

  Status ParseLine(string_view line, std::vector<std::string>* mtllibs) {
    const size_t hash = line.find('#');
    if (hash != string_view::npos) line = line.substr(0, hash);
    string_view rest = line;
    const string_view key = NextToken(&rest);
    if (key.empty()) return Status::Ok();
    // Random bytes named .obj must not read as an empty mesh: a statement
    // holding a control byte is not OBJ text.
    for (char c : line) {
      const unsigned char u = static_cast<unsigned char>(c);
      if (u < 0x20 && c != '\t' && c != '\r' && c != '\f' && c != '\v') {
        return Error("control byte 0x" + Hex(u) + ": not an OBJ text file");
      }
    }
    if (key == "v" || key == "vn") {
      Eigen::Vector3f p;
      for (int c = 0; c < 3; ++c) {
        const string_view token = NextToken(&rest);
        if (!ParseFloat(token, &p[c])) {
          return Error("'" + std::string(key) + "' needs 3 numbers, got '" +
                       std::string(Trim(line)) + "'");
        }
      }
      (key == "v" ? positions_ : normals_).push_back(p);
    } else if (key == "vt") {
      Eigen::Vector2f t(0.0f, 0.0f);
      if (!ParseFloat(NextToken(&rest), &t[0])) {
        return Error("'vt' needs a number, got '" + std::string(Trim(line)) +
                     "'");
      }
      const string_view v = NextToken(&rest);
      if (!v.empty() && !ParseFloat(v, &t[1])) {
        return Error("bad 'vt' value '" + std::string(v) + "'");
      }
      uvs_.push_back(t);
    } else if (key == "f") {
      return ParseFace(rest);
    } else if (key == "o" || key == "g") {
      const std::string name(Trim(rest));
      if (current_ < 0 || !CurrentMesh().geometry.indices.empty()) {
        StartNode(name, material_);
      } else if (!name.empty() && (key == "o" || !named_by_o_)) {
        scene_->nodes[current_].name = name;
      }
      if (key == "o") named_by_o_ = true;
      if (key == "g") named_by_o_ = false;
    } else if (key == "usemtl") {
      const std::string name(Trim(rest));
      if (name.empty()) return Error("'usemtl' without a material name");
      material_ = scene_->FindOrAddMaterial(name, Material().base_color);
      if (current_ >= 0) {
        SceneMesh& mesh = CurrentMesh();
        if (mesh.geometry.indices.empty()) {
          mesh.material = material_;
        } else if (mesh.material != material_) {
          // A SceneMesh has one material: continue in a new node.
          StartNode(scene_->nodes[current_].name, material_);
        }
      }
    } else if (key == "mtllib") {
      for (string_view t = NextToken(&rest); !t.empty(); t = NextToken(&rest)) {
        if (mtllibs) mtllibs->emplace_back(t);
      }
    } else if (!IsKnownStatement(key)) {
      if (first_unknown_line_ == 0) first_unknown_line_ = line_;
      ++unknown_statements_;
    }
    // s, l, p, curves and other statements carry no surface: ignored.
    return Status::Ok();
  }

  // Resolves a 1-based (or negative, relative) OBJ index; -1 when absent.
  Status Resolve(string_view token,
                 size_t count,
                 const char* what,
                 long long* index) const {
    if (token.empty()) {
      *index = -1;
      return Status::Ok();
    }
    long long i;
    if (!ParseInt(token, &i)) {
      return Error(std::string("bad ") + what + " index '" +
                   std::string(token) + "'");
    }
    const long long n = static_cast<long long>(count);
    if (i < 0 && i >= -n) {
      *index = n + i;
    } else if (i > 0 && i <= n) {
      *index = i - 1;
    } else {
      return Error(std::string(what) + " index " + std::to_string(i) +
                   " out of range (" + std::to_string(n) + " defined)");
    }
    return Status::Ok();
  }

  Status ParseFace(string_view rest) {
    if (current_ < 0) StartNode("", material_);
    TriangleMesh& mesh = CurrentMesh().geometry;
    face_.clear();
    for (string_view token = NextToken(&rest); !token.empty();
         token = NextToken(&rest)) {
      const size_t s1 = token.find('/');
      const string_view vs = token.substr(0, s1);
      string_view ts, ns;
      if (s1 != string_view::npos) {
        const string_view after = token.substr(s1 + 1);
        const size_t s2 = after.find('/');
        ts = after.substr(0, s2);
        if (s2 != string_view::npos) ns = after.substr(s2 + 1);
      }
      Triple key;
      Status status = Resolve(vs, positions_.size(), "vertex", &key.v);
      if (!status.ok()) return status;
      if (key.v < 0) return Error("face vertex without a position index");
      status = Resolve(ts, uvs_.size(), "texture", &key.t);
      if (!status.ok()) return status;
      status = Resolve(ns, normals_.size(), "normal", &key.n);
      if (!status.ok()) return status;
      const auto [id, inserted] = local_.FindOrAdd(
          key, static_cast<std::uint32_t>(mesh.positions.size()), keys_);
      if (inserted) {
        keys_.push_back(key);
        mesh.positions.push_back(positions_[key.v]);
        mesh.uvs.push_back(key.t >= 0 ? uvs_[key.t] : Eigen::Vector2f::Zero());
        mesh.normals.push_back(key.n >= 0 ? normals_[key.n]
                                          : Eigen::Vector3f::Zero());
        missing_uv_ |= key.t < 0;
        missing_normal_ |= key.n < 0;
      }
      face_.push_back(id);
    }
    if (face_.size() < 3) {
      return Error("face with " + std::to_string(face_.size()) +
                   " vertices (at least 3 needed)");
    }
    for (size_t k = 2; k < face_.size(); ++k) {
      mesh.indices.insert(mesh.indices.end(),
                          {face_[0], face_[k - 1], face_[k]});
    }
    return Status::Ok();
  }

  // One root node drawing its own mesh per `o` (or material change).
  void StartNode(const std::string& name, int material) {
    FinishNode();
    SceneNode node;
    node.name = name;
    node.mesh = scene_->AddMesh(TriangleMesh(), material, name);
    current_ = scene_->AddNode(std::move(node));
  }

  SceneMesh& CurrentMesh() {
    return scene_->meshes[scene_->nodes[current_].mesh];
  }

  // Attributes are kept only when every vertex of the node had them.
  void FinishNode() {
    if (current_ >= 0) {
      TriangleMesh& mesh = CurrentMesh().geometry;
      SortVerticesAsInFile(&mesh);
      if (missing_uv_) mesh.uvs.clear();
      if (missing_normal_) mesh.normals.clear();
      if (scene_->nodes[current_].name.empty()) {
        scene_->nodes[current_].name = "node_" + std::to_string(current_);
      }
      CurrentMesh().name = scene_->nodes[current_].name;
    }
    local_.Clear();
    keys_.clear();
    missing_uv_ = false;
    missing_normal_ = false;
  }

  // Vertices were numbered in order of first use by a face; renumber them in
  // the order of their `v` (then vt, vn) lines so that a file whose faces
  // use v == vt == vn (ours) reads back with the vertex order it was written
  // with.
  void SortVerticesAsInFile(TriangleMesh* mesh) const {
    const size_t n = keys_.size();
    const auto less = [this](size_t a, size_t b) {
      const Triple& x = keys_[a];
      const Triple& y = keys_[b];
      if (x.v != y.v) return x.v < y.v;
      if (x.t != y.t) return x.t < y.t;
      return x.n < y.n;
    };
    bool sorted = true;
    for (size_t i = 1; i < n && sorted; ++i) sorted = less(i - 1, i);
    if (sorted) return;
    std::vector<size_t> order(n);
    for (size_t i = 0; i < n; ++i) order[i] = i;
    std::sort(order.begin(), order.end(), less);
    std::vector<std::uint32_t> rank(n);
    TriangleMesh sorted_mesh;
    sorted_mesh.positions.resize(n);
    sorted_mesh.normals.resize(n);
    sorted_mesh.uvs.resize(n);
    for (size_t r = 0; r < n; ++r) {
      rank[order[r]] = static_cast<std::uint32_t>(r);
      sorted_mesh.positions[r] = mesh->positions[order[r]];
      sorted_mesh.normals[r] = mesh->normals[order[r]];
      sorted_mesh.uvs[r] = mesh->uvs[order[r]];
    }
    for (std::uint32_t& i : mesh->indices) i = rank[i];
    mesh->positions = std::move(sorted_mesh.positions);
    mesh->normals = std::move(sorted_mesh.normals);
    mesh->uvs = std::move(sorted_mesh.uvs);
  }

  const std::string& source_;
  Scene* scene_;
  int line_ = 0;
  int unknown_statements_ = 0;  // statements outside the OBJ grammar
  int first_unknown_line_ = 0;
  std::vector<Eigen::Vector3f> positions_;
  std::vector<Eigen::Vector3f> normals_;
  std::vector<Eigen::Vector2f> uvs_;
  int current_ = -1;
  int material_ = -1;
  bool named_by_o_ = false;
  bool missing_uv_ = false;
  bool missing_normal_ = false;
  VertexIds local_;
  std::vector<std::uint32_t> face_;
  std::vector<Triple> keys_;  // of each vertex of the current node
};

}  // namespace

namespace {

// True when the comment block that opens `text` has plantkit's Y-up frame
// line (what the OBJ writer writes by default).
bool DeclaresPlantkitYUp(const std::string& text) {
  static const string_view kLine = "# plantkit frame: metres, Y up";
  size_t start = 0;
  while (start < text.size() && text[start] == '#') {
    if (string_view(text).substr(start, kLine.size()) == kLine) return true;
    const size_t end = text.find('\n', start);
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return false;
}

}  // namespace

Status ParseObj(const std::string& text,
                const std::string& source,
                Scene* scene,
                std::vector<std::string>* mtllibs) {
  Status status = ObjParser(source, scene).Parse(text, mtllibs);
  if (!status.ok() || !DeclaresPlantkitYUp(text)) return status;
  // File (x, y, z) with Y up is plantkit (x, -z, y).
  for (SceneMesh& mesh : scene->meshes) {
    for (Eigen::Vector3f& p : mesh.geometry.positions)
      p = Eigen::Vector3f(p.x(), -p.z(), p.y());
    for (Eigen::Vector3f& n : mesh.geometry.normals)
      n = Eigen::Vector3f(n.x(), -n.z(), n.y());
  }
  return status;
}

Status ParseMtl(const std::string& text,
                const std::string& source,
                Scene* scene) {
  int line_number = 0;
  int current = -1;
  bool has_pr = false;
  float ns = -1.0f;
  const auto finish = [&]() {
    // Without Pr, derive roughness from the Phong exponent (Blender's map).
    if (current >= 0 && !has_pr && ns >= 0.0f) {
      scene->materials[current].roughness =
          1.0f - std::sqrt(std::min(ns, 1000.0f) / 1000.0f);
    }
  };
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    ++line_number;
    string_view line = string_view(text).substr(start, end - start);
    start = end + 1;
    const size_t hash = line.find('#');
    if (hash != string_view::npos) line = line.substr(0, hash);
    string_view rest = line;
    const string_view key = NextToken(&rest);
    if (key.empty()) continue;
    const auto error = [&](const std::string& m) {
      return Status::InvalidInput(FileLineMessage(source, line_number, m));
    };
    if (key == "newmtl") {
      finish();
      const std::string name(Trim(rest));
      if (name.empty()) return error("'newmtl' without a name");
      current = scene->FindOrAddMaterial(name, Material().base_color);
      has_pr = false;
      ns = -1.0f;
      continue;
    }
    if (key != "Kd" && key != "d" && key != "Tr" && key != "Pr" &&
        key != "Pm" && key != "Ns") {
      continue;  // Ka, Ks, illum, maps...: no counterpart in Material
    }
    if (current < 0) return error("'" + std::string(key) + "' before 'newmtl'");
    Material& m = scene->materials[current];
    const int n = key == "Kd" ? 3 : 1;
    float v[3];
    for (int c = 0; c < n; ++c) {
      const string_view token = NextToken(&rest);
      if (!ParseFloat(token, &v[c])) {
        return error("'" + std::string(key) + "' needs " + std::to_string(n) +
                     " number(s), got '" + std::string(Trim(line)) + "'");
      }
    }
    const auto unit = [](float x) { return std::min(1.0f, std::max(0.0f, x)); };
    if (key == "Kd") {
      m.base_color.head<3>() =
          Eigen::Vector3f(unit(v[0]), unit(v[1]), unit(v[2]));
    } else if (key == "d") {
      m.base_color[3] = unit(v[0]);
    } else if (key == "Tr") {
      m.base_color[3] = unit(1.0f - v[0]);
    } else if (key == "Pr") {
      m.roughness = unit(v[0]);
      has_pr = true;
    } else if (key == "Pm") {
      m.metallic = unit(v[0]);
    } else {
      ns = std::max(0.0f, v[0]);
    }
  }
  finish();
  return Status::Ok();
}

namespace internal {

Status ReadObj(const std::string& path, Scene* scene) {
  std::string text;
  Status status = ReadFileToString(path, &text);
  if (!status.ok()) return status;
  std::vector<std::string> mtllibs;
  status = ParseObj(text, path, scene, &mtllibs);
  if (!status.ok()) return status;
  // Materials in the order of the .mtl files (what the writer wrote), then
  // the ones used but defined nowhere. A missing .mtl is not an error: many
  // OBJ files travel without theirs.
  Scene library;
  for (const std::string& lib : mtllibs) {
    std::string mtl;
    const std::string mtl_path = DirectoryOf(path) + lib;
    // A missing .mtl is fine; one that is a FIFO, device or directory is
    // refused (ReadFileToString never blocks on it).
    const Status read = ReadFileToString(mtl_path, &mtl);
    if (read.code() == StatusCode::kNotFound) continue;
    if (!read.ok()) return read;
    status = ParseMtl(mtl, mtl_path, &library);
    if (!status.ok()) return status;
  }
  if (library.materials.empty()) return Status::Ok();
  std::vector<int> remap(scene->materials.size());
  for (size_t k = 0; k < scene->materials.size(); ++k) {
    remap[k] = library.FindOrAddMaterial(scene->materials[k].name,
                                         scene->materials[k].base_color);
  }
  for (SceneMesh& mesh : scene->meshes) {
    if (mesh.material >= 0) mesh.material = remap[mesh.material];
  }
  scene->materials = std::move(library.materials);
  return Status::Ok();
}

}  // namespace internal
}  // namespace plantkit
