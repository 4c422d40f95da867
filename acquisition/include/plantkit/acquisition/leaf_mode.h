#ifndef PLANTKIT_ACQUISITION_LEAF_MODE_H_
#define PLANTKIT_ACQUISITION_LEAF_MODE_H_

// Node mode and leaf mode of a digitizing session (docs/acquisition.md, "Leaf
// mode"). In node mode every press is a node of the measurement regulation;
// in leaf mode the presses record the leaves of the node pressed last, each
// leaf as base, blade tip, margin point at the widest (the digitizer text
// records `leaf`, `leaf_tip`, `leaf_width`), then the base of the next leaf.
// A switch (the `l` key or a double click of the stylus button) toggles the
// mode; a leaf ends early at a switch. The same rules tell the simulator which
// switches a script needs, so both sides agree.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace plantkit {

/// What one accepted press records.
enum class PressRole { kNode, kLeafBase, kLeafTip, kLeafWidth };

/// "node", "leaf", "leaf_tip", "leaf_width" (the digitizer text keywords).
const char* ToString(PressRole role);
/// Inverse of ToString (case-insensitive); false for an unknown name.
bool FromString(const std::string& name, PressRole* role);

/// The mode of a session and what its next press records.
class LeafModeTracker {
 public:
  bool leaf_mode() const { return leaf_mode_; }
  /// What the next press records: kNode in node mode, else the next part of
  /// the current leaf (kLeafBase after a switch or a completed leaf).
  PressRole next() const {
    return leaf_mode_ ? next_leaf_part_ : PressRole::kNode;
  }
  /// A switch: node <-> leaf mode; either way the next leaf press is a base.
  void Toggle();
  /// After an accepted press of `role` (base -> tip -> width -> base).
  void Accepted(PressRole role);
  /// After an undo of a press of `role`: the session is back where it was
  /// before that press (a leaf part: leaf mode, that part next; a node: node
  /// mode).
  void Undone(PressRole role);
  /// The state a resumed session starts in, from the last record in effect
  /// in its journal: a leaf part gives leaf mode with the following part
  /// next; a node or an empty journal gives node mode.
  void RestoreAfter(std::optional<PressRole> last);

 private:
  bool leaf_mode_ = false;
  PressRole next_leaf_part_ = PressRole::kLeafBase;
};

/// One stylus action of a scripted session: a switch (double click) or the
/// press of script entry `press` (0-based).
struct LeafModeStep {
  bool is_switch = false;
  int press = -1;
};

/// The actions that record `roles[first..]` in order, starting from the state
/// a session resumed after `roles[0..first)` is in (RestoreAfter). False, with
/// the 0-based entry and the reason in *error, when the order cannot be
/// pressed: a tip or width without its base, a width without a tip (the
/// stylus records the parts in order; a file may skip the tip, a session
/// cannot).
bool PlanLeafModeSteps(const std::vector<PressRole>& roles,
                       int first,
                       std::vector<LeafModeStep>* steps,
                       std::string* error);

/// [deg] azimuth, elevation, roll of a rotation in the Polhemus order
/// R = Rz(azimuth) Ry(elevation) Rx(roll), azimuth and roll in (-180, 180],
/// elevation in [-90, 90].
Eigen::Vector3d PolhemusEulerDeg(const Eigen::Matrix3d& rotation);
/// The rotation of PolhemusEulerDeg's angles [deg].
Eigen::Matrix3d PolhemusRotation(const Eigen::Vector3d& az_el_roll_deg);

}  // namespace plantkit

#endif  // PLANTKIT_ACQUISITION_LEAF_MODE_H_
