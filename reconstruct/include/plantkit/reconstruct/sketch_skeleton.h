#ifndef PLANTKIT_RECONSTRUCT_SKETCH_SKELETON_H_
#define PLANTKIT_RECONSTRUCT_SKETCH_SKELETON_H_

/// \file
/// From 2D strokes to a 3D skeleton, the seed's sections 3.1-3.2.
///
/// SkeletonFromStrokes joins the strokes into one flat PlantGraph standing in
/// the x-z plane (Z up, sketch x -> X, sketch y -> Z), the trunk base at the
/// origin. The first stroke is the trunk. Each later stroke's start attaches
/// to the nearest point of an earlier stroke of lower order within
/// `attach_tolerance`; a stroke whose end is within tolerance but whose start
/// is not was drawn tip first and is reversed. The attachment point becomes a
/// node of the bearing axis (splitting its segment), and the stroke an axis
/// borne there. Typed strokes (class or colour) attach only to strokes of a
/// lower branch order; untyped strokes take the type of their order.
///
/// LiftSketchSkeleton spreads a flat skeleton around its axes, the seed's
/// rule: the branches borne on an axis are rotated, with their whole subtree,
/// about the bearing axis's tangent at their insertion point (so each keeps
/// its angle to the bearer and every length), to azimuths evenly spaced over
/// 360 degrees in their order along the bearer; then a seeded random share of
/// them is turned by a random angle within +-random_bound_deg. Main branches
/// are done first, then the side branches of each main branch about it, and so
/// on for every order. Azimuths are measured in a frame carried along the
/// bearer by parallel transport, so a curved bearer is handled.

#include <string>
#include <vector>

#include "plantkit/data_formats/plant_graph.h"
#include "plantkit/data_formats/status.h"
#include "plantkit/reconstruct/sketch_strokes.h"

namespace plantkit {

struct SketchSkeletonOptions {
  /// [m] how far a stroke's start may be from the stroke it attaches to;
  /// 0 = 3 % of the sketch's bounding-box diagonal.
  double attach_tolerance = 0.0;
  /// Record the stroke width as the radius of the stroke's first node (a
  /// hint the pipe model keeps); false leaves every radius to the pipe model.
  bool width_as_radius = true;

  bool IsValid(std::string* error) const;
};

struct SketchSkeletonSummary {
  int axes = 0;
  int reversed_strokes = 0;       ///< strokes drawn tip first
  int typed_by_order = 0;         ///< strokes without class/colour type
  double attach_tolerance = 0.0;  ///< [m] the tolerance used
};

/// Errors name the stroke (index, id, line) that cannot attach.
Status SkeletonFromStrokes(const std::vector<SketchStroke>& strokes,
                           const std::string& source_name,
                           const SketchSkeletonOptions& options,
                           PlantGraph* graph,
                           SketchSkeletonSummary* summary = nullptr);

struct LiftOptions {
  /// Share of the branches of each bearer turned at random after the even
  /// spacing (the seed: 10 %); the count is share x N rounded stochastically
  /// (floor, or ceil with the fraction as its chance; seeded), so its mean is
  /// the share even on bearers of fewer than 10 branches.
  double random_share = 0.1;
  double random_bound_deg = 5.0;  ///< [deg] bound of the random turn
  unsigned seed = 1;
  /// Azimuth of the first branch of each bearer: keep the drawn one (true) or
  /// start every bearer at the same frame angle 0 (false).
  bool keep_first_azimuth = true;

  bool IsValid(std::string* error) const;
};

struct LiftSummary {
  int rotated_branches = 0;
  int randomized_branches = 0;
  /// Branches whose first segment is parallel to the bearer (no azimuth):
  /// left as drawn.
  int degenerate_branches = 0;
};

/// Spreads *graph in place. Positions change; topology, lengths and the angle
/// of every branch to its bearer do not.
Status LiftSketchSkeleton(const LiftOptions& options,
                          PlantGraph* graph,
                          LiftSummary* summary = nullptr);

}  // namespace plantkit

#endif  // PLANTKIT_RECONSTRUCT_SKETCH_SKELETON_H_
