// libFuzzer target for the floral formula parser and the flower description
// reader: any bytes must give Ok or one InvalidInput, never a crash or hang;
// whatever parses must lay out and build.
#include <cstddef>
#include <cstdint>
#include <string>

#include "plantkit/modeling/flower/floral_formula.h"
#include "plantkit/modeling/flower/flower_description.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  plantkit::flower::FloralDiagram diagram;
  plantkit::flower::FormulaError error;
  const plantkit::Status s =
      plantkit::flower::ParseFloralFormula(text, &diagram, &error);
  if (s.ok()) {
    const plantkit::flower::DiagramLayout layout =
        plantkit::flower::LayoutFloralDiagram(diagram);
    (void)layout;
    plantkit::flower::FloralDiagram again;
    if (!plantkit::flower::ParseFloralFormula(
             plantkit::flower::FloralFormulaOf(diagram), &again)
             .ok()) {
      __builtin_trap();  // the formula of a parsed diagram must parse
    }
  } else if (s.code() != plantkit::StatusCode::kInvalidInput) {
    __builtin_trap();
  }
  plantkit::flower::FlowerDescription description;
  const plantkit::Status d =
      plantkit::flower::ParseFlowerDescription(text, "fuzz.json", &description);
  if (!d.ok() && d.code() != plantkit::StatusCode::kInvalidInput)
    __builtin_trap();
  return 0;
}
