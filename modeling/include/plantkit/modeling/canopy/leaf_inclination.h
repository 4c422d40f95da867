#ifndef PLANTKIT_MODELING_CANOPY_LEAF_INCLINATION_H_
#define PLANTKIT_MODELING_CANOPY_LEAF_INCLINATION_H_

/// \file
/// The seed's leaf-inclination rule (section 5, eq. 3): on a branch inclined
/// more than 45 deg to the ground, a leaf at leaf rank LP (1 = the youngest,
/// at the axis top) is inclined LI = a0 exp(-LP / a1) + a2 to the ground
/// (apple: a0 = 116.7 deg, a1 = 1.525, a2 = -29.11 deg). On a branch at 45
/// deg or less the maximum-visibility orientation applies instead
/// (leaf_visibility.h).
///
/// Inclination here is the angle of the organ's +X (midrib) to the
/// horizontal plane, positive upward, in [-90, 90] deg.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace plantkit {
namespace canopy {

/// [deg] Branches steeper than this follow the inclination law.
constexpr double kInclinationLawThresholdDeg = 45.0;

/// [rad] LI = a0 exp(-rank / a1) + a2 with a0, a2 in radians, clamped to
/// [-pi/2, pi/2] (the law is fitted on angles to the ground).
double ExpDecayInclination(double a0, double a1, double a2, int rank);

/// [rad] angle of `direction` to the horizontal plane, positive up; 0 for a
/// zero vector.
double InclinationToGround(const Eigen::Vector3d& direction);

/// The organ frame (organ_template.h) for an organ whose midrib points
/// `inclination` [rad] above the horizontal, in the vertical plane through
/// the horizontal direction `heading` (unit, horizontal): +X the midrib,
/// +Y horizontal (Z x heading), +Z = X x Y (the upper side, upward for
/// |inclination| < 90 deg).
Eigen::Quaterniond OrganFrame(const Eigen::Vector3d& heading,
                              double inclination);

}  // namespace canopy
}  // namespace plantkit

#endif  // PLANTKIT_MODELING_CANOPY_LEAF_INCLINATION_H_
