#include "plantkit/acquisition/polhemus_codec.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <utility>

#include "plantkit/data_formats/enum_names.h"

namespace plantkit {

namespace {

constexpr EnumName<PolhemusDialect> kDialectNames[] = {
    {PolhemusDialect::kLiberty, "liberty"},
    {PolhemusDialect::kLiberty, "patriot"},
    {PolhemusDialect::kFastrak, "fastrak"}};
constexpr EnumName<PolhemusFormat> kFormatNames[] = {
    {PolhemusFormat::kAscii, "ascii"}, {PolhemusFormat::kBinary, "binary"}};
constexpr EnumName<PolhemusUnits> kUnitNames[] = {
    {PolhemusUnits::kInches, "in"},
    {PolhemusUnits::kInches, "inches"},
    {PolhemusUnits::kCentimetres, "cm"},
    {PolhemusUnits::kCentimetres, "centimetres"}};
constexpr EnumName<StylusMode> kStylusModeNames[] = {
    {StylusMode::kMarker, "marker"}, {StylusMode::kPoint, "point"}};

}  // namespace

const char* ToString(PolhemusDialect dialect) {
  return NameOf(kDialectNames, dialect);
}
bool FromString(const std::string& text, PolhemusDialect* dialect) {
  return ValueOf(kDialectNames, text, dialect);
}
const char* ToString(PolhemusFormat format) {
  return NameOf(kFormatNames, format);
}
bool FromString(const std::string& text, PolhemusFormat* format) {
  return ValueOf(kFormatNames, text, format);
}
const char* ToString(PolhemusUnits units) { return NameOf(kUnitNames, units); }
bool FromString(const std::string& text, PolhemusUnits* units) {
  return ValueOf(kUnitNames, text, units);
}
double MetresPerUnit(PolhemusUnits units) {
  return units == PolhemusUnits::kInches ? 0.0254 : 0.01;
}

const char* ToString(StylusMode mode) { return NameOf(kStylusModeNames, mode); }
bool FromString(const std::string& text, StylusMode* mode) {
  return ValueOf(kStylusModeNames, text, mode);
}

bool IsSupportedItem(PolhemusDialect dialect, int item) {
  if (dialect == PolhemusDialect::kFastrak) {
    return item == 0 || item == 1 || item == 2 || item == 4 ||
           item == polhemus_item::kFastrakQuaternion ||
           item == polhemus_item::kFastrakStylus;
  }
  return item >= 0 && item <= 12;
}

int BinaryItemSize(int item) {
  switch (item) {
    case 0:
      return 1;
    case 1:
      return 2;
    case 2:
    case 3:
    case 4:
    case 5:
      return 12;
    case 6:
      return 36;
    case 7:
      return 16;
    case 8:
    case 9:
    case 10:
    case 11:
    case 12:
      return 4;
    default:
      return 0;
  }
}

int BinaryBodySize(const std::vector<int>& items) {
  int size = 0;
  for (int item : items) size += BinaryItemSize(item);
  return size;
}

// ---------------------------------------------------------------- commands --

namespace polhemus_command {
namespace {
std::string StationField(int station) {
  return station <= 0 ? std::string("*") : std::to_string(station);
}
std::string Number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}
}  // namespace

std::string Handshake() { return "\r"; }
std::string SingleRecord() { return "P"; }
std::string Continuous() { return "C\r"; }
std::string Format(PolhemusFormat format) {
  return format == PolhemusFormat::kAscii ? "F0\r" : "F1\r";
}
std::string Units(PolhemusUnits units) {
  return units == PolhemusUnits::kInches ? "U0\r" : "U1\r";
}
std::string OutputList(int station, const std::vector<int>& items) {
  std::string s = "O" + StationField(station);
  for (int item : items) s += "," + std::to_string(item);
  return s + "\r";
}
std::string Hemisphere(int station, const Eigen::Vector3d& zenith) {
  return "H" + StationField(station) + "," + Number(zenith.x()) + "," +
         Number(zenith.y()) + "," + Number(zenith.z()) + "\r";
}
std::string StylusFunction(int station, StylusMode mode) {
  return "L" + StationField(station) + "," +
         std::to_string(static_cast<int>(mode)) + "\r";
}
std::string WhoAmI() { return "\x16\r"; }
std::string ActiveStations() {
  return "\x15"
         "0\r";
}
std::string ResetCounters() { return "Q0\r"; }
std::string Reinitialize() { return "\x19\r"; }
}  // namespace polhemus_command

