#ifndef PLANTKIT_MODELING_CANOPY_ORGAN_PLACEMENT_H_
#define PLANTKIT_MODELING_CANOPY_ORGAN_PLACEMENT_H_

/// \file
/// Ownership and placement of organs on a segmented skeleton by the species'
/// rules (species_canopy.h): which branch types carry an organ type, on
/// which internodes (all, the top one, a rank range), how many per node,
/// the phyllotaxis, the size by rank (law, table or fixed) with seeded
/// variation, and the orientation (inclination law on steep axes, marked for
/// the maximum-visibility pass on flat ones).
///
/// Frames. Each axis node has a tangent t (central difference of the axis
/// polyline, the last internode at the tip) and a reference direction u
/// perpendicular to t, carried from the axis base by the minimal rotation
/// between successive tangents (a discrete rotation-minimizing frame; at the
/// base u is the upward perpendicular of t, Z minus its part along t, and +X
/// for a vertical t). An
/// organ at phyllotaxis angle phi is inserted on the branch surface, at
/// node position + r (cos phi u + sin phi (t x u)), r the node radius. Its
/// orientation is OrganFrame(heading, inclination) (leaf_inclination.h):
/// heading the horizontal part of that radial direction (of t when the
/// radial direction is within 11.5 deg of vertical), or, for direction
/// "axis", +X along t.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "plantkit/data_formats/plant_graph.h"
#include "plantkit/data_formats/species_canopy.h"
#include "plantkit/data_formats/status.h"
#include "plantkit/modeling/canopy/organ_template.h"

namespace plantkit {
namespace canopy {

struct PlacementOptions {
  /// Rules to apply (indices into canopy.rules); empty = every rule.
  std::vector<int> rules;
  /// Template stages allowed ("tender", "mature", "old"); empty = all. A
  /// rule whose templates all have other stages keeps them all.
  std::vector<std::string> stages;
  /// [rad] leaf inclination by leaf rank (the species' leaf_inclination
  /// law); empty = leaves use their rule's inclination_deg.
  std::function<double(int rank)> leaf_inclination;
  /// [m] size laws by role name (OrganRule::size_law), by rank.
  std::map<std::string, std::function<double(int rank)>> size_laws;
  uint64_t seed = 1;          ///< mixed with each rule's seed
  long max_organs = 2000000;  ///< output budget
  bool IsValid(std::string* error) const;
};

/// One placed organ.
struct PlacedOrgan {
  int rule = -1;         ///< index into canopy.rules
  int templ = -1;        ///< index into the templates
  std::string organ;     ///< the rule's organ name
  int axis = -1;         ///< PlantGraph::Axes() index
  int node = -1;         ///< bearing node (index)
  int rank = 0;          ///< rank from the axis top (1 = tip node)
  int slot = 0;          ///< index among the organs of its node
  std::string position;  ///< "top", "middle" or "bottom" third of the axis
  Eigen::Vector3d insertion = Eigen::Vector3d::Zero();  ///< [m] on the bark
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< world
  double phyllotaxis_deg = 0.0;  ///< [deg] angle phi around the axis
  double length = 0.0;           ///< [m] organ length (after variation, cap)
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();  ///< of the template mesh
  double inclination_deg = 0.0;         ///< [deg] of +X to the ground
  double branch_inclination_deg = 0.0;  ///< [deg] of the bearing axis
  /// A leaf on a branch at 45 deg or less: orientation is to be set by the
  /// maximum-visibility pass.
  bool optimize = false;
  bool by_law = false;  ///< inclination from the leaf-inclination law
};

struct PlacementSummary {
  std::map<std::string, int> organs;  ///< count by organ name
  int leaves_by_law = 0;       ///< leaves on steep axes, inclined by the law
  int leaves_to_optimize = 0;  ///< leaves on flat axes
  int axes_carrying = 0;       ///< axes with at least one organ
};

/// A node's "organs" feature, as a batch edit sets it (skeleton_edit.h):
/// "none", or organ type names separated by commas ("leaf,fruit"; letters,
/// digits, '_' and '-'). PlaceOrgans grows on such a node only the types it
/// names.
bool IsOrganList(const std::string& list);
/// True when the organ list `list` names `organ` ("none" names nothing).
bool OrganListNames(const std::string& list, const std::string& organ);

/// Places the organs of the selected rules on `plant` (nodes as segmented).
/// InvalidInput naming `source` and the rule's JSON path when a rule is
/// impossible (a rank range beyond every axis it owns, a size law giving a
/// non-positive or non-finite length), or the budget is exceeded.
/// Deterministic: same inputs and seeds, same organs.
Status PlaceOrgans(const PlantGraph& plant,
                   const CanopySpec& canopy,
                   const std::vector<OrganTemplate>& templates,
                   const PlacementOptions& options,
                   const std::string& source,
                   std::vector<PlacedOrgan>* organs,
                   PlacementSummary* summary = nullptr);

/// [deg] phyllotaxis angle of the `slot`-th organ (of `per_node`) at the
/// `node_index`-th node from the axis base.
double PhyllotaxisAngleDeg(const OrganRule& rule, int node_index, int slot);

/// [deg] inclination of an axis to the ground: its chord from the bearing
/// node (or first node) to the tip, positive up.
double AxisInclinationDeg(const PlantGraph& plant, const Axis& axis);

}  // namespace canopy
}  // namespace plantkit

#endif  // PLANTKIT_MODELING_CANOPY_ORGAN_PLACEMENT_H_
