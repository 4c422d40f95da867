// One PLY reader shared by the mesh, skeleton and point-cloud readers: the
// header grammar, the scalar type table and the ascii / binary body decoding.
// Internal to data_formats (not a public header).
#ifndef PLANTKIT_DATA_FORMATS_SRC_PLY_READER_INTERNAL_H_
#define PLANTKIT_DATA_FORMATS_SRC_PLY_READER_INTERNAL_H_

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "plantkit/data_formats/status.h"

namespace plantkit {
namespace internal {

enum class PlyScalarType {
  kInt8,
  kUint8,
  kInt16,
  kUint16,
  kInt32,
  kUint32,
  kFloat32,
  kFloat64
};

/// char/int8 ... double/float64; false for an unknown name.
bool PlyScalarTypeFromName(std::string_view name, PlyScalarType* type);
/// [bytes] size of one binary value.
int PlySizeOf(PlyScalarType type);
bool PlyIsIntegral(PlyScalarType type);
/// Decodes one binary value of `type` at `bytes` (PlySizeOf(type) bytes, in
/// file order), independent of the host's byte order.
double DecodePlyBinaryValue(const unsigned char* bytes,
                            PlyScalarType type,
                            bool big_endian);

enum class PlyFormat { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

struct PlyProperty {
  std::string name;
  PlyScalarType type = PlyScalarType::kFloat32;
  bool is_list = false;
  PlyScalarType count_type = PlyScalarType::kUint8;
};

struct PlyElement {
  std::string name;
  std::int64_t count = 0;
  std::vector<PlyProperty> properties;
  int header_line = 0;  // line of "element NAME COUNT"
  /// Index of the property called `name`, -1 if none.
  int Find(std::string_view name) const;
};

struct PlyHeader {
  PlyFormat format = PlyFormat::kAscii;
  bool has_format = false;
  std::vector<std::string> comments;
  std::vector<PlyElement> elements;
  size_t body_offset = 0;  // first byte after "end_header\n"
  int body_line = 0;       // line number of the first body line
};

/// Parses the header at the start of `bytes`; messages name "source:LINE".
/// `complete` (optional) is false when the bytes end before end_header.
Status ParsePlyHeader(std::string_view bytes,
                      const std::string& source,
                      PlyHeader* header,
                      bool* complete = nullptr);

/// One decoded element: per property a column of values (a list property's
/// column holds its lengths), list values flattened with offsets.
struct PlyElementData {
  std::vector<std::vector<double>> columns;  // [property][instance]
  /// [property][instance + 1] start of each list in list_values (lists only).
  std::vector<std::vector<std::int64_t>> list_offsets;
  std::vector<std::vector<double>> list_values;  // [property][...]
};

/// Decodes the body element by element, in file order.
class PlyBodyDecoder {
 public:
  PlyBodyDecoder(std::string_view bytes,
                 const PlyHeader& header,
                 const std::string& source);

  /// Decodes the next element (header.elements[i], in order); `data` may be
  /// null to skip it. Ascii holds one instance per line.
  Status Decode(const PlyElement& element, PlyElementData* data);

 private:
  Status DecodeAsciiInstance(const PlyElement& element, PlyElementData* data);
  Status DecodeBinaryInstance(const PlyElement& element, PlyElementData* data);
  Status ReadBinary(PlyScalarType type,
                    const PlyElement& element,
                    const PlyProperty& property,
                    double* value);

  std::string_view body_;
  PlyFormat format_;
  const std::string& source_;
  size_t pos_ = 0;
  int line_;  // line of the last ascii line read
  std::vector<std::string_view> tokens_;
};

}  // namespace internal
}  // namespace plantkit

#endif  // PLANTKIT_DATA_FORMATS_SRC_PLY_READER_INTERNAL_H_