// ----------------------------------------------------------------- options --

bool PolhemusStreamOptions::IsValid(std::string* error) const {
  if (items.empty()) {
    *error = "items: the O list is empty";
    return false;
  }
  for (int item : items) {
    if (!IsSupportedItem(dialect, item)) {
      *error = "items: unsupported output item " + std::to_string(item) +
               " for " + ToString(dialect);
      return false;
    }
  }
  if (dialect == PolhemusDialect::kFastrak &&
      format == PolhemusFormat::kBinary) {
    *error = "format: binary FASTRAK records are not supported";
    return false;
  }
  if (format == PolhemusFormat::kAscii &&
      items.back() != polhemus_item::kCrLf) {
    *error =
        "items: an ASCII O list must end with item 1 (CR LF) so records can "
        "be framed";
    return false;
  }
  if (format == PolhemusFormat::kBinary && BinaryBodySize(items) > 1000) {
    *error = "items: a P&O frame must be at most 1000 bytes";
    return false;
  }
  if (max_station < 1 || max_station > 99) {
    *error = "max_station: " + std::to_string(max_station) + " not in [1, 99]";
    return false;
  }
  if (max_pending_bytes < 64) {
    *error = "max_pending_bytes: " + std::to_string(max_pending_bytes) +
             " is below 64";
    return false;
  }
  return true;
}

// ---------------------------------------------------------------- encoding --

namespace {

void AppendU32(std::string* s, uint32_t v) {
  for (int i = 0; i < 4; ++i)
    s->push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
void AppendF32(std::string* s, double v) {
  float f = static_cast<float>(v);
  uint32_t u;
  std::memcpy(&u, &f, 4);
  AppendU32(s, u);
}
uint32_t ReadU32(const char* p) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i)
    v |= static_cast<uint32_t>(static_cast<uint8_t>(p[i])) << (8 * i);
  return v;
}
double ReadF32(const char* p) {
  uint32_t u = ReadU32(p);
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

// "Sxxx.xxxB": sign next to the digits, padded to 8, then a blank.
void AppendFixed(std::string* s, double v, int width, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%*.*f", width, decimals, v);
  *s += buf;
}

// "Sx.xxxxxxESxxxB": the manual's extended precision with a 3-digit exponent.
void AppendExtended(std::string* s, double v) {
  char buf[64];
  int exponent = 0;
  double m = std::fabs(v);
  if (m != 0.0 && std::isfinite(m)) {
    exponent = static_cast<int>(std::floor(std::log10(m)));
    m /= std::pow(10.0, exponent);
    if (m >= 9.9999995) {  // rounding to 6 decimals carries into the next digit
      m /= 10.0;
      ++exponent;
    }
  }
  std::snprintf(buf, sizeof(buf), "%c%.6fE%c%03d ", v < 0 ? '-' : ' ', m,
                exponent < 0 ? '-' : '+', std::abs(exponent));
  *s += buf;
}

Eigen::Vector3d Or3(const std::optional<Eigen::Vector3d>& v) {
  return v ? *v : Eigen::Vector3d::Zero();
}

}  // namespace

std::string EncodeBinaryFrame(const std::string& preamble,
                              int station,
                              char command,
                              uint8_t error,
                              const std::string& body) {
  std::string s;
  s.push_back(preamble.size() > 0 ? preamble[0] : 'P');
  s.push_back(preamble.size() > 1 ? preamble[1] : 'A');
  s.push_back(static_cast<char>(station));
  s.push_back(command);
  s.push_back(static_cast<char>(error));
  s.push_back(0);
  const uint16_t size = static_cast<uint16_t>(body.size());
  s.push_back(static_cast<char>(size & 0xFF));
  s.push_back(static_cast<char>(size >> 8));
  return s + body;
}

