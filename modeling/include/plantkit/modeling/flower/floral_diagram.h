#ifndef PLANTKIT_MODELING_FLOWER_FLORAL_DIAGRAM_H_
#define PLANTKIT_MODELING_FLOWER_FLORAL_DIAGRAM_H_

// The floral diagram of Ijiri et al. 2005, section 4.1: the layout of a
// flower's organs on a disk seen from above. Four concentric regions hold, from
// the centre, the pistils (carpels), stamens, petals and sepals; bracts lie
// outside the sepals. Each region holds one or more whorls (lily tepals 3+3);
// a whorl has a count, a layout (uniform ring, free positions, or an
// indefinite count filled by area as in Prusinkiewicz et al. 2001), and fusion:
// connation (organs of one whorl fused, e.g. a corolla tube) and adnation
// (a whorl fused onto another, e.g. stamens borne on the petals).
//
// Diagram coordinates: radius in [0, 1] (0 the centre = receptacle apex, 1 the
// rim), azimuth in radians counter-clockwise from +X seen from above.

#include <array>
#include <limits>
#include <string>
#include <vector>

namespace plantkit {
namespace flower {

/// The organ kinds of a floral diagram, from the centre outwards.
enum class OrganKind {
  kPistil = 0,
  kStamen = 1,
  kPetal = 2,
  kSepal = 3,
  kBract = 4
};
const char* ToString(OrganKind kind);  ///< "pistil", "stamen", ...
bool FromString(const std::string& name, OrganKind* kind);

/// Actinomorphic (radial, `*`) or zygomorphic (bilateral, `↑`).
enum class Symmetry { kRadial, kBilateral };
const char* ToString(Symmetry symmetry);
bool FromString(const std::string& name, Symmetry* symmetry);

/// Where the ovary sits relative to the insertion of the perianth: above it
/// (hypogynous), half sunk in a cup (perigynous) or below it (epigynous).
enum class OvaryPosition { kSuperior, kHalfInferior, kInferior };
const char* ToString(
    OvaryPosition position);  ///< "superior", "half-inferior", "inferior"
bool FromString(const std::string& name, OvaryPosition* position);

/// How the organs of a whorl are placed in its region.
enum class WhorlLayout {
  kUniform,     ///< the seed's "layout" button: n organs evenly on a ring
  kFree,        ///< explicit positions (the user dragged the icons)
  kIndefinite,  ///< ∞: as many organs as fit, area-based filling
};
const char* ToString(WhorlLayout layout);  ///< "uniform", "free", "indefinite"
bool FromString(const std::string& name, WhorlLayout* layout);

/// A position of a free layout, inside the whorl's band.
struct FreePosition {
  double band_fraction = 0.5;  ///< 0 the inner edge of the band, 1 the outer
  double angle_deg = 0.0;      ///< [deg] azimuth
};

/// One whorl of organs of one kind.
struct Whorl {
  OrganKind kind = OrganKind::kPetal;
  WhorlLayout layout = WhorlLayout::kUniform;
  /// Number of organs (kUniform); kFree uses positions.size(). For
  /// kIndefinite: 0 means "as many as the area holds", otherwise the most.
  int count = 5;
  /// kIndefinite: at least this many organs (the organ size shrinks to fit).
  int min_count = 0;
  /// kIndefinite: organ radius in diagram units (fraction of the diagram
  /// radius) used by the area rule; each organ covers pi r^2.
  double organ_radius = 0.04;
  std::vector<FreePosition> positions;  ///< kFree only
  /// [deg] azimuth of organ 0. NaN (the default) = automatic: 90 deg for the
  /// outermost whorl of the flower, then each whorl alternates with the whorl
  /// just outside it (offset by half its spacing), the botanical alternation
  /// of whorls.
  double phase_deg = std::numeric_limits<double>::quiet_NaN();
  /// Organs of this whorl fused side by side (sympetaly, syncarpy, a calyx
  /// tube). The geometry makes one surface with shared edges.
  bool connate = false;
  /// Index (into FloralDiagram::whorls) of the whorl this whorl is fused onto
  /// (stamens on petals), -1 when free. Must be a whorl further out.
  int adnate_to = -1;
  /// Perianth member not differentiated into sepal and petal (formula `P`).
  bool tepal = false;
  /// Relative size of the organs' geometry (1 = the organ shape as given).
  double size = 1.0;
};

/// A floral diagram: whorls plus the radii of the four regions.
struct FloralDiagram {
  std::vector<Whorl> whorls;
  Symmetry symmetry = Symmetry::kRadial;
  OvaryPosition ovary = OvaryPosition::kSuperior;
  /// Outer radius of the pistil, stamen, petal and sepal regions (strictly
  /// increasing, in (0, 1]); bracts occupy (sepal, 1].
  std::array<double, 4> region_outer{{0.2, 0.5, 0.72, 0.88}};
  /// [deg] azimuth of the median plane of a bilateral flower (the adaxial
  /// side, towards the axis that bears the flower).
  double median_deg = 90.0;
  /// Zygomorphy: relative size change of organs from the adaxial (+) to the
  /// abaxial (-) side, in [0, 1): size x (1 + strength cos(angle - median)).
  double bilateral_strength = 0.35;

  /// False (and why, naming the field, e.g. "whorls[2].count") on a bad value.
  bool IsValid(std::string* error) const;
  /// Number of whorls of `kind`.
  int CountWhorls(OrganKind kind) const;
};

/// One placed organ.
struct DiagramOrgan {
  OrganKind kind = OrganKind::kPetal;
  int whorl = 0;        ///< index into FloralDiagram::whorls
  int index = 0;        ///< index inside its whorl
  double radius = 0.0;  ///< diagram radius in [0, 1]
  double angle = 0.0;   ///< [rad] azimuth
  double size = 1.0;    ///< relative geometry size (whorl size x zygomorphy)
};

/// Radial band [inner, outer] of each whorl, in diagram units.
struct WhorlBand {
  double inner = 0.0;
  double outer = 0.0;
};

/// The layout of a diagram: every organ, ordered by whorl from the outside in.
struct DiagramLayout {
  std::vector<DiagramOrgan> organs;
  std::vector<WhorlBand> bands;     ///< one per whorl
  std::vector<double> ring_radius;  ///< one per whorl: radius of its ring
  int CountOrgans(OrganKind kind) const;
  int CountInWhorl(int whorl) const;
};

/// The seed's "layout" button: places each whorl in its band of its region
/// (several whorls of a region split it, the first listed outermost), uniform
/// rings with alternating phases, free positions as given, indefinite whorls
/// filled by area on the flat disk (Vogel's r = c sqrt(n), see
/// organ_filling.h). Throws std::invalid_argument when !diagram.IsValid().
DiagramLayout LayoutFloralDiagram(const FloralDiagram& diagram);

/// Band of every whorl (the first step of LayoutFloralDiagram).
std::vector<WhorlBand> WhorlBands(const FloralDiagram& diagram);

/// The order of the whorls from the outside in (bracts, sepals, petals,
/// stamens, pistils; whorls of one region in the order they are listed).
std::vector<int> WhorlsOutsideIn(const FloralDiagram& diagram);

}  // namespace flower
}  // namespace plantkit

#endif  // PLANTKIT_MODELING_FLOWER_FLORAL_DIAGRAM_H_
