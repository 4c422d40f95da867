// libFuzzer target: the species file reader over arbitrary bytes must return
// a Status, never crash or throw; what it accepts must write and read back to
// the same JSON (read-write is a fixpoint).
#include <cstddef>
#include <cstdint>
#include <string>

#include "plantkit/data_formats/species.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  plantkit::Species species;
  if (!plantkit::ParseSpecies(text, "fuzz.json", &species).ok()) return 0;
  const std::string once = plantkit::SpeciesToJson(species);
  plantkit::Species back;
  if (!plantkit::ParseSpecies(once, "again.json", &back).ok()) __builtin_trap();
  if (plantkit::SpeciesToJson(back) != once) __builtin_trap();
  return 0;
}