std::string EncodeRecord(const PolhemusStreamOptions& options,
                         const PolhemusRecord& r) {
  const bool fastrak = options.dialect == PolhemusDialect::kFastrak;
  const Eigen::Vector3d pos = Or3(r.position);
  const Eigen::Vector3d eul = Or3(r.euler_deg);
  const Eigen::Vector4d q =
      r.quaternion ? *r.quaternion : Eigen::Vector4d(1, 0, 0, 0);
  const Eigen::Matrix3d dcm =
      r.direction_cosines ? *r.direction_cosines : Eigen::Matrix3d::Identity();
  std::string s;
  if (options.format == PolhemusFormat::kBinary) {
    for (int item : options.items) {
      switch (item) {
        case 0:
          s += ' ';
          break;
        case 1:
          s += "\r\n";
          break;
        case 2:
        case 3:
          for (int i = 0; i < 3; ++i) AppendF32(&s, pos[i]);
          break;
        case 4:
        case 5:
          for (int i = 0; i < 3; ++i) AppendF32(&s, eul[i]);
          break;
        case 6:
          for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) AppendF32(&s, dcm(i, j));
          break;
        case 7:
          for (int i = 0; i < 4; ++i) AppendF32(&s, q[i]);
          break;
        case 8:
          AppendU32(&s, r.timestamp_ms.value_or(0));
          break;
        case 9:
          AppendU32(&s, r.frame_count.value_or(0));
          break;
        case 10:
          AppendU32(&s, static_cast<uint32_t>(r.stylus.value_or(0)));
          break;
        case 11:
          AppendU32(&s, static_cast<uint32_t>(r.distortion.value_or(0)));
          break;
        case 12:
          AppendU32(&s, static_cast<uint32_t>(r.external_sync.value_or(0)));
          break;
        default:
          break;
      }
    }
    const uint8_t err = r.error == ' ' ? 0 : static_cast<uint8_t>(r.error);
    return EncodeBinaryFrame(r.preamble.empty() ? "PA" : r.preamble, r.station,
                             r.command ? r.command : 'P', err, s);
  }
  char header[8];
  if (fastrak) {
    std::snprintf(header, sizeof(header), "0%d%c", r.station % 10, r.error);
  } else {
    std::snprintf(header, sizeof(header), "%02d%c ", r.station % 100, r.error);
  }
  s = header;
  for (int item : options.items) {
    if (fastrak) {
      switch (item) {
        case 0:
          s += ' ';
          break;
        case 1:
          s += "\r\n";
          break;
        case 2:
          for (int i = 0; i < 3; ++i) AppendFixed(&s, pos[i], 7, 2);
          break;
        case 4:
          for (int i = 0; i < 3; ++i) AppendFixed(&s, eul[i], 7, 2);
          break;
        case polhemus_item::kFastrakQuaternion:
          for (int i = 0; i < 4; ++i) AppendFixed(&s, q[i], 7, 4);
          break;
        case polhemus_item::kFastrakStylus:
          s += static_cast<char>('0' + (r.stylus.value_or(0) ? 1 : 0));
          break;
        default:
          break;
      }
      continue;
    }
    switch (item) {
      case 0:
        s += ' ';
        break;
      case 1:
        s += "\r\n";
        break;
      case 2:
        for (int i = 0; i < 3; ++i) {
          AppendFixed(&s, pos[i], 8, 3);
          s += ' ';
        }
        break;
      case 3:
        for (int i = 0; i < 3; ++i) AppendExtended(&s, pos[i]);
        break;
      case 4:
        for (int i = 0; i < 3; ++i) {
          AppendFixed(&s, eul[i], 8, 3);
          s += ' ';
        }
        break;
      case 5:
        for (int i = 0; i < 3; ++i) AppendExtended(&s, eul[i]);
        break;
      case 6:
        for (int i = 0; i < 3; ++i) {
          for (int j = 0; j < 3; ++j) {
            AppendFixed(&s, dcm(i, j), 8, 5);
            s += ' ';
          }
          s += "\r\n";
        }
        break;
      case 7:
        for (int i = 0; i < 4; ++i) {
          AppendFixed(&s, q[i], 8, 5);
          s += ' ';
        }
        break;
      case 8:
        s += std::to_string(r.timestamp_ms.value_or(0)) + " ";
        break;
      case 9:
        s += std::to_string(r.frame_count.value_or(0)) + " ";
        break;
      case 10:
        s += static_cast<char>('0' + (r.stylus.value_or(0) ? 1 : 0));
        break;
      case 11:
        s +=
            static_cast<char>('0' + std::clamp(r.distortion.value_or(0), 0, 9));
        break;
      case 12:
        s += static_cast<char>('0' +
                               std::clamp(r.external_sync.value_or(0), 0, 9));
        break;
      default:
        break;
    }
  }
  return s;
}

