// libFuzzer target: the PLY mesh reader (ParsePly) over arbitrary bytes must
// return a Status, never crash, hang or allocate what the input cannot hold;
// what it accepts must be a consistent mesh.
#include <cstddef>
#include <cstdint>
#include <string>

#include "plantkit/data_formats/scene_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  plantkit::Scene scene;
  if (!plantkit::ParsePly(bytes, "fuzz.ply", &scene).ok()) return 0;
  if (scene.nodes.size() != 1 || scene.meshes.size() != 1) __builtin_trap();
  const plantkit::TriangleMesh& mesh = scene.MeshOf(0);
  const size_t n = mesh.positions.size();
  if (mesh.indices.size() % 3 != 0) __builtin_trap();
  for (std::uint32_t i : mesh.indices) {
    if (i >= n) __builtin_trap();
  }
  if (!mesh.normals.empty() && mesh.normals.size() != n) __builtin_trap();
  if (!mesh.uvs.empty() && mesh.uvs.size() != n) __builtin_trap();
  return 0;
}
