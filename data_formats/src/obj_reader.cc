#include "scene_io_internal.h"

namespace plantkit {
namespace internal {

// Being written; says so instead of pretending.
Status ReadObj(const std::string& path, Scene*) {
  return Status::Internal(path + ": ReadObj is not implemented yet");
}

}  // namespace internal
}  // namespace plantkit
namespace plantkit {
Status ParseObj(const std::string&, const std::string& source, Scene*,
                std::vector<std::string>*) {
  return Status::Internal(source + ": ParseObj is not implemented yet");
}
Status ParseMtl(const std::string&, const std::string& source, Scene*) {
  return Status::Internal(source + ": ParseMtl is not implemented yet");
}
}  // namespace plantkit
