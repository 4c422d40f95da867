// Feeds arbitrary bytes, in arbitrary pieces, to the Polhemus stream parser
// in every dialect/format; decoded records must be plausible.
#include <cstddef>
#include <cstdint>
#include <string>

#include "plantkit/acquisition/polhemus_codec.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 2) return 0;
  using namespace plantkit;
  const uint8_t mode = data[0];
  const size_t chunk = 1 + data[1] % 64;
  PolhemusStreamOptions o;
  o.format = (mode & 1) ? PolhemusFormat::kBinary : PolhemusFormat::kAscii;
  o.dialect = (mode & 2) && o.format == PolhemusFormat::kAscii
                  ? PolhemusDialect::kFastrak
                  : PolhemusDialect::kLiberty;
  switch ((mode >> 2) % 4) {
    case 0:
      o.items = {2, 4, 1};
      break;
    case 1:
      o.items = {2, 7, 10, 1};
      break;
    case 2:
      o.items = o.dialect == PolhemusDialect::kFastrak
                    ? std::vector<int>{2, 11, 16, 1}
                    : std::vector<int>{3, 5, 6, 8, 9, 11, 12, 0, 1};
      break;
    default:
      o.items = {2, 7, 8, 10, 0, 1};
      break;
  }
  std::string error;
  if (!o.IsValid(&error)) return 0;
  PolhemusStreamParser parser(o);
  PolhemusFrame f;
  const char* bytes = reinterpret_cast<const char*>(data + 2);
  const size_t n = size - 2;
  for (size_t i = 0; i < n; i += chunk) {
    parser.Append(bytes + i, std::min(chunk, n - i));
    while (parser.Next(&f)) {
      if (f.kind == PolhemusFrame::Kind::kRecord && f.record.position &&
          !f.record.position->allFinite())
        __builtin_trap();
    }
  }
  if (parser.pending() > static_cast<size_t>(o.max_pending_bytes) + 1100)
    __builtin_trap();
  return 0;
}