// ---------------------------------------------------------------- decoding --

namespace {

bool IsErrorChar(char c) {
  return c == ' ' || (c >= 'a' && c <= 'g') || c == 'u' ||
         (c >= 'A' && c <= 'G') || c == 'I';
}
bool IsDigit(char c) { return c >= '0' && c <= '9'; }

void SkipBlanks(const std::string& s, size_t* pos) {
  while (*pos < s.size() && s[*pos] == ' ') ++*pos;
}

// A signed decimal number starting after blanks; stops at the first character
// that cannot continue it, so touching fields ("30.01-150.70") split.
bool ScanNumber(const std::string& s, size_t* pos, double* value) {
  SkipBlanks(s, pos);
  size_t i = *pos;
  std::string token;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) {
    if (s[i] == '-') token += '-';
    ++i;
  }
  size_t digits = 0;
  while (i < s.size() && IsDigit(s[i])) token += s[i++], ++digits;
  if (i < s.size() && s[i] == '.') {
    token += s[i++];
    while (i < s.size() && IsDigit(s[i])) token += s[i++], ++digits;
  }
  if (digits == 0) return false;
  if (i < s.size() && (s[i] == 'E' || s[i] == 'e')) {
    size_t j = i + 1;
    std::string exp = "e";
    if (j < s.size() && (s[j] == '+' || s[j] == '-')) {
      if (s[j] == '-') exp += '-';
      ++j;
    }
    size_t exp_digits = 0;
    while (j < s.size() && IsDigit(s[j])) exp += s[j++], ++exp_digits;
    if (exp_digits == 0) return false;
    token += exp;
    i = j;
  }
  double v = 0.0;
  auto res = std::from_chars(token.data(), token.data() + token.size(), v);
  if (res.ec != std::errc() || res.ptr != token.data() + token.size())
    return false;
  *value = v;
  *pos = i;
  return true;
}

bool ScanUnsigned(const std::string& s, size_t* pos, uint32_t* value) {
  SkipBlanks(s, pos);
  size_t i = *pos;
  uint64_t v = 0;
  size_t digits = 0;
  while (i < s.size() && IsDigit(s[i]) && digits < 10) {
    v = v * 10 + static_cast<uint64_t>(s[i] - '0');
    ++i;
    ++digits;
  }
  if (digits == 0 || v > 0xFFFFFFFFull) return false;
  *value = static_cast<uint32_t>(v);
  *pos = i;
  return true;
}

bool ScanDigitFlag(const std::string& s, size_t* pos, int* value) {
  SkipBlanks(s, pos);
  if (*pos >= s.size() || !IsDigit(s[*pos])) return false;
  *value = s[*pos] - '0';
  ++*pos;
  return true;
}

bool ScanCrLf(const std::string& s, size_t* pos) {
  SkipBlanks(s, pos);
  if (*pos + 1 < s.size() + 0 && s[*pos] == '\r' && s[*pos + 1] == '\n') {
    *pos += 2;
    return true;
  }
  return false;
}

bool ScanVector(const std::string& s, size_t* pos, int n, double* out) {
  for (int i = 0; i < n; ++i) {
    if (!ScanNumber(s, pos, &out[i])) return false;
  }
  return true;
}

// FASTRAK fields are exactly `width` characters and may touch their
// neighbours, including a following one-digit stylus flag.
bool ScanFixedVector(
    const std::string& s, size_t* pos, int n, int width, double* out) {
  for (int i = 0; i < n; ++i) {
    if (*pos + width > s.size()) return false;
    const std::string field = s.substr(*pos, width);
    size_t p = 0;
    if (!ScanNumber(field, &p, &out[i]) || p != field.size()) return false;
    *pos += width;
  }
  return true;
}

