#include "plantkit/data_formats/digitizer_text.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "plantkit/data_formats/atomic_file.h"

namespace plantkit {
namespace {

bool IsSpace(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

std::string Trim(const std::string& s) {
  size_t b = 0;
  size_t e = s.size();
  while (b < e && IsSpace(s[b])) ++b;
  while (e > b && IsSpace(s[e - 1])) --e;
  return s.substr(b, e - b);
}

std::string Lower(std::string s) {
  for (char& c : s)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Recognises "units: U" inside a comment (text after '#'). Returns true when
// the comment is a units directive; *value gets U.
bool ParseUnitsDirective(const std::string& comment, std::string* value) {
  const std::string c = Lower(Trim(comment));
  const std::string kKey = "units";
  if (c.compare(0, kKey.size(), kKey) != 0) return false;
  std::string rest = Trim(c.substr(kKey.size()));
  if (rest.empty() || rest[0] != ':') return false;
  *value = Trim(rest.substr(1));
  return true;
}

// Shortens a token for an error message (fuzzed input can be huge).
std::string Quote(const std::string& token) {
  std::string t = token.size() > 32 ? token.substr(0, 32) + "..." : token;
  std::string out;
  for (char c : t) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (u < 0x20 || u >= 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\x%02x", u);
      out += buf;
    } else {
      out += c;
    }
  }
  return "'" + out + "'";
}

}  // namespace

const char* ToString(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::kMillimetre:
      return "mm";
    case LengthUnit::kCentimetre:
      return "cm";
    case LengthUnit::kMetre:
      return "m";
    case LengthUnit::kInch:
      return "in";
  }
  return "m";
}

bool FromString(const std::string& name, LengthUnit* unit) {
  const std::string n = Lower(name);
  for (LengthUnit u : {LengthUnit::kMillimetre, LengthUnit::kCentimetre,
                       LengthUnit::kMetre, LengthUnit::kInch}) {
    if (n == ToString(u)) {
      *unit = u;
      return true;
    }
  }
  return false;
}

double MetresPerUnit(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::kMillimetre:
      return 0.001;
    case LengthUnit::kCentimetre:
      return 0.01;
    case LengthUnit::kMetre:
      return 1.0;
    case LengthUnit::kInch:
      return 0.0254;
  }
  return 1.0;
}

