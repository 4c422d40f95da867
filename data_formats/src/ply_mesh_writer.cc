#include "scene_io_internal.h"

namespace plantkit {
namespace internal {

// Being written; says so instead of pretending.
Status WritePly(const std::string& path, const Scene&, const SceneWriteOptions&) {
  return Status::Internal(path + ": WritePly is not implemented yet");
}

}  // namespace internal
}  // namespace plantkit
