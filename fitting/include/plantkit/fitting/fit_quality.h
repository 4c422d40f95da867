#ifndef PLANTKIT_FITTING_FIT_QUALITY_H_
#define PLANTKIT_FITTING_FIT_QUALITY_H_

/// \file
/// Is a fitted law any good, and what was pooled into it? The checks the fit
/// report shows as a warning box instead of presenting every fit alike:
///   * R^2 (1 - RSS/SST) and the modelling efficiency EF (Mayer & Butler
///     1993; 1 - SSE/SST of the unweighted residuals) below a threshold;
///   * patterned residuals: the Wald-Wolfowitz runs test on the signs of the
///     residuals ordered by x (a law that misses the shape leaves long runs
///     of one sign; z < -2, about p < 0.023 one-sided, is flagged);
///   * pooling: a measurement table with `axis` and `order` columns says how
///     many axes and which branch orders went into one law; a poor fit of
///     several orders suggests fitting them apart with --group order.

#include <string>
#include <vector>

#include "plantkit/data_formats/measurement_table.h"

namespace plantkit {

struct FitQualityOptions {
  double min_r2 = 0.5;  ///< R^2 below this is a poor fit
  double min_ef = 0.5;  ///< EF below this is a poor fit
  /// Runs-test z below this flags patterned residuals (needs >= 10 points
  /// with both signs).
  double max_runs_z = -2.0;
};

/// What went into a law fitted from a measurement table.
struct FitPooling {
  int rows = 0;
  int axes = -1;            ///< distinct `axis` values, -1 without the column
  std::vector<int> orders;  ///< distinct `order` values, sorted; empty: none
  std::string group;        ///< the --group column, empty when pooled
  /// "312 axes of branch orders 0, 1, 2, 3 pooled into one law" or "".
  std::string Description() const;
};

/// Reads the axis/order columns of `table` when present (cells that are
/// not integers are ignored).
FitPooling PoolingOfTable(const MeasurementTable& table,
                          const std::string& group_column);

struct FitQuality {
  double r2 = 0.0;
  double ef = 0.0;
  int runs = 0;         ///< sign runs of the residuals ordered by x
  double runs_z = 0.0;  ///< (runs - expected) / sd; 0 when not computable
  bool poor = false;    ///< any warning below
  /// Human sentences, most important first, e.g. "R² = 0.163: the law
  /// explains 16 % of the variation of internode_length_cm".
  std::vector<std::string> warnings;
};

/// x, observed, predicted: one value per observation (n >= 1). `r2` is the
/// fit's own R^2 (weighted when the fit was); EF is computed here from the
/// unweighted residuals. `pooling` may be null.
FitQuality AssessFitQuality(const std::vector<double>& x,
                            const std::vector<double>& observed,
                            const std::vector<double>& predicted,
                            double r2,
                            const FitPooling* pooling,
                            const FitQualityOptions& options = {});

}  // namespace plantkit

#endif  // PLANTKIT_FITTING_FIT_QUALITY_H_
