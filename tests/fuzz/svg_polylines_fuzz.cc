// libFuzzer target: the SVG polyline reader (data_formats) over arbitrary
// bytes, in user units and in metres: a Status, never a crash or hang, and
// what it accepts is bounded.
#include <cstddef>
#include <cstdint>
#include <string>

#include "plantkit/data_formats/svg_polylines.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (bool metres : {false, true}) {
    plantkit::SvgReadOptions options;
    options.units = metres ? plantkit::SvgReadOptions::Units::kMetres
                           : plantkit::SvgReadOptions::Units::kUserUnits;
    options.allow_empty = metres;
    options.max_points = 100000;  // keeps each run fast
    plantkit::SvgDrawing drawing;
    const plantkit::Status s =
        plantkit::ParseSvgPolylines(text, "fuzz.svg", options, &drawing);
    if (!s.ok()) {
      if (s.code() != plantkit::StatusCode::kInvalidInput) __builtin_trap();
      continue;
    }
    long long points = 0;
    for (const plantkit::SvgPolyline& p : drawing.polylines) {
      if (p.points.size() < 2) __builtin_trap();
      points += static_cast<long long>(p.points.size());
      if (p.width < 0) __builtin_trap();
    }
    if (points > options.max_points) __builtin_trap();
  }
  return 0;
}