Status ItemError(int item, size_t pos) {
  return Status::InvalidInput("byte " + std::to_string(pos) +
                              ": cannot read output item " +
                              std::to_string(item));
}

// Number of LF bytes one ASCII record carries.
int AsciiLineCount(const std::vector<int>& items) {
  int n = 0;
  for (int item : items) {
    if (item == polhemus_item::kCrLf) n += 1;
    if (item == polhemus_item::kDirectionCosines) n += 3;
  }
  return n;
}

bool ValidHeader(const PolhemusStreamOptions& o,
                 const std::string& s,
                 size_t i) {
  if (o.dialect == PolhemusDialect::kFastrak) {
    if (i + 3 > s.size()) return false;
    return s[i] == '0' && IsDigit(s[i + 1]) && s[i + 1] != '0' &&
           (s[i + 1] - '0') <= o.max_station && IsErrorChar(s[i + 2]);
  }
  if (i + 4 > s.size()) return false;
  if (!IsDigit(s[i]) || !IsDigit(s[i + 1])) return false;
  const int station = (s[i] - '0') * 10 + (s[i + 1] - '0');
  return station >= 1 && station <= o.max_station && IsErrorChar(s[i + 2]) &&
         s[i + 3] == ' ';
}

bool IsCommandLetter(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}

bool ValidReplyHeader(const std::string& s, size_t i) {
  if (i + 5 > s.size()) return false;
  return IsDigit(s[i]) && IsDigit(s[i + 1]) && IsCommandLetter(s[i + 2]) &&
         (IsErrorChar(s[i + 3]) || IsDigit(s[i + 3])) && s[i + 4] == ' ';
}

bool PlausibleRecord(const PolhemusRecord& r) {
  if (r.position &&
      (!r.position->allFinite() || r.position->cwiseAbs().maxCoeff() > 1e4))
    return false;
  if (r.euler_deg &&
      (!r.euler_deg->allFinite() || r.euler_deg->cwiseAbs().maxCoeff() > 360.5))
    return false;
  if (r.quaternion) {
    if (!r.quaternion->allFinite()) return false;
    const double n = r.quaternion->norm();
    if (n < 0.9 || n > 1.1) return false;
  }
  if (r.direction_cosines && !r.direction_cosines->allFinite()) return false;
  if (r.stylus && *r.stylus != 0 && *r.stylus != 1) return false;
  return true;
}

// Binary command bytes that carry replies rather than P&O records.
bool IsReplyCommand(uint8_t c) {
  if (c >= 0x01 && c <= 0x1A) return true;  // control commands (^U, ^V, ...)
  return std::strchr("FLUOHRZXYNQGBDIEST@", static_cast<char>(c)) != nullptr &&
         c != 0;
}

}  // namespace

