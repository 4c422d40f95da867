#include "plantkit/data_formats/status.h"

#include "plantkit/data_formats/enum_names.h"

namespace plantkit {

const char* ToString(StatusCode code) {
  static constexpr EnumName<StatusCode> kNames[] = {
      {StatusCode::kOk, "ok"},
      {StatusCode::kInvalidInput, "invalid input"},
      {StatusCode::kIoError, "I/O error"},
      {StatusCode::kNotFound, "not found"},
      {StatusCode::kUnavailable, "unavailable"},
      {StatusCode::kInternal, "internal error"}};
  return NameOf(kNames, code);
}

std::string Status::ToString() const {
  if (ok()) return "ok";
  return std::string(plantkit::ToString(code_)) + ": " + message_;
}

std::string FileLineMessage(const std::string& file,
                            int line,
                            const std::string& message) {
  std::string out = file;
  if (line > 0) out += ":" + std::to_string(line);
  return out + ": " + message;
}

}  // namespace plantkit
