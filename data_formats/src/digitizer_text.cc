#include "plantkit/data_formats/digitizer_text.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/data_formats/enum_names.h"
#include "plantkit/data_formats/text_scan.h"

namespace plantkit {
namespace {

using text::Lower;
using text::Trim;

// Recognises "units: U" inside a comment (text after '#'). Returns true when
// the comment is a units directive; *value gets U.
bool ParseUnitsDirective(std::string_view comment, std::string* value) {
  const std::string c = Lower(Trim(comment));
  const std::string_view kKey = "units";
  if (c.compare(0, kKey.size(), kKey) != 0) return false;
  std::string_view rest = Trim(std::string_view(c).substr(kKey.size()));
  if (rest.empty() || rest[0] != ':') return false;
  *value = std::string(Trim(rest.substr(1)));
  return true;
}

// Shortens a token for an error message (fuzzed input can be huge).
std::string Quote(std::string_view token) { return text::Quote(token, 32); }

}  // namespace

namespace {

constexpr EnumName<LengthUnit> kLengthUnitNames[] = {
    {LengthUnit::kMillimetre, "mm"},
    {LengthUnit::kCentimetre, "cm"},
    {LengthUnit::kMetre, "m"},
    {LengthUnit::kInch, "in"}};

}  // namespace

const char* ToString(LengthUnit unit) {
  return NameOf(kLengthUnitNames, unit, "m");
}

bool FromString(const std::string& name, LengthUnit* unit) {
  return ValueOf(kLengthUnitNames, Lower(name), unit);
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
  text::LineScanner lines(text);
  std::string_view line;
  while (lines.Next(&line)) {
    const int line_number = lines.line_number();

    std::string_view data = line;
    const size_t hash = line.find('#');
    if (hash != std::string_view::npos) {
      const std::string_view comment = line.substr(hash + 1);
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
        std::vector<DigitizerLeaf>& leaves = recording->leaves;
        if (!leaves.empty() && leaves.back().after_points ==
                                   static_cast<int>(recording->points.size())) {
          // The latest record is a leaf record: cancel its last line.
          DigitizerLeaf& leaf = leaves.back();
          if (leaf.has_width_point) {
            leaf.has_width_point = false;
            leaf.width_line = 0;
          } else if (leaf.has_tip) {
            leaf.has_tip = false;
            leaf.tip_line = 0;
          } else {
            leaves.pop_back();
          }
          continue;
        }
        if (recording->points.empty()) {
          return Status::InvalidInput(FileLineMessage(
              source_name, line_number, "'# undo' with no point to cancel"));
        }
        recording->points.pop_back();
        ++recording->undone_points;
        continue;
      }
    }

    // A leaf record starts with its keyword.
    enum class Record {
      kPoint,
      kLeaf,
      kLeafTip,
      kLeafWidth
    } record = Record::kPoint;
    size_t i = 0;
    {
      size_t k = 0;
      while (k < data.size() && (data[k] == ' ' || data[k] == '\t')) ++k;
      size_t e = k;
      while (e < data.size() && data[e] != ' ' && data[e] != '\t') ++e;
      const std::string word = Lower(data.substr(k, e - k));
      if (word == "leaf") record = Record::kLeaf;
      if (word == "leaf_tip") record = Record::kLeafTip;
      if (word == "leaf_width") record = Record::kLeafWidth;
      if (record != Record::kPoint) i = e;
    }
    double values[6];
    int count = 0;
    for (std::string_view token : text::Tokens(data.substr(i))) {
      if (count >= 6) {
        ++count;
        continue;  // counted for the message below
      }
      double v = 0.0;
      switch (text::ParseDouble(token, &v)) {
        case text::NumberError::kOk:
          break;
        case text::NumberError::kOutOfRange:
          return Status::InvalidInput(
              FileLineMessage(source_name, line_number,
                              "number out of range: " + Quote(token)));
        case text::NumberError::kNotANumber:
          return Status::InvalidInput(FileLineMessage(
              source_name, line_number, "not a number: " + Quote(token)));
        case text::NumberError::kNonFinite:
          return Status::InvalidInput(FileLineMessage(
              source_name, line_number, "non-finite number " + Quote(token)));
      }
      values[count++] = v;
    }
    if (record != Record::kPoint) {
      const char* keyword = record == Record::kLeaf      ? "leaf"
                            : record == Record::kLeafTip ? "leaf_tip"
                                                         : "leaf_width";
      auto bad = [&](const std::string& why) {
        return Status::InvalidInput(
            FileLineMessage(source_name, line_number, why));
      };
      if (record == Record::kLeaf ? (count != 3 && count != 6) : count != 3) {
        return bad(std::string(keyword) + ": expected " +
                   (record == Record::kLeaf ? "3 or 6" : "3") +
                   " numbers, got " + std::to_string(count));
      }
      const Eigen::Vector3d q =
          Eigen::Vector3d(values[0], values[1], values[2]) * scale;
      if (!q.allFinite()) return bad("coordinate out of range");
      const int after = static_cast<int>(recording->points.size());
      std::vector<DigitizerLeaf>& leaves = recording->leaves;
      const bool open = !leaves.empty() && leaves.back().after_points == after;
      if (record == Record::kLeaf) {
        if (after == 0) {
          return bad(
              "a leaf before any node (digitize the node that bears "
              "it first)");
        }
        DigitizerLeaf leaf;
        leaf.base = q;
        leaf.line = line_number;
        leaf.after_points = after;
        if (count == 6) {
          leaf.has_angles = true;
          leaf.angles_deg = Eigen::Vector3d(values[3], values[4], values[5]);
        }
        leaves.push_back(leaf);
        continue;
      }
      if (!open) {
        return bad(std::string(keyword) +
                   " without a leaf before it (a 'leaf' line gives the base "
                   "first)");
      }
      DigitizerLeaf& leaf = leaves.back();
      if (record == Record::kLeafTip) {
        if (leaf.has_tip)
          return bad("leaf_tip twice for the leaf of line " +
                     std::to_string(leaf.line));
        if (leaf.has_width_point)
          return bad(
              "leaf_tip after leaf_width (order: leaf, leaf_tip, "
              "leaf_width)");
        leaf.has_tip = true;
        leaf.tip = q;
        leaf.tip_line = line_number;
      } else {
        if (leaf.has_width_point)
          return bad("leaf_width twice for the leaf of line " +
                     std::to_string(leaf.line));
        leaf.has_width_point = true;
        leaf.width_point = q;
        leaf.width_line = line_number;
      }
      continue;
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

std::string FormatDigitizerLeafLines(const DigitizerLeaf& leaf) {
  auto line = [](const char* keyword, const Eigen::Vector3d& p,
                 const Eigen::Vector3d* angles) {
    DigitizerPoint point;
    point.position = p;
    if (angles) {
      point.has_angles = true;
      point.angles_deg = *angles;
    }
    return std::string(keyword) + " " + FormatDigitizerLine(point);
  };
  std::string out =
      line("leaf", leaf.base, leaf.has_angles ? &leaf.angles_deg : nullptr);
  if (leaf.has_tip) out += line("leaf_tip", leaf.tip, nullptr);
  if (leaf.has_width_point)
    out += line("leaf_width", leaf.width_point, nullptr);
  return out;
}

Status WriteDigitizerText(std::ostream& out,
                          const DigitizerRecording& recording) {
  out << DigitizerTextHeader();
  size_t next_leaf = 0;
  int written = 0;
  auto write_leaves = [&]() -> Status {
    for (; next_leaf < recording.leaves.size() &&
           recording.leaves[next_leaf].after_points <= written;
         ++next_leaf) {
      const DigitizerLeaf& leaf = recording.leaves[next_leaf];
      if (!leaf.base.allFinite() || !leaf.tip.allFinite() ||
          !leaf.width_point.allFinite() || !leaf.angles_deg.allFinite()) {
        return Status::InvalidInput("digitizer leaf from line " +
                                    std::to_string(leaf.line) +
                                    " is not finite; cannot write it");
      }
      out << FormatDigitizerLeafLines(leaf);
    }
    return Status::Ok();
  };
  for (const DigitizerPoint& p : recording.points) {
    if (!p.position.allFinite() ||
        (p.has_angles && !p.angles_deg.allFinite())) {
      return Status::InvalidInput("digitizer point from line " +
                                  std::to_string(p.line) +
                                  " is not finite; cannot write it");
    }
    out << FormatDigitizerLine(p);
    ++written;
    Status s = write_leaves();
    if (!s.ok()) return s;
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
