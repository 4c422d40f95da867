#ifndef PLANTKIT_DATA_FORMATS_DIGITIZER_TEXT_H_
#define PLANTKIT_DATA_FORMATS_DIGITIZER_TEXT_H_

/// \file
/// The digitizer text export of the measurement regulation
/// (docs/digitizer_format.md is the same specification with an example).
///
/// One point per node, branch by branch, each branch from its base to its tip:
///   * the first point of the file is the base of the trunk;
///   * two (near-)identical consecutive points mark the end of a branch (the
///     operator presses the tip twice);
///   * the first point after an end of branch is the insertion point of the
///   next
///     branch on an already digitized axis; it is not a node of the new branch;
///   * the following points are the nodes of that branch, base to tip.
/// The topology is recovered by the measurement regulation
/// (plantkit/reconstruct/measurement_regulation.h); this file only reads and
/// writes the points.
///
/// Lexical rules (version 1):
///   * a point line holds 3 numbers `x y z`, or 6 numbers
///     `x y z azimuth elevation roll` (angles in degrees, the stylus
///     orientation as the Polhemus reports it), separated by spaces or TABs.
///     Numbers are decimal with '.' (e.g. `-12.5`, `3e-2`); nan and inf are
///     rejected;
///   * `#` starts a comment that runs to the end of the line (also after the
///     numbers of a point line);
///   * `# units: U` (case-insensitive, spaces optional around ':'), with U one
///   of
///     `mm`, `cm`, `m`, `in`, declares the unit of x y z. It must come before
///     the first point and may appear once (repeating the same unit is
///     allowed).
///     **Without it, the unit is metres.**
///   * `# undo` alone on a line (case-insensitive) cancels the latest point
///   still
///     in effect, so an append-only journal can record an operator's undo;
///   * blank lines and lines with only a comment are ignored; lines may end in
///     LF or CRLF; a UTF-8 byte-order mark at the start is skipped.
///   * the z axis points up (plantkit's convention): a writer converting raw
///     Polhemus records (z down) must flip z before writing.
///
/// Lines written by plantkit (WriteDigitizerText, FormatDigitizerLine): the
/// header is exactly DigitizerTextHeader() ("# plantkit digitizer text v1\n"
/// "# units: m\n"), then one line per point: x y z in metres with 6 decimals
/// (1 µm), and when the point has angles, azimuth elevation roll in degrees
/// with 3 decimals, separated by single spaces, ending in "\n". Example:
///   0.012000 -0.003500 0.450000 12.500 -3.250 0.000
/// A digitizing session appends one such line per accepted press, in press
/// order.
///
/// Leaf records (files without them read exactly as before): a line whose
/// first word is a keyword (case-insensitive) instead of a number:
///   leaf x y z [azimuth elevation roll]   the leaf's base (petiole insertion
///                                         or blade base), with the stylus
///                                         orientation when it has 6 numbers
///   leaf_tip x y z                        the blade tip (end of the midrib)
///   leaf_width x y z                      a point of the blade margin at its
///                                         widest
/// in this order; leaf_tip and leaf_width are optional. A leaf belongs to the
/// node pressed last before it (the regulation decides which press was a
/// node). `# undo` cancels the latest record still in effect, leaf records
/// included (leaf_width, then leaf_tip, then the leaf). Errors name the line:
/// a leaf before any point, leaf_tip or leaf_width without a leaf before it,
/// a second tip or width, a tip after the width, 3 numbers expected.
/// Writers put the leaf lines after the point they follow, same number format.

#include <Eigen/Core>
#include <ostream>
#include <string>
#include <vector>

#include "plantkit/data_formats/status.h"

namespace plantkit {

/// Length units a digitizer file may declare.
enum class LengthUnit { kMillimetre, kCentimetre, kMetre, kInch };

/// "mm", "cm", "m", "in".
const char* ToString(LengthUnit unit);
/// Inverse of ToString (case-insensitive); false for an unknown name.
bool FromString(const std::string& name, LengthUnit* unit);
/// [m] length of one unit (0.001 for mm, 0.0254 for in).
double MetresPerUnit(LengthUnit unit);

/// One digitized point (one press of the stylus).
struct DigitizerPoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< [m] Z up
  /// 1-based line in the source text; 0 for a point not read from text.
  int line = 0;
  bool has_angles = false;
  /// [deg] azimuth, elevation, roll of the stylus; meaningful when has_angles.
  Eigen::Vector3d angles_deg = Eigen::Vector3d::Zero();
};

/// One leaf record (the `leaf`, `leaf_tip`, `leaf_width` lines), in metres.
struct DigitizerLeaf {
  Eigen::Vector3d base = Eigen::Vector3d::Zero();  ///< [m] Z up
  bool has_angles = false;
  Eigen::Vector3d angles_deg = Eigen::Vector3d::Zero();  ///< [deg] az el roll
  bool has_tip = false;
  Eigen::Vector3d tip = Eigen::Vector3d::Zero();  ///< [m]
  bool has_width_point = false;
  Eigen::Vector3d width_point = Eigen::Vector3d::Zero();  ///< [m]
  int line = 0;        ///< line of the `leaf` record (0: not from text)
  int tip_line = 0;    ///< line of `leaf_tip`
  int width_line = 0;  ///< line of `leaf_width`
  /// Number of points before it in the file (>= 1): the leaf comes after
  /// points[after_points - 1].
  int after_points = 0;
};

/// The points of a digitizer text file, in file order, converted to metres.
struct DigitizerRecording {
  std::string source_name;  ///< file name used in messages
  /// Unit declared by the file (kMetre when none was declared).
  LengthUnit declared_unit = LengthUnit::kMetre;
  bool unit_declared = false;
  std::vector<DigitizerPoint> points;
  int undone_points = 0;  ///< points cancelled by `# undo` lines
  /// Leaf records in file order (after_points non-decreasing).
  std::vector<DigitizerLeaf> leaves;
};

/// Parses digitizer text. source_name is used in the messages
/// ("plant.txt:17: expected 3 or 6 numbers, got 2"). On error *recording is
/// left in an unspecified state and the status is kInvalidInput.
Status ParseDigitizerText(const std::string& text,
                          const std::string& source_name,
                          DigitizerRecording* recording);

/// Reads and parses a file; messages name the path as given.
Status ReadDigitizerText(const std::string& path,
                         DigitizerRecording* recording);

/// The header plantkit writes: "# plantkit digitizer text v1\n# units: m\n".
std::string DigitizerTextHeader();

/// One point line as plantkit writes it (metres, see the file comment),
/// including the final "\n".
std::string FormatDigitizerLine(const DigitizerPoint& point);

/// The lines of one leaf record (`leaf ...`, then `leaf_tip`, `leaf_width`
/// when present), each ending in "\n".
std::string FormatDigitizerLeafLines(const DigitizerLeaf& leaf);

/// Writes the header and one line per point (positions in metres), each
/// leaf record after the point it follows.
Status WriteDigitizerText(std::ostream& out,
                          const DigitizerRecording& recording);
/// Same, to a file, all or nothing (WriteFileAtomically).
Status WriteDigitizerText(const std::string& path,
                          const DigitizerRecording& recording);

}  // namespace plantkit

#endif  // PLANTKIT_DATA_FORMATS_DIGITIZER_TEXT_H_