Status DecodeAsciiRecord(const PolhemusStreamOptions& o,
                         const std::string& s,
                         PolhemusRecord* r) {
  *r = PolhemusRecord();
  if (!ValidHeader(o, s, 0)) {
    return Status::InvalidInput("byte 0: not a P&O record header");
  }
  size_t pos;
  if (o.dialect == PolhemusDialect::kFastrak) {
    r->station = s[1] - '0';
    r->error = s[2];
    pos = 3;
  } else {
    r->station = (s[0] - '0') * 10 + (s[1] - '0');
    r->error = s[2];
    pos = 4;
  }
  const bool fastrak = o.dialect == PolhemusDialect::kFastrak;
  for (int item : o.items) {
    double v[9];
    const size_t start = pos;
    bool ok = true;
    if (item == 0) {
      ok = pos < s.size() && s[pos] == ' ';
      if (ok) ++pos;
    } else if (item == 1) {
      ok = ScanCrLf(s, &pos);
    } else if (fastrak && (item == 2 || item == 4)) {
      ok = ScanFixedVector(s, &pos, 3, 7, v);
      if (ok)
        (item == 2 ? r->position : r->euler_deg) =
            Eigen::Vector3d(v[0], v[1], v[2]);
    } else if (fastrak && item == polhemus_item::kFastrakQuaternion) {
      ok = ScanFixedVector(s, &pos, 4, 7, v);
      if (ok) r->quaternion = Eigen::Vector4d(v[0], v[1], v[2], v[3]);
    } else if (item == 2 || item == 3) {
      ok = ScanVector(s, &pos, 3, v);
      if (ok) r->position = Eigen::Vector3d(v[0], v[1], v[2]);
    } else if (item == 4 || item == 5) {
      ok = ScanVector(s, &pos, 3, v);
      if (ok) r->euler_deg = Eigen::Vector3d(v[0], v[1], v[2]);
    } else if (!fastrak && item == 6) {
      Eigen::Matrix3d m;
      for (int row = 0; row < 3 && ok; ++row) {
        ok = ScanVector(s, &pos, 3, v) && ScanCrLf(s, &pos);
        if (ok) m.row(row) << v[0], v[1], v[2];
      }
      if (ok) r->direction_cosines = m;
    } else if ((!fastrak && item == 7) ||
               (fastrak && item == polhemus_item::kFastrakQuaternion)) {
      ok = ScanVector(s, &pos, 4, v);
      if (ok) r->quaternion = Eigen::Vector4d(v[0], v[1], v[2], v[3]);
    } else if (!fastrak && (item == 8 || item == 9)) {
      uint32_t u = 0;
      ok = ScanUnsigned(s, &pos, &u);
      if (ok) (item == 8 ? r->timestamp_ms : r->frame_count) = u;
    } else if ((!fastrak && item == 10) ||
               (fastrak && item == polhemus_item::kFastrakStylus)) {
      int f = 0;
      ok = ScanDigitFlag(s, &pos, &f) && f <= 1;
      if (ok) r->stylus = f;
    } else if (!fastrak && (item == 11 || item == 12)) {
      int f = 0;
      ok = ScanDigitFlag(s, &pos, &f);
      if (ok) (item == 11 ? r->distortion : r->external_sync) = f;
    } else {
      ok = false;
    }
    if (!ok) return ItemError(item, start);
  }
  if (pos != s.size()) {
    return Status::InvalidInput("byte " + std::to_string(pos) +
                                ": unexpected bytes after the last item");
  }
  if (!PlausibleRecord(*r)) {
    return Status::InvalidInput("byte 0: values out of range");
  }
  return Status::Ok();
}

Status DecodeBinaryBody(const std::vector<int>& items,
                        const std::string& body,
                        PolhemusRecord* r) {
  const int expected = BinaryBodySize(items);
  if (static_cast<int>(body.size()) != expected) {
    return Status::InvalidInput(
        "binary body of " + std::to_string(body.size()) +
        " bytes, the O list needs " + std::to_string(expected));
  }
  const char* p = body.data();
  size_t off = 0;
  for (int item : items) {
    const char* q = p + off;
    switch (item) {
      case 0:
        if (q[0] != ' ') return ItemError(item, off);
        break;
      case 1:
        if (q[0] != '\r' || q[1] != '\n') return ItemError(item, off);
        break;
      case 2:
      case 3:
        r->position =
            Eigen::Vector3d(ReadF32(q), ReadF32(q + 4), ReadF32(q + 8));
        break;
      case 4:
      case 5:
        r->euler_deg =
            Eigen::Vector3d(ReadF32(q), ReadF32(q + 4), ReadF32(q + 8));
        break;
      case 6: {
        Eigen::Matrix3d m;
        for (int i = 0; i < 9; ++i) m(i / 3, i % 3) = ReadF32(q + 4 * i);
        r->direction_cosines = m;
        break;
      }
      case 7:
        r->quaternion = Eigen::Vector4d(ReadF32(q), ReadF32(q + 4),
                                        ReadF32(q + 8), ReadF32(q + 12));
        break;
      case 8:
        r->timestamp_ms = ReadU32(q);
        break;
      case 9:
        r->frame_count = ReadU32(q);
        break;
      case 10:
        r->stylus = static_cast<int>(ReadU32(q));
        break;
      case 11:
        r->distortion = static_cast<int>(ReadU32(q));
        break;
      case 12:
        r->external_sync = static_cast<int>(ReadU32(q));
        break;
      default:
        return ItemError(item, off);
    }
    off += BinaryItemSize(item);
  }
  if (!PlausibleRecord(*r)) {
    return Status::InvalidInput("binary body: values out of range");
  }
  return Status::Ok();
}

