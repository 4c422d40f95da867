#ifndef PLANTKIT_ACQUISITION_POLHEMUS_CODEC_H_
#define PLANTKIT_ACQUISITION_POLHEMUS_CODEC_H_

// Polhemus PATRIOT / LIBERTY / FASTRAK wire protocol: command strings and
// position-and-orientation (P&O) records, ASCII and binary, plus a stream
// parser that reassembles records split across reads and resynchronizes after
// garbage. Layouts follow the LIBERTY manual (URM03PH156 Rev H, Tables 2-1,
// 2-2, 2-19, 2-46), which PATRIOT shares; see docs/acquisition.md.

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "plantkit/data_formats/status.h"

namespace plantkit {

/// The command/record family a stream speaks.
enum class PolhemusDialect {
  kLiberty,  ///< LIBERTY and PATRIOT: 2-digit station, 'LY'/'PA' binary
  kFastrak,  ///< FASTRAK: '0' + station char + error char, 7-char fields
};
const char* ToString(PolhemusDialect dialect);
bool FromString(const std::string& text, PolhemusDialect* dialect);

enum class PolhemusFormat { kAscii, kBinary };
const char* ToString(PolhemusFormat format);
bool FromString(const std::string& text, PolhemusFormat* format);

/// Length unit of the device output (U0/U1).
enum class PolhemusUnits { kInches, kCentimetres };
const char* ToString(PolhemusUnits units);
bool FromString(const std::string& text, PolhemusUnits* units);
/// [m] per device unit: 0.0254 for inches, 0.01 for centimetres.
double MetresPerUnit(PolhemusUnits units);

/// Stylus button function (L command): marker mode sets item 10 while pressed;
/// point mode emits one record per active station on each press.
enum class StylusMode { kMarker = 0, kPoint = 1 };
const char* ToString(StylusMode mode);
bool FromString(const std::string& text, StylusMode* mode);

/// LIBERTY/PATRIOT output data items of the O command (Table 2-19).
namespace polhemus_item {
constexpr int kSpace = 0;
constexpr int kCrLf = 1;
constexpr int kPosition = 2;
constexpr int kPositionExtended = 3;
constexpr int kEuler = 4;
constexpr int kEulerExtended = 5;
constexpr int kDirectionCosines = 6;
constexpr int kQuaternion = 7;
constexpr int kTimestamp = 8;
constexpr int kFrameCount = 9;
constexpr int kStylus = 10;
constexpr int kDistortion = 11;
constexpr int kExternalSync = 12;
// FASTRAK numbering differs for these (manual Rev G p.57).
constexpr int kFastrakQuaternion = 11;
constexpr int kFastrakStylus = 16;
}  // namespace polhemus_item

/// True if `item` is an output item this codec can encode and decode in the
/// dialect.
bool IsSupportedItem(PolhemusDialect dialect, int item);
/// Bytes of one item in a binary LIBERTY/PATRIOT body, 0 if unsupported.
int BinaryItemSize(int item);
/// Bytes of a binary P&O body for an O list (the size field of its header).
int BinaryBodySize(const std::vector<int>& items);

/// One position-and-orientation record, values in device units (in or cm) and
/// the source frame (+X forward, +Y right, +Z down).
struct PolhemusRecord {
  int station = 0;  ///< 1-based
  /// ASCII status character (' ' = ok, 'a'..'g' source fail, 'u' out of the
  /// mapped area, ...). Binary records map error byte 0 to ' ' and keep other
  /// codes as their byte value.
  char error = ' ';
  /// Binary only: the initiating command byte ('C' continuous, 'P' single).
  char command = 0;
  /// Binary only: the frame tag, e.g. "PA" or "LY"; empty for ASCII.
  std::string preamble;
  std::optional<Eigen::Vector3d> position;    ///< [in|cm] items 2/3
  std::optional<Eigen::Vector3d> euler_deg;   ///< [deg] az, el, roll; 4/5
  std::optional<Eigen::Vector4d> quaternion;  ///< w, x, y, z; item 7
  std::optional<Eigen::Matrix3d> direction_cosines;  ///< rows; item 6
  std::optional<uint32_t> timestamp_ms;              ///< item 8
  std::optional<uint32_t> frame_count;               ///< item 9
  std::optional<int> stylus;         ///< item 10 (FASTRAK 16): 0/1
  std::optional<int> distortion;     ///< item 11
  std::optional<int> external_sync;  ///< item 12
};

/// A reply to a command (query replies, WhoAmI text, error messages) rather
/// than a P&O record.
struct PolhemusReply {
  int station = 0;
  /// Command letter: the ASCII header byte 2 (lower case for control commands,
  /// e.g. 'v' for ^V) or the binary command byte.
  char command = 0;
  char error = ' ';
  std::string body;  ///< ASCII text after the 5-byte header, or binary body
};

/// What the stream parser yields.
struct PolhemusFrame {
  enum class Kind { kRecord, kReply };
  Kind kind = Kind::kRecord;
  PolhemusRecord record;
  PolhemusReply reply;
};

// ---------------------------------------------------------------- commands --

/// Command strings, exactly the bytes to send (the CR included where the
/// device needs it; `P` has none).
namespace polhemus_command {
std::string Handshake();                    ///< "\r"
std::string SingleRecord();                 ///< "P" (no CR; stops continuous)
std::string Continuous();                   ///< "C\r"
std::string Format(PolhemusFormat format);  ///< "F0\r" / "F1\r"
std::string Units(PolhemusUnits units);     ///< "U0\r" / "U1\r"
/// "O*,2,7,10,1\r"; station 0 means all ('*').
std::string OutputList(int station, const std::vector<int>& items);
/// "H*,1,0,0\r": hemisphere zenith vector.
std::string Hemisphere(int station, const Eigen::Vector3d& zenith);
/// "L1,1\r": stylus function of a station.
std::string StylusFunction(int station, StylusMode mode);
std::string WhoAmI();          ///< "\x16\r" (^V)
std::string ActiveStations();  ///< "\x15" "0\r" (^U0)
std::string ResetCounters();   ///< "Q0\r"
std::string Reinitialize();    ///< "\x19\r" (^Y)
}  // namespace polhemus_command

// ----------------------------------------------------------------- records --

/// Layout of the records the device is configured to send.
struct PolhemusStreamOptions {
  PolhemusDialect dialect = PolhemusDialect::kLiberty;
  PolhemusFormat format = PolhemusFormat::kAscii;
  /// The O list, in order. Factory default {2, 4, 1}.
  std::vector<int> items = {2, 4, 1};
  int max_station = 16;  ///< stations above are treated as garbage
  /// Bytes kept while waiting for the end of a record before the oldest byte is
  /// discarded as garbage.
  int max_pending_bytes = 4096;