Status ParseDigitizerText(const std::string& text,
                          const std::string& source_name,
                          DigitizerRecording* recording) {
  *recording = DigitizerRecording();
  recording->source_name = source_name;
  double scale = 1.0;
  size_t pos = 0;
  // Skip a UTF-8 byte-order mark (spreadsheet exports carry one).
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) pos = 3;
  int line_number = 0;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();

    std::string data = line;
    const size_t hash = line.find('#');
    if (hash != std::string::npos) {
      const std::string comment = line.substr(hash + 1);
      data = line.substr(0, hash);
      const bool comment_only = Trim(data).empty();
      std::string unit_name;
      if (comment_only && ParseUnitsDirective(comment, &unit_name)) {
        LengthUnit unit;
        if (!FromString(unit_name, &unit)) {
          return Status::InvalidInput(
              FileLineMessage(source_name, line_number,
                              "unknown unit " + Quote(unit_name) +
                                  " (expected mm, cm, m or in)"));
        }
        if (!recording->points.empty() || recording->undone_points > 0) {
          return Status::InvalidInput(FileLineMessage(
              source_name, line_number,
              "the units header must come before the first point"));
        }
        if (recording->unit_declared && unit != recording->declared_unit) {
          return Status::InvalidInput(
              FileLineMessage(source_name, line_number,
                              std::string("units declared twice (") +
                                  ToString(recording->declared_unit) +
                                  " then " + ToString(unit) + ")"));
        }
        recording->unit_declared = true;
        recording->declared_unit = unit;
        scale = MetresPerUnit(unit);
        continue;
      }
      if (comment_only && Lower(Trim(comment)) == "undo") {
        if (recording->points.empty()) {
          return Status::InvalidInput(FileLineMessage(
              source_name, line_number, "'# undo' with no point to cancel"));
        }
        recording->points.pop_back();
        ++recording->undone_points;
        continue;
      }
    }

    double values[6];
    int count = 0;
    size_t i = 0;
    while (i < data.size()) {
      while (i < data.size() && IsSpace(data[i])) ++i;
      if (i >= data.size()) break;
      size_t j = i;
      while (j < data.size() && !IsSpace(data[j])) ++j;
      const std::string token = data.substr(i, j - i);
      i = j;
      if (count >= 6) {
        ++count;
        continue;  // counted for the message below
      }
      double v = 0.0;
      // from_chars does not accept a leading '+', a common spreadsheet output.
      const char* first = token.data();
      const char* last = token.data() + token.size();
      if (first < last && *first == '+') ++first;
      const auto result = std::from_chars(first, last, v);
      if (result.ec == std::errc::result_out_of_range) {
        return Status::InvalidInput(FileLineMessage(
            source_name, line_number, "number out of range: " + Quote(token)));
      }
      if (result.ec != std::errc() || result.ptr != last || first == last) {
        return Status::InvalidInput(FileLineMessage(
            source_name, line_number, "not a number: " + Quote(token)));
      }
      if (!std::isfinite(v)) {
        return Status::InvalidInput(FileLineMessage(
            source_name, line_number, "non-finite number " + Quote(token)));
      }
      values[count++] = v;
    }
    if (count == 0) continue;  // blank or comment line
    if (count != 3 && count != 6) {
      return Status::InvalidInput(FileLineMessage(
          source_name, line_number,
          "expected 3 or 6 numbers, got " + std::to_string(count)));
    }
    DigitizerPoint p;
    p.position = Eigen::Vector3d(values[0], values[1], values[2]) * scale;
    if (!p.position.allFinite()) {
      return Status::InvalidInput(
          FileLineMessage(source_name, line_number, "coordinate out of range"));
    }
    p.line = line_number;
    if (count == 6) {
      p.has_angles = true;
      p.angles_deg = Eigen::Vector3d(values[3], values[4], values[5]);
    }
    recording->points.push_back(p);
  }
  return Status::Ok();
}

Status ReadDigitizerText(const std::string& path,
                         DigitizerRecording* recording) {
  std::string text;
  Status status = ReadFileToString(path, &text);
  if (!status.ok()) return status;
  return ParseDigitizerText(text, path, recording);
}

std::string DigitizerTextHeader() {
  return "# plantkit digitizer text v1\n# units: m\n";
}

std::string FormatDigitizerLine(const DigitizerPoint& point) {
  // %.6f of a double can be over 300 characters; format one number at a time.
  auto append = [](std::string* out, const char* format, double v) {
    char buf[400];
    std::snprintf(buf, sizeof(buf), format, v);
    if (!out->empty()) *out += ' ';
    *out += buf;
  };
  std::string line;
  for (int k = 0; k < 3; ++k) append(&line, "%.6f", point.position[k]);
  if (point.has_angles) {
    for (int k = 0; k < 3; ++k) append(&line, "%.3f", point.angles_deg[k]);
  }
  line += '\n';
  return line;
}

Status WriteDigitizerText(std::ostream& out,
                          const DigitizerRecording& recording) {
  out << DigitizerTextHeader();
  for (const DigitizerPoint& p : recording.points) {
    if (!p.position.allFinite() ||
        (p.has_angles && !p.angles_deg.allFinite())) {
      return Status::InvalidInput("digitizer point from line " +
                                  std::to_string(p.line) +
                                  " is not finite; cannot write it");
    }
    out << FormatDigitizerLine(p);
  }
  if (!out) return Status::IoError("digitizer text: write failed");
  return Status::Ok();
}

Status WriteDigitizerText(const std::string& path,
                          const DigitizerRecording& recording) {
  return WriteFileAtomically(path, [&](std::ostream& out) {
    Status s = WriteDigitizerText(out, recording);
    if (!s.ok() && s.code() == StatusCode::kInvalidInput)
      return Status::InvalidInput(path + ": " + s.message());
    return s;
  });
}

}  // namespace plantkit