// ------------------------------------------------------------------ parser --

PolhemusStreamParser::PolhemusStreamParser(PolhemusStreamOptions options)
    : options_(std::move(options)) {}

void PolhemusStreamParser::Reconfigure(PolhemusStreamOptions options) {
  options_ = std::move(options);
}

void PolhemusStreamParser::Append(const char* data, size_t size) {
  buffer_.append(data, size);
  stats_.bytes_in += static_cast<int64_t>(size);
}

void PolhemusStreamParser::Discard(size_t n) {
  n = std::min(n, buffer_.size());
  if (n == 0) return;
  buffer_.erase(0, n);
  stats_.bytes_discarded += static_cast<int64_t>(n);
  if (!in_garbage_) {
    in_garbage_ = true;
    ++stats_.resyncs;
  }
}

bool PolhemusStreamParser::Next(PolhemusFrame* frame) {
  const bool got = options_.format == PolhemusFormat::kAscii
                       ? NextAscii(frame)
                       : NextBinary(frame);
  if (got) {
    in_garbage_ = false;
    if (frame->kind == PolhemusFrame::Kind::kRecord) {
      ++stats_.records;
    } else {
      ++stats_.replies;
    }
  }
  return got;
}

bool PolhemusStreamParser::NextAscii(PolhemusFrame* frame) {
  const int lines = std::max(1, AsciiLineCount(options_.items));
  while (!buffer_.empty()) {
    const size_t first_lf = buffer_.find('\n');
    if (first_lf == std::string::npos) {
      if (static_cast<int>(buffer_.size()) > options_.max_pending_bytes) {
        Discard(buffer_.size() - 1);
      }
      return false;
    }
    // Candidate record starts on the first line: at 0, or after garbage.
    for (size_t start = 0; start <= first_lf; ++start) {
      if (!ValidHeader(options_, buffer_, start)) continue;
      size_t end = start;
      int found = 0;
      for (size_t i = start; i < buffer_.size() && found < lines; ++i) {
        if (buffer_[i] == '\n') {
          ++found;
          end = i + 1;
        }
      }
      if (found < lines) {
        // A multi-line record (direction cosines) still arriving.
        if (static_cast<int>(buffer_.size() - start) <=
            options_.max_pending_bytes)
          return false;
        continue;
      }
      PolhemusRecord record;
      if (DecodeAsciiRecord(options_, buffer_.substr(start, end - start),
                            &record)
              .ok()) {
        Discard(start);
        buffer_.erase(0, end - start);
        frame->kind = PolhemusFrame::Kind::kRecord;
        frame->record = std::move(record);
        return true;
      }
    }
    // Not a record: a reply line ("00v " ...), possibly after garbage.
    for (size_t start = 0; start + 5 <= first_lf + 1; ++start) {
      if (!ValidReplyHeader(buffer_, start)) continue;
      PolhemusReply reply;
      reply.station = (buffer_[start] - '0') * 10 + (buffer_[start + 1] - '0');
      reply.command = buffer_[start + 2];
      reply.error = buffer_[start + 3];
      size_t body_end = first_lf;
      if (body_end > start + 5 && buffer_[body_end - 1] == '\r') --body_end;
      reply.body = body_end > start + 5
                       ? buffer_.substr(start + 5, body_end - (start + 5))
                       : std::string();
      Discard(start);
      buffer_.erase(0, first_lf + 1 - start);
      frame->kind = PolhemusFrame::Kind::kReply;
      frame->reply = std::move(reply);
      return true;
    }
    Discard(first_lf + 1);
  }
  return false;
}

