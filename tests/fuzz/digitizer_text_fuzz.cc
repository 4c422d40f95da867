// libFuzzer target: the digitizer text reader and the measurement regulation
// run over arbitrary bytes must return a Status, never crash or hang.
#include <cstddef>
#include <cstdint>
#include <string>

#include "plantkit/data_formats/digitizer_text.h"
#include "plantkit/reconstruct/measurement_regulation.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  plantkit::DigitizerRecording recording;
  if (!plantkit::ParseDigitizerText(text, "fuzz.txt", &recording).ok())
    return 0;
  // Round-trip through the writer's line format too.
  for (const plantkit::DigitizerPoint& p : recording.points)
    (void)plantkit::FormatDigitizerLine(p);
  plantkit::MeasurementRegulationOptions options;
  plantkit::MeasurementRegulation regulation(options);
  for (const plantkit::DigitizerPoint& p : recording.points) {
    if (!regulation.AddPoint(p.position, p.line, nullptr).ok()) break;
  }
  std::string error;
  if (!regulation.graph().IsValid(&error)) __builtin_trap();
  // Undo a few presses: replay must always succeed.
  for (int i = 0; i < 3 && regulation.num_presses() > 0; ++i) {
    if (!regulation.Undo().ok()) __builtin_trap();
  }
  return 0;
}
