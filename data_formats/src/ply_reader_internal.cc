#include "ply_reader_internal.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <utility>

namespace plantkit {
namespace internal {
namespace {

using std::string_view;

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r'; }

std::vector<string_view> SplitWords(string_view line) {
  std::vector<string_view> words;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && IsSpace(line[i])) ++i;
    size_t j = i;
    while (j < line.size() && !IsSpace(line[j])) ++j;
    if (j > i) words.push_back(line.substr(i, j - i));
    i = j;
  }
  return words;
}

// Quotes at most 32 characters of untrusted text in a message.
std::string Quote(string_view s) {
  return "'" + std::string(s.substr(0, 32)) + "'";
}

}  // namespace

bool PlyScalarTypeFromName(string_view name, PlyScalarType* type) {
  static const struct {
    const char* a;
    const char* b;
    PlyScalarType type;
  } kTypes[] = {{"char", "int8", PlyScalarType::kInt8},
                {"uchar", "uint8", PlyScalarType::kUint8},
                {"short", "int16", PlyScalarType::kInt16},
                {"ushort", "uint16", PlyScalarType::kUint16},
                {"int", "int32", PlyScalarType::kInt32},
                {"uint", "uint32", PlyScalarType::kUint32},
                {"float", "float32", PlyScalarType::kFloat32},
                {"double", "float64", PlyScalarType::kFloat64}};
  for (const auto& t : kTypes) {
    if (name == t.a || name == t.b) {
      *type = t.type;
      return true;
    }
  }
  return false;
}

int PlySizeOf(PlyScalarType type) {
  switch (type) {
    case PlyScalarType::kInt8:
    case PlyScalarType::kUint8:
      return 1;
    case PlyScalarType::kInt16:
    case PlyScalarType::kUint16:
      return 2;
    case PlyScalarType::kInt32:
    case PlyScalarType::kUint32:
    case PlyScalarType::kFloat32:
      return 4;
    case PlyScalarType::kFloat64:
      return 8;
  }
  return 1;
}

bool PlyIsIntegral(PlyScalarType type) {
  return type != PlyScalarType::kFloat32 && type != PlyScalarType::kFloat64;
}

double DecodePlyBinaryValue(const unsigned char* b,
                            PlyScalarType type,
                            bool big_endian) {
  // Assemble the value from bytes in file order, independent of the host.
  const int size = PlySizeOf(type);
  std::uint64_t bits = 0;
  for (int i = 0; i < size; ++i) {
    const std::uint64_t byte = b[big_endian ? i : size - 1 - i];
    bits = (bits << 8) | byte;
  }
  switch (type) {
    case PlyScalarType::kInt8:
      return static_cast<std::int8_t>(static_cast<std::uint8_t>(bits));
    case PlyScalarType::kUint8:
      return static_cast<std::uint8_t>(bits);
    case PlyScalarType::kInt16:
      return static_cast<std::int16_t>(static_cast<std::uint16_t>(bits));
    case PlyScalarType::kUint16:
      return static_cast<std::uint16_t>(bits);
    case PlyScalarType::kInt32:
      return static_cast<std::int32_t>(static_cast<std::uint32_t>(bits));
    case PlyScalarType::kUint32:
      return static_cast<std::uint32_t>(bits);
    case PlyScalarType::kFloat32: {
      const std::uint32_t u = static_cast<std::uint32_t>(bits);
      float f;
      std::memcpy(&f, &u, 4);
      return f;
    }
    case PlyScalarType::kFloat64: {
      double d;
      std::memcpy(&d, &bits, 8);
      return d;
    }
  }
  return 0.0;
}

int PlyElement::Find(string_view property) const {
  for (size_t i = 0; i < properties.size(); ++i) {
    if (properties[i].name == property) return static_cast<int>(i);
  }
  return -1;
}

