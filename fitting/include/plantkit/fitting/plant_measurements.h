#ifndef PLANTKIT_FITTING_PLANT_MEASUREMENTS_H_
#define PLANTKIT_FITTING_PLANT_MEASUREMENTS_H_

#include <string>
#include <vector>

#include "plantkit/data_formats/measurement_table.h"
#include "plantkit/data_formats/plant_graph.h"
#include "plantkit/data_formats/status.h"

namespace plantkit {

/// Which axes of a plant to measure.
struct PlantMeasurementOptions {
  /// Branch order of the axes to keep (0 = trunk); -1 keeps every order.
  int branch_order = -1;
  /// Branch type name to keep ("shoot", "main_branch", ... see
  /// branch_type.h); empty keeps every type.
  std::string branch_type;
  /// [m] per output unit: 0.01 writes lengths in cm, the unit of the seed's
  /// internode law.
  double length_unit = 0.01;
  /// Name of the output length unit, used in the column name.
  std::string length_unit_name = "cm";
  /// Node feature holding a digitized leaf's inclination and the factor to
  /// degrees (the feature is written by the digitizer readers; MTG files may
  /// carry e.g. "Inc" in tenths of a degree: factor 0.1).
  std::string leaf_inclination_feature = "leaf_inclination_deg";
  double leaf_inclination_factor = 1.0;
  /// Internode lengths: false (default) writes measured observations only (a
  /// run of interpolated internodes closed by a measured node is one
  /// digitized segment: one row of its mean length, at the mean rank, with
  /// `count` = its internodes; extrapolated internodes are left out); true
  /// writes every internode (count 1) with its position source.
  bool include_interpolated = false;

  bool IsValid(std::string* error) const;
};

/// What MeasureInternodeLengths kept and left out.
struct InternodeMeasurementSummary {
  int internodes = 0;        ///< internodes on the selected axes
  int measured = 0;          ///< ending at a measured node
  int interpolated = 0;      ///< parts of a divided digitized segment
  int extrapolated = 0;      ///< extrapolated or derived, left out by default
  int zero_length = 0;       ///< never observations
  int divided_segments = 0;  ///< segments of 2 or more internodes
  int rows = 0;              ///< observations written
  int axes = 0;              ///< axes with at least one row
  std::vector<int> orders;   ///< branch orders with at least one row, sorted
  /// "2179 interpolated internodes folded into 412 segment means, ...".
  std::string BriefReport() const;
};

/// Internode length by rank from the axis top, columns
/// axis, order, branch_type, node, label, rank, count, position_source,
/// internode_length_<unit> (the value stays the last column).
/// rank = PlantGraph::RanksFromTop() (tip internode = 1); the length is the
/// distance from the node to its parent. By default only measured
/// observations: a digitized segment divided into k internodes (MTG
/// `E6<<E10`, PositionSource::kInterpolated nodes closed by a measured one)
/// is one row of its mean length at the mean of its ranks with count = k
/// (use count as the fit weight: the variance of a mean of k is 1/k);
/// extrapolated and derived internodes are left out. With
/// include_interpolated every internode is a row (count 1). A zero length
/// is never an observation. InvalidInput when the plant is invalid or
/// nothing matches the selection.
Status MeasureInternodeLengths(const PlantGraph& plant,
                               const PlantMeasurementOptions& options,
                               MeasurementTable* table,
                               InternodeMeasurementSummary* summary = nullptr);

/// Leaf inclination by rank from the axis top, from the nodes that carry the
/// leaf-inclination feature: columns axis, order, branch_type, node, label,
/// rank, leaf_inclination_deg. InvalidInput when no node carries it.
Status MeasureLeafInclinations(const PlantGraph& plant,
                               const PlantMeasurementOptions& options,
                               MeasurementTable* table);

/// What MeasureLeaves measures on each leaf (Organ of type kLeaf).
enum class LeafQuantity {
  kInclination,  ///< leaf_inclination_deg: midrib angle to the horizontal
  kLength,       ///< leaf_length_<unit>: midrib length
  kWidth,        ///< leaf_width_<unit>: blade width
};

/// Leaves by leaf rank from the shoot top, from the plant's leaf organs: one
/// row per leaf of every selected axis with the quantity known, columns
/// shoot (axis index, for grouped fits), order, branch_type, node, leaf
/// (organ id), label, rank, then the quantity. The leaf rank counts the
/// leaves borne by the nodes of one axis from its top: the leaf of the
/// topmost node is 1 (the seed counts from the youngest leaf); leaves on one
/// node follow the order they were recorded in. The inclination is the
/// organ's measured one, else the angle of tip - position; a leaf without
/// either (or without a length / width for those) is left out.
/// InvalidInput when no selected leaf has the quantity.
Status MeasureLeaves(const PlantGraph& plant,
                     const PlantMeasurementOptions& options,
                     LeafQuantity quantity,
                     MeasurementTable* table);

}  // namespace plantkit

#endif  // PLANTKIT_FITTING_PLANT_MEASUREMENTS_H_
