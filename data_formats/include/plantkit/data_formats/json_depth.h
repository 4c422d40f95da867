#ifndef PLANTKIT_DATA_FORMATS_JSON_DEPTH_H_
#define PLANTKIT_DATA_FORMATS_JSON_DEPTH_H_

#include <cstddef>
#include <string>

#include "plantkit/data_formats/status.h"

namespace plantkit {

/// Deepest nesting of arrays and objects accepted in any JSON plantkit reads
/// (species files, PlantGraph JSON, fit results, the JSON of glTF / GLB).
/// plantkit's own files nest at most 5 levels; the JSON libraries recurse
/// once per level (dumps, tinygltf's extras conversion), so a deeper document
/// is refused before it reaches them instead of overflowing the stack.
constexpr int kMaxJsonDepth = 64;

/// One linear pass over `size` bytes of JSON text: InvalidInput naming
/// source_name and the line when arrays/objects nest deeper than max_depth
/// ("plant.json:3: JSON nested deeper than 64 levels"). Brackets inside
/// strings are skipped; syntax is left to the parser.
Status CheckJsonDepth(const char* text,
                      size_t size,
                      const std::string& source_name,
                      int max_depth = kMaxJsonDepth);
inline Status CheckJsonDepth(const std::string& text,
                             const std::string& source_name,
                             int max_depth = kMaxJsonDepth) {
  return CheckJsonDepth(text.data(), text.size(), source_name, max_depth);
}

/// A JSON library's exception text without its "[json.exception.xxx.NNN] "
/// prefix and cut to one line of at most 200 characters, for messages.
std::string JsonErrorText(const char* what);

}  // namespace plantkit

#endif  // PLANTKIT_DATA_FORMATS_JSON_DEPTH_H_