Status ParsePlyHeader(string_view bytes,
                      const std::string& source,
                      PlyHeader* header,
                      bool* complete) {
  if (complete != nullptr) *complete = false;
  *header = PlyHeader();
  size_t start = 0;
  int line = 0;
  while (true) {
    const size_t end = bytes.find('\n', start);
    const bool last = end == string_view::npos;
    const string_view text =
        bytes.substr(start, last ? string_view::npos : end - start);
    ++line;
    const auto error = [&](const std::string& m) {
      return Status::InvalidInput(FileLineMessage(source, line, m));
    };
    const std::vector<string_view> t = SplitWords(text);
    if (line == 1) {
      if (t.size() != 1 || t[0] != "ply") {
        return error("not a PLY file (no 'ply' line)");
      }
    } else if (last) {
      // The header must end with a complete "end_header" line.
    } else if (t.empty() || t[0] == "obj_info") {
    } else if (t[0] == "comment") {
      const size_t at = text.find("comment") + 7;
      string_view c = text.substr(at);
      while (!c.empty() && IsSpace(c.front())) c.remove_prefix(1);
      while (!c.empty() && IsSpace(c.back())) c.remove_suffix(1);
      header->comments.emplace_back(c);
    } else if (t[0] == "format") {
      if (t.size() != 3) return error("bad format line");
      if (t[1] == "ascii") {
        header->format = PlyFormat::kAscii;
      } else if (t[1] == "binary_little_endian") {
        header->format = PlyFormat::kBinaryLittleEndian;
      } else if (t[1] == "binary_big_endian") {
        header->format = PlyFormat::kBinaryBigEndian;
      } else {
        return error("unknown PLY format " + Quote(t[1]));
      }
      header->has_format = true;
    } else if (t[0] == "element") {
      PlyElement e;
      e.header_line = line;
      if (t.size() == 3) {
        e.name = std::string(t[1]);
        const auto r =
            std::from_chars(t[2].data(), t[2].data() + t[2].size(), e.count);
        if (r.ec != std::errc() || r.ptr != t[2].data() + t[2].size()) {
          e.count = -1;
        }
      }
      if (t.size() != 3 || e.count < 0) {
        return error("bad element line (expected 'element NAME COUNT')");
      }
      header->elements.push_back(std::move(e));
    } else if (t[0] == "property") {
      if (header->elements.empty()) return error("property before any element");
      PlyProperty p;
      if (t.size() == 5 && t[1] == "list") {
        p.is_list = true;
        if (!PlyScalarTypeFromName(t[2], &p.count_type)) {
          return error("bad list count type " + Quote(t[2]));
        }
        if (!PlyIsIntegral(p.count_type)) {
          return error("list count type must be an integer type");
        }
        if (!PlyScalarTypeFromName(t[3], &p.type)) {
          return error("unknown property type " + Quote(t[3]));
        }
        p.name = std::string(t[4]);
      } else if (t.size() == 3) {
        if (!PlyScalarTypeFromName(t[1], &p.type)) {
          return error("unknown property type " + Quote(t[1]));
        }
        p.name = std::string(t[2]);
      } else {
        return error("bad property line");
      }
      header->elements.back().properties.push_back(std::move(p));
    } else if (t[0] == "end_header") {
      if (!header->has_format) {
        return Status::InvalidInput(source + ": PLY header has no format line");
      }
      header->body_offset = end + 1;
      header->body_line = line + 1;
      if (complete != nullptr) *complete = true;
      return Status::Ok();
    } else {
      return error("unknown header keyword " + Quote(t[0]));
    }
    if (last) {
      return Status::InvalidInput(source + ": PLY header has no end_header");
    }
    start = end + 1;
  }
}

PlyBodyDecoder::PlyBodyDecoder(string_view bytes,
                               const PlyHeader& header,
                               const std::string& source)
    : body_(bytes.substr(std::min(header.body_offset, bytes.size()))),
      format_(header.format),
      source_(source),
      line_(header.body_line - 1) {}

Status PlyBodyDecoder::Decode(const PlyElement& element, PlyElementData* data) {
  const bool binary = format_ != PlyFormat::kAscii;
  // Every instance takes at least its fixed size (binary) or one byte
  // (ascii; a short last line is reported by the decoder with its line): a
  // count the file cannot hold is refused before anything is allocated.
  size_t min_size = 0;
  for (const PlyProperty& p : element.properties) {
    min_size += binary ? PlySizeOf(p.is_list ? p.count_type : p.type) : 0;
  }
  if (!binary && !element.properties.empty()) min_size = 1;
  // (ascii: the last line may have no newline)
  const size_t room = body_.size() - pos_ + (binary ? 0 : 1);
  if (min_size > 0 &&
      static_cast<std::uint64_t>(element.count) > room / min_size) {
    return Status::InvalidInput(
        source_ + ": header declares " + std::to_string(element.count) + " " +
        element.name + " but the file is too short for them");
  }
  if (data != nullptr) {
    const size_t n = element.properties.size();
    // Ascii: reserve only what the bytes can hold at two per value; longer
    // columns grow as values are actually decoded.
    const size_t reserve =
        binary || n == 0
            ? static_cast<size_t>(element.count)
            : std::min(static_cast<size_t>(element.count), room / (2 * n));
    data->columns.assign(n, {});
    data->list_offsets.assign(n, {});
    data->list_values.assign(n, {});
    for (size_t i = 0; i < n; ++i) {
      data->columns[i].reserve(reserve);
      if (element.properties[i].is_list) {
        data->list_offsets[i].reserve(reserve + 1);
        data->list_offsets[i].push_back(0);
      }
    }
  }
  // An element without properties occupies nothing in the body.
  if (element.properties.empty()) return Status::Ok();
  for (std::int64_t k = 0; k < element.count; ++k) {
    Status status = binary ? DecodeBinaryInstance(element, data)
                           : DecodeAsciiInstance(element, data);
    if (!status.ok()) return status;
  }
  return Status::Ok();
}

