#ifndef PLANTKIT_DATA_FORMATS_SRC_SCENE_IO_INTERNAL_H_
#define PLANTKIT_DATA_FORMATS_SRC_SCENE_IO_INTERNAL_H_

// Shared between the per-format writers and readers of scene_io.h; not
// installed.

#include <cmath>
#include <string>

#include "plantkit/data_formats/scene.h"
#include "plantkit/data_formats/scene_io.h"
#include "plantkit/data_formats/status.h"

namespace plantkit {
namespace internal {

/// Checks what every writer relies on: at least one triangle, indices in
/// range, attribute counts 0 or one per vertex, finite positions, material
/// indices in range. The message starts with `path`.
Status CheckSceneForWriting(const std::string& path, const Scene& scene);

/// `n` normalized; +Z when it is zero or not finite (why: glTF requires unit
/// normals and a degenerate triangle must not make the export fail). Inline:
/// readers and writers call it once per vertex.
inline Eigen::Vector3f UnitNormal(const Eigen::Vector3f& n) {
  const float norm = n.norm();
  if (!std::isfinite(norm) || norm < 1e-20f) return Eigen::Vector3f::UnitZ();
  return n / norm;
}

/// Shortest text that reads back to the same float ("0.1", "1e-07"), never
/// locale dependent.
void AppendFloat(float value, std::string* out);
void AppendUint(std::uint64_t value, std::string* out);

/// "dir/tree" for "dir/tree.obj"; the file name without directory and
/// extension for StemOf.
std::string WithoutExtension(const std::string& path);
std::string StemOf(const std::string& path);
std::string DirectoryOf(const std::string& path);  ///< "" or "dir/"

Status WriteGltf(const std::string& path,
                 const Scene& scene,
                 const SceneWriteOptions& options,
                 bool binary);
Status WriteObj(const std::string& path,
                const Scene& scene,
                const SceneWriteOptions& options);
Status WritePly(const std::string& path,
                const Scene& scene,
                const SceneWriteOptions& options);

Status ReadGltf(const std::string& path, Scene* scene);
Status ReadObj(const std::string& path, Scene* scene);
Status ReadPly(const std::string& path, Scene* scene);

}  // namespace internal
}  // namespace plantkit

#endif  // PLANTKIT_DATA_FORMATS_SRC_SCENE_IO_INTERNAL_H_
