#include "plantkit/data_formats/point_cloud_io.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <sstream>

#include "plantkit/data_formats/atomic_file.h"
#include "ply_reader_internal.h"

namespace plantkit {
namespace {

std::string Lower(std::string s) {
  for (char& c : s)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool ParseDouble(const std::string& token, double* v) {
  const char* b = token.data();
  const char* e = b + token.size();
  if (b != e && *b == '+') ++b;
  auto r = std::from_chars(b, e, *v);
  return r.ec == std::errc() && r.ptr == e && std::isfinite(*v);
}

std::vector<std::string> Tokens(const std::string& line, const char* seps) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (std::strchr(seps, c) != nullptr) {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

// Where each column goes.
struct ColumnMap {
  int x = -1, y = -1, z = -1;
  int n[3] = {-1, -1, -1};
  int c[3] = {-1, -1, -1};
  std::vector<std::pair<int, std::string>> scalars;
};

void AssignColumn(ColumnMap* m, int col, const std::string& raw_name) {
  const std::string name = Lower(raw_name);
  if (name == "x")
    m->x = col;
  else if (name == "y")
    m->y = col;
  else if (name == "z")
    m->z = col;
  else if (name == "nx" || name == "normal_x")
    m->n[0] = col;
  else if (name == "ny" || name == "normal_y")
    m->n[1] = col;
  else if (name == "nz" || name == "normal_z")
    m->n[2] = col;
  else if (name == "r" || name == "red")
    m->c[0] = col;
  else if (name == "g" || name == "green")
    m->c[1] = col;
  else if (name == "b" || name == "blue")
    m->c[2] = col;
  else
    m->scalars.emplace_back(col, raw_name);
}

// Fills the cloud from a table of rows; colours in [0,255] unless
// colors_unit.
Status FillCloud(const std::vector<std::vector<double>>& rows,
                 const ColumnMap& m,
                 double metres,
                 bool colors_are_bytes,
                 const std::string& source,
                 PointCloud* cloud) {
  if (m.x < 0 || m.y < 0 || m.z < 0) {
    return Status::InvalidInput(source + ": no x, y and z columns");
  }
  const bool has_n = m.n[0] >= 0 && m.n[1] >= 0 && m.n[2] >= 0;
  const bool has_c = m.c[0] >= 0 && m.c[1] >= 0 && m.c[2] >= 0;
  *cloud = PointCloud();
  cloud->positions.reserve(rows.size());
  for (const auto& r : rows) {
    cloud->positions.emplace_back(r[m.x] * metres, r[m.y] * metres,
                                  r[m.z] * metres);
    if (!cloud->positions.back().allFinite()) {
      return Status::InvalidInput(source + ": point " +
                                  std::to_string(cloud->positions.size() - 1) +
                                  " has a non-finite coordinate");
    }
    if (has_n) cloud->normals.emplace_back(r[m.n[0]], r[m.n[1]], r[m.n[2]]);
    if (has_c) {
      const float s = colors_are_bytes ? 1.0f / 255.0f : 1.0f;
      cloud->colors.emplace_back(static_cast<float>(r[m.c[0]]) * s,
                                 static_cast<float>(r[m.c[1]]) * s,
                                 static_cast<float>(r[m.c[2]]) * s);
    }
  }
  for (const auto& [col, name] : m.scalars) {
    std::vector<double>& v = cloud->scalars[name];
    v.reserve(rows.size());
    for (const auto& r : rows) v.push_back(r[col]);
  }
  return Status::Ok();
}

}  // namespace

bool PointCloudReadOptions::IsValid(std::string* error) const {
  if (max_points <= 0) {
    *error = "max_points: " + std::to_string(max_points) + " must be > 0";
    return false;
  }
  return true;
}

// -------------------------------------------------------------------- XYZ --

Status ParseXyzCloud(const std::string& text,
                     const std::string& source,
                     const PointCloudReadOptions& options,
                     PointCloud* cloud) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidInput(error);
  std::vector<std::vector<double>> rows;
  std::vector<std::string> header;
  size_t columns = 0;
  int line_number = 0;
  size_t pos = 0;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_number;
    if (line_number == 1 && line.size() >= 3 &&
        line.compare(0, 3, "\xEF\xBB\xBF") == 0)
      line.erase(0, 3);
    for (const char* c : {"#", "//"}) {
      const size_t k = line.find(c);
      if (k != std::string::npos) line.resize(k);
    }
    const std::vector<std::string> tokens = Tokens(line, " \t\r,;");
    if (tokens.empty()) continue;
    std::vector<double> row(tokens.size());
    bool numeric = true;
    for (size_t i = 0; i < tokens.size() && numeric; ++i) {
      numeric = ParseDouble(tokens[i], &row[i]);
    }
    if (!numeric) {
      if (rows.empty() && header.empty()) {
        header = tokens;
        columns = tokens.size();
        continue;
      }
      return Status::InvalidInput(FileLineMessage(
          source, line_number, "expected numbers, got '" + line + "'"));
    }
    if (columns == 0) columns = tokens.size();
    if (tokens.size() != columns) {
      return Status::InvalidInput(FileLineMessage(
          source, line_number,
          "expected " + std::to_string(columns) + " columns, got " +
              std::to_string(tokens.size())));
    }
    if (static_cast<int64_t>(rows.size()) >= options.max_points) {
      return Status::InvalidInput(source + ": more than max_points points");
    }
    rows.push_back(std::move(row));
  }
  if (columns < 3) {
    return Status::InvalidInput(source + ": need at least 3 columns (x y z)");
  }
  ColumnMap m;
  bool bytes = true;
  if (!header.empty()) {
    for (size_t i = 0; i < header.size(); ++i)
      AssignColumn(&m, static_cast<int>(i), header[i]);
    // Colours are 0..255 unless every value lies in [0, 1].
    bool unit_range = !rows.empty() && m.c[0] >= 0;
    for (const auto& r : rows)
      for (int k = 0; k < 3 && m.c[k] >= 0; ++k)
        unit_range = unit_range && r[m.c[k]] <= 1.0;
    bytes = !unit_range;
  } else {
    m.x = 0;
    m.y = 1;
    m.z = 2;
    if (columns == 6) {
      bool rgb = !rows.empty();
      for (const auto& r : rows) {
        for (int k = 3; k < 6; ++k) {
          rgb = rgb && r[k] >= 0 && r[k] <= 255 && r[k] == std::floor(r[k]);
        }
      }
      for (int k = 0; k < 3; ++k) (rgb ? m.c[k] : m.n[k]) = 3 + k;
    } else {
      for (size_t i = 3; i < columns; ++i)
        m.scalars.emplace_back(static_cast<int>(i),
                               "field" + std::to_string(i));
    }
  }
  return FillCloud(rows, m, MetresPerUnit(options.unit), bytes, source, cloud);
}

// -------------------------------------------------------------------- PLY --

namespace {

// Reads the header lines up to end_header; *data_start is the first data byte.
Status ReadHeaderLines(const std::string& bytes,
                       const std::string& end_marker,
                       const std::string& source,
                       std::vector<std::string>* lines,
                       size_t* data_start) {
  size_t pos = 0;
  while (pos < bytes.size() && lines->size() < 10000) {
    size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) break;
    std::string line = bytes.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines->push_back(line);
    pos = end + 1;
    if (end_marker.empty() ? false : line.rfind(end_marker, 0) == 0) {
      *data_start = pos;
      return Status::Ok();
    }
  }
  return Status::InvalidInput(source + ": header has no '" + end_marker +
                              "' line");
}

}  // namespace