Status PlyBodyDecoder::DecodeAsciiInstance(const PlyElement& element,
                                           PlyElementData* data) {
  // One element instance per non-empty line.
  tokens_.clear();
  while (tokens_.empty()) {
    if (pos_ >= body_.size()) {
      return Status::InvalidInput(source_ + ": file ends inside element '" +
                                  element.name + "'");
    }
    size_t end = body_.find('\n', pos_);
    if (end == string_view::npos) end = body_.size();
    tokens_ = SplitWords(body_.substr(pos_, end - pos_));
    pos_ = end + 1;
    ++line_;
  }
  size_t k = 0;
  const auto next = [&](PlyScalarType type, double* v) -> Status {
    if (k >= tokens_.size()) {
      return Status::InvalidInput(FileLineMessage(
          source_, line_, "too few values for element '" + element.name + "'"));
    }
    const string_view t = tokens_[k++];
    const char* first = t.data();
    const char* last = t.data() + t.size();
    if (*first == '+') ++first;
    const auto r = std::from_chars(first, last, *v);
    if (first == last || r.ec != std::errc() || r.ptr != last) {
      return Status::InvalidInput(
          FileLineMessage(source_, line_, "not a number: " + Quote(t)));
    }
    if (PlyIsIntegral(type) && *v != std::floor(*v)) {
      return Status::InvalidInput(
          FileLineMessage(source_, line_, "integer expected, got " + Quote(t)));
    }
    return Status::Ok();
  };
  for (size_t p = 0; p < element.properties.size(); ++p) {
    const PlyProperty& prop = element.properties[p];
    double v;
    Status s = next(prop.is_list ? prop.count_type : prop.type, &v);
    if (!s.ok()) return s;
    if (data != nullptr) data->columns[p].push_back(v);
    if (!prop.is_list) continue;
    if (!(v >= 0) || v > static_cast<double>(tokens_.size() - k)) {
      return Status::InvalidInput(
          FileLineMessage(source_, line_, "bad list length"));
    }
    const size_t count = static_cast<size_t>(v);
    for (size_t j = 0; j < count; ++j) {
      s = next(prop.type, &v);
      if (!s.ok()) return s;
      if (data != nullptr) data->list_values[p].push_back(v);
    }
    if (data != nullptr) {
      data->list_offsets[p].push_back(
          static_cast<std::int64_t>(data->list_values[p].size()));
    }
  }
  if (k != tokens_.size()) {
    return Status::InvalidInput(
        FileLineMessage(source_, line_,
                        "expected " + std::to_string(k) + " values, got " +
                            std::to_string(tokens_.size())));
  }
  return Status::Ok();
}

Status PlyBodyDecoder::DecodeBinaryInstance(const PlyElement& element,
                                            PlyElementData* data) {
  for (size_t p = 0; p < element.properties.size(); ++p) {
    const PlyProperty& prop = element.properties[p];
    double v;
    Status s = ReadBinary(prop.is_list ? prop.count_type : prop.type, element,
                          prop, &v);
    if (!s.ok()) return s;
    if (data != nullptr) data->columns[p].push_back(v);
    if (!prop.is_list) continue;
    const double room =
        static_cast<double>((body_.size() - pos_) / PlySizeOf(prop.type));
    if (v < 0 || v > room) {
      return Status::InvalidInput(
          source_ + ": element '" + element.name + "' property '" + prop.name +
          "': bad list length " + std::to_string(static_cast<std::int64_t>(v)));
    }
    const size_t count = static_cast<size_t>(v);
    for (size_t j = 0; j < count; ++j) {
      s = ReadBinary(prop.type, element, prop, &v);
      if (!s.ok()) return s;
      if (data != nullptr) data->list_values[p].push_back(v);
    }
    if (data != nullptr) {
      data->list_offsets[p].push_back(
          static_cast<std::int64_t>(data->list_values[p].size()));
    }
  }
  return Status::Ok();
}

Status PlyBodyDecoder::ReadBinary(PlyScalarType type,
                                  const PlyElement& element,
                                  const PlyProperty& property,
                                  double* value) {
  const size_t size = static_cast<size_t>(PlySizeOf(type));
  if (body_.size() - pos_ < size) {
    return Status::InvalidInput(source_ + ": file ends inside element '" +
                                element.name + "' (property '" + property.name +
                                "')");
  }
  *value = DecodePlyBinaryValue(
      reinterpret_cast<const unsigned char*>(body_.data()) + pos_, type,
      format_ == PlyFormat::kBinaryBigEndian);
  pos_ += size;
  return Status::Ok();
}

}  // namespace internal
}  // namespace plantkit
