// libFuzzer target: the OBJ and MTL readers (ParseObj, ParseMtl) over
// arbitrary text must return a Status, never crash or hang; what they accept
// must be consistent meshes and material indices.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "plantkit/data_formats/scene_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  plantkit::Scene scene;
  std::vector<std::string> mtllibs;
  if (!plantkit::ParseObj(text, "fuzz.obj", &scene, &mtllibs).ok()) return 0;
  // The same bytes as a material library, on top of what usemtl declared.
  const size_t materials = scene.materials.size();
  if (plantkit::ParseMtl(text, "fuzz.mtl", &scene).ok() &&
      scene.materials.size() < materials) {
    __builtin_trap();
  }
  for (const plantkit::SceneNode& node : scene.nodes) {
    if (node.mesh < 0 || node.mesh >= static_cast<int>(scene.meshes.size()) ||
        node.parent != -1) {
      __builtin_trap();
    }
  }
  for (const plantkit::SceneMesh& scene_mesh : scene.meshes) {
    const plantkit::TriangleMesh& mesh = scene_mesh.geometry;
    const size_t n = mesh.positions.size();
    if (mesh.indices.size() % 3 != 0) __builtin_trap();
    for (std::uint32_t i : mesh.indices) {
      if (i >= n) __builtin_trap();
    }
    if (!mesh.normals.empty() && mesh.normals.size() != n) __builtin_trap();
    if (!mesh.uvs.empty() && mesh.uvs.size() != n) __builtin_trap();
    if (scene_mesh.material < -1 ||
        scene_mesh.material >= static_cast<int>(scene.materials.size())) {
      __builtin_trap();
    }
  }
  return 0;
}
