#ifndef PLANTKIT_MODELING_FLOWER_STROKE_LIFT_H_
#define PLANTKIT_MODELING_FLOWER_STROKE_LIFT_H_

// The constant-curvature lift of a 2D stroke to a 3D curve (Ijiri et al.
// 2005, section 5.2): the stroke is drawn in the x-y plane (y up), seen along
// +z; depth z is added so that (d2x/dy2)^2 + (d2z/dy2)^2 = C^2 is constant,
// C = max |d2x/dy2|. |z''| follows; its sign starts positive and flips where
// |x''| peaks (where z'' passes through 0, so z'' stays continuous; flipping
// where x'' changes sign, as Floraison did, breaks the helix). z is integrated
// twice with z(0) = 0 and z'(0) chosen so that the last z is 0 too.
// A sine stroke becomes a helix; a straight stroke stays straight.

#include <Eigen/Core>
#include <vector>

namespace plantkit {
namespace flower {

struct StrokeLiftOptions {
  /// Samples of the resampled stroke, in [8, 100000]; 0 = max(32, 4 x input).
  int samples = 0;
  /// Passes of a [1 2 1]/4 smoothing of x before differentiating (hand-drawn
  /// strokes are noisy), in [0, 1000].
  int smoothing_passes = 0;
  /// A local maximum of |x''| flips the sign of z'' when it reaches this
  /// fraction of C (smaller maxima are wiggles, where z'' does not vanish).
  double flip_fraction = 0.5;
};

struct LiftedStroke {
  /// [stroke units] resampled curve in the plantkit frame: X = stroke x,
  /// Y = depth (into the drawing), Z = stroke y (up).
  std::vector<Eigen::Vector3d> points;
  double curvature = 0.0;  ///< C = max |x''| [1 / stroke unit]
  /// True when the stroke was monotone in y and parameterized by y; otherwise
  /// the equation is solved in arc length (steep or overhanging strokes).
  bool parameterized_by_height = true;
};

/// Lifts `stroke` (at least 2 points, consecutive points distinct). Throws
/// std::invalid_argument on fewer than 2 points, non-finite values, a stroke
/// of zero length or bad options.
LiftedStroke LiftStroke(const std::vector<Eigen::Vector2d>& stroke,
                        const StrokeLiftOptions& options = StrokeLiftOptions());

}  // namespace flower
}  // namespace plantkit

#endif  // PLANTKIT_MODELING_FLOWER_STROKE_LIFT_H_
