#ifndef PLANTKIT_MODELING_FLOWER_ORGAN_FILLING_H_
#define PLANTKIT_MODELING_FLOWER_ORGAN_FILLING_H_

// Area-based filling of a surface of revolution with organs of an indefinite
// number: Algorithm 5 of Prusinkiewicz, Muendermann, Karwowski, Lane, "The
// use of positional information in the modeling of plants", SIGGRAPH 2001
// (Ridley's approximation of compact phyllotaxis). Organ k is placed at the
// arc length s_k from the start of the band where the surface area swept from
// there equals the summed areas of organs 0..k:
//     integral_{s0}^{s_k} 2 pi x(s) ds = sum_{j <= k} pi rho_j^2,
// at azimuth k x divergence. On a flat disk (x(s) = s) this is Vogel's
// r_k = rho sqrt(k + 1). Here the profile is a polyline, so the integral is
// exact per segment (a conical frustum) and s_k solves a quadratic.

#include <Eigen/Core>
#include <functional>
#include <vector>

namespace plantkit {
namespace flower {

/// The golden angle 360 deg (2 - phi) = 137.50776405 deg.
constexpr double kGoldenAngleDeg = 137.50776405003785;

struct OrganFillingOptions {
  /// [deg] azimuth step between successive organs.
  double divergence_deg = kGoldenAngleDeg;
  /// [deg] azimuth of organ 0.
  double start_angle_deg = 0.0;
  /// Upper bound on the organ count (0 = no bound other than the area).
  int max_organs = 0;
  /// Hard cap on the work whatever the area and radius: a guard against a
  /// radius of 1e-9 on a large disk.
  int limit = 200000;
};

/// One filled organ.
struct FilledOrgan {
  double arc_length = 0.0;    ///< [profile units] from the profile's start
  double radius = 0.0;        ///< x(s): distance from the axis of revolution
  double height = 0.0;        ///< y(s)
  double angle = 0.0;         ///< [rad] azimuth
  double organ_radius = 0.0;  ///< rho of this organ
};

/// Fills the band [s_begin, s_end] (arc length along `profile`) of the surface
/// of revolution of `profile` (points (x = distance from the axis >= 0,
/// y = height), in order from the apex) with organs of radius
/// `organ_radius(s)` (a positional function of the arc length; use a constant
/// lambda for equal organs). Organs are placed while s_k <= s_end. Throws
/// std::invalid_argument on a profile of fewer than 2 points, a negative x,
/// an empty band or a non-positive organ radius.
std::vector<FilledOrgan> FillSurfaceOfRevolution(
    const std::vector<Eigen::Vector2d>& profile,
    double s_begin,
    double s_end,
    const std::function<double(double arc_length)>& organ_radius,
    const OrganFillingOptions& options = OrganFillingOptions());

/// Area of the surface of revolution of `profile` between arc lengths a < b.
double SurfaceOfRevolutionArea(const std::vector<Eigen::Vector2d>& profile,
                               double a,
                               double b);

}  // namespace flower
}  // namespace plantkit

#endif  // PLANTKIT_MODELING_FLOWER_ORGAN_FILLING_H_
