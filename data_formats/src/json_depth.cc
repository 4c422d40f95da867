#include "plantkit/data_formats/json_depth.h"

namespace plantkit {

Status CheckJsonDepth(const char* text,
                      size_t size,
                      const std::string& source_name,
                      int max_depth) {
  int depth = 0;
  int line = 1;
  bool in_string = false;
  for (size_t i = 0; i < size; ++i) {
    const char c = text[i];
    if (c == '\n') ++line;
    if (in_string) {
      if (c == '\\') {
        ++i;  // The escaped character cannot end the string.
      } else if (c == '"') {
        in_string = false;
      }
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth) {
        return Status::InvalidInput(FileLineMessage(
            source_name, line,
            "JSON nested deeper than " + std::to_string(max_depth) +
                " levels (arrays/objects); refusing to read it"));
      }
    } else if (c == ']' || c == '}') {
      if (depth > 0) --depth;
    }
  }
  return Status::Ok();
}

std::string JsonErrorText(const char* what) {
  std::string text = what ? what : "";
  if (text.rfind("[json.exception.", 0) == 0) {
    const size_t close = text.find("] ");
    if (close != std::string::npos) text.erase(0, close + 2);
  }
  for (char& c : text) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  constexpr size_t kMax = 200;
  if (text.size() > kMax) text = text.substr(0, kMax) + "...";
  return text;
}

}  // namespace plantkit
