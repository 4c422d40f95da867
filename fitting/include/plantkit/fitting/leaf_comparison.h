#ifndef PLANTKIT_FITTING_LEAF_COMPARISON_H_
#define PLANTKIT_FITTING_LEAF_COMPARISON_H_

/// \file
/// A modelled plant against the digitized one, leaf by leaf: leaves are
/// matched by axis (the index in PlantGraph::Axes(), the `shoot` column of
/// MeasureLeaves) and leaf rank from the axis top, so a model built on the
/// digitized skeleton (canopy, species laws) is compared with the leaves that
/// were measured on it. The digitized values are the observations, the
/// modelled ones the predictions (ValidationStatistics: Bias > 0 means the
/// model over-predicts; MSD split as Kobayashi & Salam and Gauch et al.).

#include <string>
#include <vector>

#include "plantkit/data_formats/plant_graph.h"
#include "plantkit/data_formats/status.h"
#include "plantkit/fitting/validation_statistics.h"

namespace plantkit {

/// One matched leaf.
struct LeafPair {
  int axis = 0;  ///< axis index (both plants)
  int rank = 0;  ///< leaf rank from the axis top, 1 = topmost leaf
  double digitized = 0.0;
  double modelled = 0.0;
};

/// One quantity (inclination [deg] or midrib length [m]).
struct LeafQuantityComparison {
  std::string name;          ///< "leaf_inclination_deg" or "leaf_length_m"
  int digitized_leaves = 0;  ///< leaves with the quantity in each plant
  int modelled_leaves = 0;
  std::vector<LeafPair> pairs;  ///< matched, by axis then rank
  /// Statistics of the pairs; n = 0 and `note` says why when fewer than two
  /// leaves matched.
  ValidationStatistics statistics;
  std::string note;
};

struct LeafComparison {
  LeafQuantityComparison inclination;
  LeafQuantityComparison length;
  /// Terminal text: matched counts and both statistic tables.
  std::string Report() const;
  /// {"inclination": {...statistics, "matched", "digitized_leaves",
  /// "modelled_leaves"}, "length": {...}}.
  std::string ToJson() const;
};

/// Matches and compares. InvalidInput when either plant has no leaf with an
/// inclination or a length, or no leaf matched at all (different plants).
Status CompareLeaves(const PlantGraph& modelled,
                     const PlantGraph& digitized,
                     LeafComparison* comparison);

}  // namespace plantkit

#endif  // PLANTKIT_FITTING_LEAF_COMPARISON_H_
