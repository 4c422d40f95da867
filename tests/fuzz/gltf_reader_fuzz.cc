// libFuzzer target: the glTF / GLB reader (tinygltf behind the depth guard and
// the input policy) over arbitrary bytes returns a Status, never crashes or
// recurses without bound; accepted meshes have finite, bounded vertices.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "plantkit/data_formats/coordinate_bounds.h"
#include "plantkit/data_formats/scene_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // The reader takes a path (buffers resolve beside it): one file per run.
  static const std::string dir = [] {
    char templ[] = "/tmp/plantkit-gltf-fuzz-XXXXXX";
    return std::string(::mkdtemp(templ));
  }();
  const bool binary = size > 0 && (data[0] & 1);
  const std::string path = dir + (binary ? "/in.glb" : "/in.gltf");
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data),
              static_cast<std::streamsize>(size));
  }
  plantkit::Scene scene;
  if (plantkit::ReadScene(path, &scene).ok() &&
      !plantkit::CheckSceneCoordinates(scene, path).ok())
    __builtin_trap();
  return 0;
}
