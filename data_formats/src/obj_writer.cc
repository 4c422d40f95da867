#include "scene_io_internal.h"

namespace plantkit {
namespace internal {

// Being written; says so instead of pretending.
Status WriteObj(const std::string& path, const Scene&, const SceneWriteOptions&) {
  return Status::Internal(path + ": WriteObj is not implemented yet");
}

}  // namespace internal
}  // namespace plantkit