Status ParsePlyCloud(const std::string& bytes,
                     const std::string& source,
                     const PointCloudReadOptions& options,
                     PointCloud* cloud) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidInput(error);
  internal::PlyHeader header;
  Status s = internal::ParsePlyHeader(bytes, source, &header);
  if (!s.ok()) return s;
  for (const internal::PlyElement& e : header.elements) {
    if (e.count > options.max_points) {
      return Status::InvalidInput(FileLineMessage(
          source, e.header_line,
          "bad element count '" + std::to_string(e.count) + "'"));
    }
  }
  internal::PlyBodyDecoder decoder(bytes, header, source);
  internal::PlyElementData data;
  bool found = false;
  for (const internal::PlyElement& e : header.elements) {
    const bool vertex = e.name == "vertex";
    s = decoder.Decode(e, vertex ? &data : nullptr);
    if (!s.ok()) return s;
    if (!vertex) continue;
    ColumnMap m;
    for (size_t i = 0; i < e.properties.size(); ++i) {
      if (!e.properties[i].is_list)
        AssignColumn(&m, static_cast<int>(i), e.properties[i].name);
    }
    if (m.x < 0 || m.y < 0 || m.z < 0) {
      return Status::InvalidInput(source + ": no x, y and z columns");
    }
    bool colors_are_bytes = true;
    for (int k = 0; k < 3; ++k) {
      if (m.c[k] >= 0 &&
          e.properties[m.c[k]].type != internal::PlyScalarType::kUint8)
        colors_are_bytes = false;
    }
    // "alpha" and other properties become scalars; drop alpha.
    m.scalars.erase(std::remove_if(m.scalars.begin(), m.scalars.end(),
                                   [](const auto& c) {
                                     return Lower(c.second) == "alpha";
                                   }),
                    m.scalars.end());
    std::vector<std::vector<double>> rows(
        static_cast<size_t>(e.count),
        std::vector<double>(e.properties.size(), 0.0));
    for (size_t i = 0; i < e.properties.size(); ++i) {
      for (size_t r = 0; r < rows.size(); ++r) rows[r][i] = data.columns[i][r];
    }
    found = true;
    s = FillCloud(rows, m, MetresPerUnit(options.unit), colors_are_bytes,
                  source, cloud);
    if (!s.ok()) return s;
  }
  if (!found) return Status::InvalidInput(source + ": no 'vertex' element");
  return Status::Ok();
}