  bool IsValid(std::string* error) const;
};

/// Encodes a record as the device would send it (used by the simulator; tests
/// build their expected bytes independently from the manual's tables).
/// Missing values encode as zeros. ASCII floats are "%8.3f " (LIBERTY) or
/// "%7.2f" (FASTRAK).
std::string EncodeRecord(const PolhemusStreamOptions& options,
                         const PolhemusRecord& record);
/// Encodes a binary LIBERTY/PATRIOT frame: 8-byte header then `body`.
std::string EncodeBinaryFrame(const std::string& preamble,
                              int station,
                              char command,
                              uint8_t error,
                              const std::string& body);

/// Decodes exactly one complete ASCII record (including its CR LF, if the O
/// list has item 1). Returns InvalidInput naming the byte offset on mismatch.
Status DecodeAsciiRecord(const PolhemusStreamOptions& options,
                         const std::string& bytes,
                         PolhemusRecord* record);
/// Decodes a binary P&O body (after the 8-byte header) for the O list.
Status DecodeBinaryBody(const std::vector<int>& items,
                        const std::string& body,
                        PolhemusRecord* record);

/// Counters of a PolhemusStreamParser.
struct PolhemusStreamStats {
  int64_t bytes_in = 0;
  int64_t bytes_discarded = 0;  ///< garbage and broken records skipped
  int64_t records = 0;
  int64_t replies = 0;
  int64_t resyncs = 0;  ///< times garbage was skipped before a frame
};

/// Reassembles frames from a byte stream fed in arbitrary pieces. Garbage,
/// truncated and corrupt records are skipped (counted in stats()) and parsing
/// resumes at the next valid frame.
class PolhemusStreamParser {
 public:
  explicit PolhemusStreamParser(PolhemusStreamOptions options);

  /// Changes the expected layout (after an O or F command); pending bytes are
  /// kept.
  void Reconfigure(PolhemusStreamOptions options);
  const PolhemusStreamOptions& options() const { return options_; }

  void Append(const char* data, size_t size);
  void Append(const std::string& data) { Append(data.data(), data.size()); }
  /// Pops the next complete frame; false when more bytes are needed.
  bool Next(PolhemusFrame* frame);
  /// Bytes buffered but not yet part of a frame.
  size_t pending() const { return buffer_.size(); }
  const PolhemusStreamStats& stats() const { return stats_; }

 private:
  bool NextAscii(PolhemusFrame* frame);
  bool NextBinary(PolhemusFrame* frame);
  void Discard(size_t n);

  PolhemusStreamOptions options_;
  std::string buffer_;
  PolhemusStreamStats stats_;
  bool in_garbage_ = false;
};

}  // namespace plantkit

#endif  // PLANTKIT_ACQUISITION_POLHEMUS_CODEC_H_
