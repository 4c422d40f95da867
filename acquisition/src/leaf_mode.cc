#include "plantkit/acquisition/leaf_mode.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>

namespace plantkit {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct RoleName {
  PressRole role;
  const char* name;
};
constexpr RoleName kRoleNames[] = {{PressRole::kNode, "node"},
                                   {PressRole::kLeafBase, "leaf"},
                                   {PressRole::kLeafTip, "leaf_tip"},
                                   {PressRole::kLeafWidth, "leaf_width"}};

PressRole Following(PressRole part) {
  switch (part) {
    case PressRole::kLeafBase:
      return PressRole::kLeafTip;
    case PressRole::kLeafTip:
      return PressRole::kLeafWidth;
    default:
      return PressRole::kLeafBase;
  }
}

}  // namespace

const char* ToString(PressRole role) {
  for (const RoleName& r : kRoleNames)
    if (r.role == role) return r.name;
  return "node";
}

bool FromString(const std::string& name, PressRole* role) {
  std::string lower(name);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  for (const RoleName& r : kRoleNames) {
    if (lower == r.name) {
      *role = r.role;
      return true;
    }
  }
  return false;
}

void LeafModeTracker::Toggle() {
  leaf_mode_ = !leaf_mode_;
  next_leaf_part_ = PressRole::kLeafBase;
}

void LeafModeTracker::Accepted(PressRole role) {
  if (role == PressRole::kNode) return;
  leaf_mode_ = true;
  next_leaf_part_ = Following(role);
}

void LeafModeTracker::Undone(PressRole role) {
  if (role == PressRole::kNode) {
    leaf_mode_ = false;
    next_leaf_part_ = PressRole::kLeafBase;
    return;
  }
  leaf_mode_ = true;
  next_leaf_part_ = role;
}

void LeafModeTracker::RestoreAfter(std::optional<PressRole> last) {
  leaf_mode_ = false;
  next_leaf_part_ = PressRole::kLeafBase;
  if (last && *last != PressRole::kNode) Accepted(*last);
}

bool PlanLeafModeSteps(const std::vector<PressRole>& roles,
                       int first,
                       std::vector<LeafModeStep>* steps,
                       std::string* error) {
  steps->clear();
  const int n = static_cast<int>(roles.size());
  first = std::clamp(first, 0, n);
  LeafModeTracker t;
  t.RestoreAfter(first > 0 ? std::optional<PressRole>(roles[first - 1])
                           : std::nullopt);
  auto toggle = [&] {
    steps->push_back({true, -1});
    t.Toggle();
  };
  for (int i = first; i < n; ++i) {
    const PressRole want = roles[i];
    if (want == PressRole::kNode) {
      if (t.leaf_mode()) toggle();
    } else if (want == PressRole::kLeafBase) {
      if (!t.leaf_mode()) {
        toggle();
      } else if (t.next() != PressRole::kLeafBase) {
        toggle();  // out and back in: the current leaf ends early
        toggle();
      }
    } else if (t.next() != want) {
      *error = "press " + std::to_string(i + 1) + ": " + ToString(want) +
               (want == PressRole::kLeafWidth && t.next() == PressRole::kLeafTip
                    ? " without a leaf_tip: a session records base, tip, "
                      "width in this order"
                    : " without the base of its leaf before it");
      return false;
    }
    steps->push_back({false, i});
    t.Accepted(want);
  }
  return true;
}

Eigen::Vector3d PolhemusEulerDeg(const Eigen::Matrix3d& r) {
  const double az = std::atan2(r(1, 0), r(0, 0));
  const double el = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  const double roll = std::atan2(r(2, 1), r(2, 2));
  return Eigen::Vector3d(az, el, roll) * 180.0 / kPi;
}

Eigen::Matrix3d PolhemusRotation(const Eigen::Vector3d& a) {
  const Eigen::Vector3d rad = a * kPi / 180.0;
  return (Eigen::AngleAxisd(rad[0], Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rad[1], Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rad[2], Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

}  // namespace plantkit
