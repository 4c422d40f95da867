#include "plantkit/data_formats/dressing_file.h"

#include <sys/stat.h>

#include <charconv>
#include <cmath>

#include "plantkit/data_formats/atomic_file.h"

namespace plantkit {
namespace {

std::string Trim(const std::string& s) {
  const char* kBlank = " \t\r\n";
  const size_t b = s.find_first_not_of(kBlank);
  if (b == std::string::npos) return "";
  const size_t e = s.find_last_not_of(kBlank);
  return s.substr(b, e - b + 1);
}

bool ParsePositive(const std::string& text, double* value) {
  const char* b = text.data();
  const char* e = b + text.size();
  const auto r = std::from_chars(b, e, *value);
  // 1e-6..1e6 covers every real unit ratio and keeps their quotient finite.
  return r.ec == std::errc() && r.ptr == e && *value >= 1e-6 && *value <= 1e6;
}

bool IsFile(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

}  // namespace

double DressingFile::DiameterPerLengthUnit() const {
  const double l = length_unit > 0.0 ? length_unit : 1.0;
  const double d = diameter_unit > 0.0 ? diameter_unit : 1.0;
  return l / d;
}

Status ParseDressingFile(const std::string& text,
                         const std::string& source_name,
                         DressingFile* dressing) {
  DressingFile out;
  out.source_name = source_name;
  size_t start = 0;
  int line = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    ++line;
    std::string content = text.substr(start, end - start);
    start = end + 1;
    if (line == 1 && content.rfind("\xEF\xBB\xBF", 0) == 0) {
      content.erase(0, 3);
    }
    const size_t hash = content.find('#');
    if (hash != std::string::npos) content.erase(hash);
    content = Trim(content);
    if (content.empty()) continue;
    const size_t eq = content.find('=');
    if (eq == std::string::npos) {
      return Status::InvalidInput(FileLineMessage(
          source_name, line, "expected 'Key = value', got '" + content + "'"));
    }
    const std::string key = Trim(content.substr(0, eq));
    const std::string value = Trim(content.substr(eq + 1));
    if (key.empty()) {
      return Status::InvalidInput(
          FileLineMessage(source_name, line, "no key before '='"));
    }
    out.entries[key] = value;
    if (key == "LengthUnit" || key == "DiameterUnit") {
      double f = 0.0;
      if (!ParsePositive(value, &f)) {
        return Status::InvalidInput(FileLineMessage(
            source_name, line,
            key + " = '" + value + "' (must be a number in [1e-6, 1e6])"));
      }
      if (key == "LengthUnit") {
        out.length_unit = f;
        out.length_unit_line = line;
      } else {
        out.diameter_unit = f;
        out.diameter_unit_line = line;
      }
    }
  }
  *dressing = std::move(out);
  return Status::Ok();
}

Status ReadDressingFile(const std::string& path, DressingFile* dressing) {
  if (!IsFile(path)) return Status::NotFound(path + ": no such file");
  std::string text;
  Status status = ReadFileToString(path, &text);
  if (!status.ok()) return status;
  return ParseDressingFile(text, path, dressing);
}

std::string FindDressingFileFor(const std::string& mtg_path) {
  const size_t slash = mtg_path.find_last_of('/');
  const std::string dir =
      slash == std::string::npos ? "" : mtg_path.substr(0, slash + 1);
  const std::string name =
      slash == std::string::npos ? mtg_path : mtg_path.substr(slash + 1);
  const size_t dot = name.find_last_of('.');
  const std::string stem =
      dot == std::string::npos ? name : name.substr(0, dot);
  for (const std::string& candidate :
       {dir + stem + ".drf", dir + stem + ".DRF", dir + "dressing.drf"}) {
    if (IsFile(candidate)) return candidate;
  }
  return "";
}

}  // namespace plantkit