// -------------------------------------------------------------------- PCD --

Status ParsePcdCloud(const std::string& bytes,
                     const std::string& source,
                     const PointCloudReadOptions& options,
                     PointCloud* cloud) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidInput(error);
  std::vector<std::string> lines;
  size_t data = 0;
  Status s = ReadHeaderLines(bytes, "DATA", source, &lines, &data);
  if (!s.ok()) return s;
  std::vector<std::string> fields, types;
  std::vector<int> sizes, counts;
  int64_t points = -1, width = -1, height = 1;
  std::string mode;
  for (size_t i = 0; i < lines.size(); ++i) {
    std::string l = lines[i];
    const size_t hash = l.find('#');
    if (hash != std::string::npos) l.resize(hash);
    const auto t = Tokens(l, " \t");
    if (t.empty()) continue;
    const int line = static_cast<int>(i) + 1;
    auto ints = [&](std::vector<int>* out) {
      for (size_t k = 1; k < t.size(); ++k) {
        double v;
        if (!ParseDouble(t[k], &v) || v < 0 || v > 1e9) return false;
        out->push_back(static_cast<int>(v));
      }
      return true;
    };
    auto one = [&](int64_t* out) {
      double v;
      if (t.size() != 2 || !ParseDouble(t[1], &v) || v < 0 || v > 1e12)
        return false;
      *out = static_cast<int64_t>(v);
      return true;
    };
    bool ok = true;
    if (t[0] == "FIELDS")
      fields.assign(t.begin() + 1, t.end());
    else if (t[0] == "TYPE")
      types.assign(t.begin() + 1, t.end());
    else if (t[0] == "SIZE")
      ok = ints(&sizes);
    else if (t[0] == "COUNT")
      ok = ints(&counts);
    else if (t[0] == "WIDTH")
      ok = one(&width);
    else if (t[0] == "HEIGHT")
      ok = one(&height);
    else if (t[0] == "POINTS")
      ok = one(&points);
    else if (t[0] == "DATA")
      mode = t.size() > 1 ? t[1] : "";
    if (!ok)
      return Status::InvalidInput(
          FileLineMessage(source, line, "bad " + t[0] + " line"));
  }
  if (counts.empty()) counts.assign(fields.size(), 1);
  if (fields.empty() || sizes.size() != fields.size() ||
      types.size() != fields.size() || counts.size() != fields.size()) {
    return Status::InvalidInput(source +
                                ": FIELDS, SIZE, TYPE and COUNT disagree");
  }
  if (points < 0) points = width * height;
  if (points < 0 || points > options.max_points) {
    return Status::InvalidInput(source + ": bad POINTS/WIDTH/HEIGHT");
  }
  // One column per field element; rgb fields are unpacked to three.
  using internal::PlyScalarType;
  std::vector<PlyScalarType> field_type(fields.size());
  for (size_t f = 0; f < fields.size(); ++f) {
    const std::string& t = types[f];
    const int z = sizes[f];
    bool known = true;
    PlyScalarType st = PlyScalarType::kFloat32;
    if (t == "F" && z == 4) {
      st = PlyScalarType::kFloat32;
    } else if (t == "F" && z == 8) {
      st = PlyScalarType::kFloat64;
    } else if (t == "I" && z == 1) {
      st = PlyScalarType::kInt8;
    } else if (t == "I" && z == 2) {
      st = PlyScalarType::kInt16;
    } else if (t == "I" && z == 4) {
      st = PlyScalarType::kInt32;
    } else if (t == "U" && z == 1) {
      st = PlyScalarType::kUint8;
    } else if (t == "U" && z == 2) {
      st = PlyScalarType::kUint16;
    } else if (t == "U" && z == 4) {
      st = PlyScalarType::kUint32;
    } else {
      known = false;
    }
    if (!known || counts[f] < 1 || counts[f] > 1024) {
      return Status::InvalidInput(source + ": field '" + fields[f] +
                                  "' has unsupported TYPE " + t + " SIZE " +
                                  std::to_string(z));
    }
    field_type[f] = st;
  }
  if (mode != "ascii" && mode != "binary") {
    return Status::InvalidInput(
        source + ": DATA " + mode +
        " is not supported (ascii or binary; save uncompressed)");
  }
  ColumnMap m;
  int columns = 0;
  std::vector<int> rgb_column(fields.size(), -1);
  for (size_t f = 0; f < fields.size(); ++f) {
    const std::string name = Lower(fields[f]);
    if ((name == "rgb" || name == "rgba") && counts[f] == 1 && sizes[f] == 4) {
      rgb_column[f] = columns;
      m.c[0] = columns;
      m.c[1] = columns + 1;
      m.c[2] = columns + 2;
      columns += 3;
      continue;
    }
    if (counts[f] == 1) {
      if (name != "_") AssignColumn(&m, columns, fields[f]);
      ++columns;
    } else {
      columns += counts[f];  // multi-count fields (histograms) are skipped
    }
  }
  std::vector<std::string> ascii_tokens;
  size_t token = 0;
  if (mode == "ascii") ascii_tokens = Tokens(bytes.substr(data), " \t\r\n");
  std::vector<std::vector<double>> rows;
  rows.reserve(static_cast<size_t>(std::min<int64_t>(points, 1 << 20)));
  size_t pos = data;
  for (int64_t p = 0; p < points; ++p) {
    std::vector<double> row(columns, 0.0);
    int col = 0;
    for (size_t f = 0; f < fields.size(); ++f) {
      for (int k = 0; k < counts[f]; ++k) {
        double v = 0;
        uint32_t packed = 0;
        if (mode == "ascii") {
          if (token >= ascii_tokens.size()) {
            return Status::InvalidInput(source + ": data ends at point " +
                                        std::to_string(p) + " of " +
                                        std::to_string(points));
          }
          const std::string& tok = ascii_tokens[token++];
          const char* b = tok.data();
          const char* e = b + tok.size();
          if (b != e && *b == '+') ++b;
          auto r = std::from_chars(b, e, v);
          if (r.ec != std::errc() || r.ptr != e) {
            if (Lower(tok) != "nan") {
              return Status::InvalidInput(source + ": point " +
                                          std::to_string(p) + ": bad number '" +
                                          tok + "'");
            }
            v = std::nan("");
          }
          if (rgb_column[f] >= 0) {
            if (field_type[f] == PlyScalarType::kFloat32) {
              float fv = static_cast<float>(v);
              std::memcpy(&packed, &fv, 4);
            } else {
              packed = static_cast<uint32_t>(v);
            }
          }
        } else {
          if (rgb_column[f] >= 0) {
            if (pos + 4 > bytes.size()) {
              return Status::InvalidInput(
                  source + ": binary data ends at point " + std::to_string(p));
            }
            std::memcpy(&packed, bytes.data() + pos, 4);
            pos += 4;
          } else {
            const size_t size = internal::PlySizeOf(field_type[f]);
            if (bytes.size() - pos < size) {
              return Status::InvalidInput(
                  source + ": binary data ends at point " + std::to_string(p) +
                  " of " + std::to_string(points));
            }
            v = internal::DecodePlyBinaryValue(
                reinterpret_cast<const unsigned char*>(bytes.data()) + pos,
                field_type[f], /*big_endian=*/false);
            pos += size;
          }
        }
        if (rgb_column[f] >= 0) {
          row[col++] = (packed >> 16) & 0xFF;
          row[col++] = (packed >> 8) & 0xFF;
          row[col++] = packed & 0xFF;
        } else {
          row[col++] = v;
        }
      }
    }
    // Organized clouds mark missing points with NaN coordinates.
    if (m.x >= 0 && m.y >= 0 && m.z >= 0 &&
        (!std::isfinite(row[m.x]) || !std::isfinite(row[m.y]) ||
         !std::isfinite(row[m.z]))) {
      continue;
    }
    rows.push_back(std::move(row));
  }
  return FillCloud(rows, m, MetresPerUnit(options.unit), true, source, cloud);
}

Status ReadPointCloud(const std::string& path,
                      const PointCloudReadOptions& options,
                      PointCloud* cloud) {
  const std::string ext = FileExtension(path);
  std::string bytes;
  if (ext == "laz") {
    return Status::InvalidInput(
        path +
        ": compressed LAS (LAZ) is not supported; decompress it with laszip "
        "(laszip -i cloud.laz -o cloud.las)");
  }
  if (ext != "ply" && ext != "pcd" && ext != "xyz" && ext != "txt" &&
      ext != "csv" && ext != "pts" && ext != "asc" && ext != "las") {
    return Status::InvalidInput(path + ": unknown point-cloud extension '" +
                                ext +
                                "' (xyz, txt, csv, pts, asc, ply, pcd, las)");
  }
  Status s = ReadFileToString(path, &bytes);
  if (!s.ok()) return s;
  if (ext == "ply") return ParsePlyCloud(bytes, path, options, cloud);
  if (ext == "pcd") return ParsePcdCloud(bytes, path, options, cloud);
  if (ext == "las") return ParseLasCloud(bytes, path, options, cloud);
  return ParseXyzCloud(bytes, path, options, cloud);
}

}  // namespace plantkit