namespace {

bool IsPreamble(PolhemusDialect, const std::string& s, size_t i) {
  if (i + 1 >= s.size()) return false;
  const char a = s[i], b = s[i + 1];
  return (a == 'P' && b == 'A') || (a == 'L' && b == 'Y') ||
         (a == 'L' && b == 'U');
}

struct BinaryHeader {
  int station;
  uint8_t command;
  uint8_t error;
  uint8_t reserved;
  int size;
};

BinaryHeader ReadHeader(const std::string& s, size_t i) {
  BinaryHeader h;
  h.station = static_cast<uint8_t>(s[i + 2]);
  h.command = static_cast<uint8_t>(s[i + 3]);
  h.error = static_cast<uint8_t>(s[i + 4]);
  h.reserved = static_cast<uint8_t>(s[i + 5]);
  h.size = static_cast<int16_t>(static_cast<uint16_t>(
      static_cast<uint8_t>(s[i + 6]) | (static_cast<uint8_t>(s[i + 7]) << 8)));
  return h;
}

}  // namespace

bool PolhemusStreamParser::NextBinary(PolhemusFrame* frame) {
  const int expected = BinaryBodySize(options_.items);
  // A complete, valid P&O frame at offset i.
  auto record_at = [&](size_t i, PolhemusRecord* record) {
    if (!IsPreamble(options_.dialect, buffer_, i) || i + 8 > buffer_.size())
      return false;
    const BinaryHeader h = ReadHeader(buffer_, i);
    if (h.station < 1 || h.station > options_.max_station ||
        h.size != expected || IsReplyCommand(h.command) || h.reserved != 0)
      return false;
    if (i + 8 + static_cast<size_t>(h.size) > buffer_.size()) return false;
    *record = PolhemusRecord();
    if (!DecodeBinaryBody(options_.items, buffer_.substr(i + 8, h.size), record)
             .ok())
      return false;
    record->station = h.station;
    record->command = static_cast<char>(h.command);
    record->error = h.error == 0 ? ' ' : static_cast<char>(h.error);
    record->preamble = buffer_.substr(i, 2);
    return true;
  };
  while (!buffer_.empty()) {
    size_t i = 0;
    while (i < buffer_.size() && !IsPreamble(options_.dialect, buffer_, i)) ++i;
    if (i >= buffer_.size()) {
      // Keep a trailing 'P'/'L' that may start the next preamble.
      const char last = buffer_.back();
      Discard(buffer_.size() - ((last == 'P' || last == 'L') ? 1 : 0));
      return false;
    }
    Discard(i);
    if (buffer_.size() < 8) return false;
    const BinaryHeader h = ReadHeader(buffer_, 0);
    const bool header_ok = h.station >= 0 &&
                           h.station <= options_.max_station && h.size >= 0 &&
                           h.size <= 1000 && h.reserved == 0;
    if (!header_ok) {
      Discard(1);
      continue;
    }
    const bool is_reply =
        h.station == 0 || IsReplyCommand(h.command) || h.size != expected;
    if (is_reply &&
        !(IsReplyCommand(h.command) || h.command == 'P' || h.command == 'C')) {
      Discard(1);
      continue;
    }
    if (8 + static_cast<size_t>(h.size) > buffer_.size()) {
      // Incomplete. If a whole valid record already follows, this header was
      // garbage or a truncated record: skip to it instead of waiting.
      PolhemusRecord probe;
      for (size_t j = 1; j + 8 <= buffer_.size(); ++j) {
        if (record_at(j, &probe)) {
          Discard(j);
          break;
        }
      }
      if (buffer_.size() >= 8 && IsPreamble(options_.dialect, buffer_, 0) &&
          8 + static_cast<size_t>(ReadHeader(buffer_, 0).size) >
              buffer_.size()) {
        if (static_cast<int>(buffer_.size()) > options_.max_pending_bytes) {
          Discard(1);
          continue;
        }
        return false;
      }
      continue;
    }
    if (!is_reply) {
      PolhemusRecord record;
      if (record_at(0, &record)) {
        buffer_.erase(0, 8 + h.size);
        frame->kind = PolhemusFrame::Kind::kRecord;
        frame->record = std::move(record);
        return true;
      }
      Discard(1);
      continue;
    }
    frame->kind = PolhemusFrame::Kind::kReply;
    frame->reply = PolhemusReply();
    frame->reply.station = h.station;
    frame->reply.command = static_cast<char>(h.command);
    frame->reply.error = h.error == 0 ? ' ' : static_cast<char>(h.error);
    frame->reply.body = buffer_.substr(8, h.size);
    buffer_.erase(0, 8 + h.size);
    return true;
  }
  return false;
}

}  // namespace plantkit
