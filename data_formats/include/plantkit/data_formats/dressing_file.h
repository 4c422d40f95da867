#ifndef PLANTKIT_DATA_FORMATS_DRESSING_FILE_H_
#define PLANTKIT_DATA_FORMATS_DRESSING_FILE_H_

/// \file
/// AMAPmod / OpenAlea dressing files (`.drf`), read for their units only.
///
/// Grammar (AMAPmod manual "Dressing Files", openalea/mtg
/// plantframe/dresser.py): one `Key = value` per line, '#' starts a comment
/// that runs to the end of the line, blank lines are ignored, keys are
/// case-sensitive words, several keys take more words (`Class U = entrenoeud`,
/// `MinLength E = 1`). Only these keys are interpreted here:
///   * `LengthUnit = f`   every length value of the MTG (XX YY ZZ, Length) is
///                        divided by f before use (default 1);
///   * `DiameterUnit = f` every diameter value is divided by f (default 1).
/// The factors are relative: a dressing file never says whether the MTG is
/// in mm or cm, only that its diameters are in (LengthUnit / DiameterUnit)
/// of the length unit. agraf.drf and walnut.drf have `DiameterUnit = 10`:
/// diameters in tenths of the length unit (agraf: coordinates in mm, TopDia
/// in 0.1 mm). Every other key is kept as text and not interpreted.
/// A factor outside [1e-6, 1e6] (or not a number) is an error naming the
/// file and line; so is a line holding no '='.

#include <map>
#include <string>

#include "plantkit/data_formats/status.h"

namespace plantkit {

struct DressingFile {
  std::string source_name;  ///< file name used in messages
  /// LengthUnit and DiameterUnit as written, 0 when the key is absent.
  double length_unit = 0.0;
  double diameter_unit = 0.0;
  int length_unit_line = 0;    ///< 1-based line of LengthUnit, 0 if absent
  int diameter_unit_line = 0;  ///< 1-based line of DiameterUnit, 0 if absent
  /// Every key (the words before '='), last value wins, trimmed text.
  std::map<std::string, std::string> entries;

  /// Diameter unit as a fraction of the length unit: LengthUnit /
  /// DiameterUnit with absent keys taken as 1 (agraf.drf: 0.1).
  double DiameterPerLengthUnit() const;
};

/// Parses dressing-file text; errors are "agraf.drf:12: ..." (kInvalidInput).
Status ParseDressingFile(const std::string& text,
                         const std::string& source_name,
                         DressingFile* dressing);

/// Reads and parses a file (kNotFound when it does not exist).
Status ReadDressingFile(const std::string& path, DressingFile* dressing);

/// The dressing file OpenAlea would use with the MTG at `mtg_path`: the
/// sibling `<stem>.drf` (agraf.mtg -> agraf.drf), else AMAPmod's default
/// `dressing.drf` in the same folder; empty when neither exists.
std::string FindDressingFileFor(const std::string& mtg_path);

}  // namespace plantkit

#endif  // PLANTKIT_DATA_FORMATS_DRESSING_FILE_H_
