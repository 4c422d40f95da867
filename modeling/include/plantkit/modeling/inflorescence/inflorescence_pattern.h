#ifndef PLANTKIT_MODELING_INFLORESCENCE_INFLORESCENCE_PATTERN_H_
#define PLANTKIT_MODELING_INFLORESCENCE_INFLORESCENCE_PATTERN_H_

// One recursive pattern grammar for inflorescences (Ijiri et al. 2005,
// sections 4.2 and 5.2; Bell 1991). A pattern is a chain of levels: level 0
// is the main axis, and every lateral of level i carries level i + 1 (a
// compound pattern); the laterals of the last level are flowers.
//
//  - Monopodial (racemose, indeterminate) level: laterals repeated along an
//    axis (raceme, spike, catkin, corymb), all from its tip (umbel), or filled
//    by area on a receptacle at its tip (head) or on the thick axis itself
//    (spadix), with the floral-diagram filling (organ_filling.h).
//  - Sympodial (cymose, determinate) level: a unit ending in a terminal flower
//    with k laterals below it, each a new unit, to a depth: k = 2 dichasium,
//    k > 2 pleiochasium, k = 1 a monochasium whose side rule (same or
//    alternate) and plane rule (planar or not) give drepanium (same, planar),
//    rhipidium (alternate, planar), bostryx (same, not planar) and cincinnus
//    (alternate, not planar).
//
// Every named type is a preset of this grammar (InflorescencePreset).
// Lengths in metres, angles in degrees (_deg), Z up.

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

namespace plantkit {
namespace inflorescence {

/// A parameter given at the bottom and the top of an axis, linearly
/// interpolated at t = i / (n - 1) from the bottom (Ijiri et al. fig. 7c).
struct Range {
  double bottom = 0.0;
  double top = 0.0;
  double At(double t) const { return bottom + (top - bottom) * t; }
};

enum class Branching { kMonopodial, kSympodial };
const char* ToString(Branching b);  ///< "monopodial", "sympodial"
bool FromString(const std::string& name, Branching* b);

/// Where the laterals of a monopodial level stand.
enum class Arrangement {
  kAxis,    ///< along the axis (raceme, spike, corymb, panicle)
  kUmbel,   ///< all from the axis tip
  kHead,    ///< sessile on a receptacle at the tip, filled by area
  kSpadix,  ///< sessile on the thick axis, filled by area
};
const char* ToString(Arrangement a);  ///< "axis", "umbel", "head", "spadix"
bool FromString(const std::string& name, Arrangement* a);

enum class SideRule { kSame, kAlternate };
const char* ToString(SideRule s);  ///< "same", "alternate"
bool FromString(const std::string& name, SideRule* s);

/// The golden angle 360 (2 - phi) deg, the limit of the Fibonacci angles.
constexpr double kGoldenAngleDeg = 137.50776405003785;
/// The divergence F_n / F_{n+2} x 360 deg (F_1 = F_2 = 1): n = 1 gives 180,
/// 2 gives 120, 3 gives 144, 4 gives 135, 5 gives 138.46, ... (Ijiri et al.
/// section 4.2). n in [1, 60]; throws std::invalid_argument otherwise.
double FibonacciDivergenceDeg(int n);

/// One level of the grammar.
struct PatternLevel {
  Branching branching = Branching::kMonopodial;
  // Monopodial levels.
  Arrangement arrangement = Arrangement::kAxis;
  int laterals = 12;  ///< laterals (flowers or sub-patterns); head/spadix: the
                      ///< most, 0 = as many as fit
  int per_node =
      1;  ///< laterals per node (2 = opposite pairs, decussate), in [1, 12]
  bool terminal_flower = false;  ///< a flower at the axis tip
  double axis_length = 0.1;      ///< [m] level 0: main axis (without stroke);
                                 ///< nested: x parent lateral length
  Range branch_angle_deg{
      60.0, 35.0};  ///< [deg] between a lateral and the axis (down angle)
  Range branch_length{
      0.02, 0.01};  ///< [m] pedicel or lateral-axis length (0 = sessile)
  Range flower_size{1.0, 1.0};  ///< flower scale
  double divergence_deg =
      kGoldenAngleDeg;  ///< [deg] rotation between successive nodes
  /// Corymb: pedicel lengths solved so every flower ends at the height of the
  /// highest one (flat top).
  bool level_tops = false;
  double start =
      0.15;  ///< fraction of the axis below the first lateral, in [0, 1)
  double head_radius =
      0.01;  ///< [m] head: receptacle radius; spadix: axis radius
  double head_height = 0.002;  ///< [m] head: dome height; spadix: flowered
                               ///< length fraction x axis
  double floret_radius =
      0.001;  ///< [m] head/spadix: area rule radius per flower
  // Sympodial levels.
  int k = 2;      ///< laterals per unit
  int depth = 3;  ///< unit generations below the first, in [0, 20]
  SideRule side = SideRule::kAlternate;
  bool planar = true;
  double unit_length = 0.02;  ///< [m] first unit's length
  double child_ratio = 0.75;  ///< unit length ratio child / parent, in (0, 2]
  double lateral_angle_deg =
      40;                   ///< [deg] between a lateral unit and its parent
  double size_ratio = 0.9;  ///< flower size ratio child / parent, in (0, 2]
  double pedicel_length = 0.005;  ///< [m] terminal flower's pedicel
};

/// A whole pattern with its global parameters.
struct InflorescencePattern {
  std::string name = "raceme";
  std::vector<PatternLevel> levels{PatternLevel()};
  /// Optional 2D stroke (x, y) [m] of the main axis, lifted to 3D by the
  /// constant-curvature rule (stroke_lift.h); replaces levels[0].axis_length.
  std::vector<Eigen::Vector2d> axis_stroke;
  double stem_radius = 0.0015;     ///< [m] main axis radius at the base
  double pedicel_radius = 0.0004;  ///< [m]
  /// Stem hardness: pedicels and lateral axes droop under their flower's
  /// weight by (flower size x length / 0.02 m) / hardness radians, capped at
  /// 90 deg; 0 = infinitely hard (no droop).
  double softness = 0.0;
  /// Phototropism: pedicels and flowers turn toward `light` by this fraction
  /// of the angle between them, in [0, 1].
  double phototropism = 0.0;
  Eigen::Vector3d light = Eigen::Vector3d::UnitZ();
  /// Continuous age for time series in [0, 1] (0 all buds, 1 all old), or
  /// NaN for the static rule: age falls linearly with the blooming order.
  double time = std::numeric_limits<double>::quiet_NaN();
  /// False with the field ("levels[1].depth") when a parameter is out of range.
  bool IsValid(std::string* error) const;
};

/// Names of every preset, lower case with hyphens ("raceme", "compound-umbel").
std::vector<std::string> InflorescencePresetNames();
/// One line per preset: what it is, for --list-presets.
std::string InflorescencePresetSummary(const std::string& name);
/// The preset named `name` (also "capitulum" for "head"); false if unknown.
bool InflorescencePreset(const std::string& name,
                         InflorescencePattern* pattern);

}  // namespace inflorescence
}  // namespace plantkit

#endif  // PLANTKIT_MODELING_INFLORESCENCE_INFLORESCENCE_PATTERN_H_
