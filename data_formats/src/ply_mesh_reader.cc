#include "scene_io_internal.h"

namespace plantkit {
namespace internal {

// Being written; says so instead of pretending.
Status ReadPly(const std::string& path, Scene*) {
  return Status::Internal(path + ": ReadPly is not implemented yet");
}

}  // namespace internal
}  // namespace plantkit
namespace plantkit {
Status ParsePly(const std::string&, const std::string& source, Scene*) {
  return Status::Internal(source + ": ParsePly is not implemented yet");
}
Status ReadPlyHeader(const std::string& path, std::vector<PlyElementInfo>*) {
  return Status::Internal(path + ": ReadPlyHeader is not implemented yet");
}
}  // namespace plantkit
