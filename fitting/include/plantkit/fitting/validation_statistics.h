#ifndef PLANTKIT_FITTING_VALIDATION_STATISTICS_H_
#define PLANTKIT_FITTING_VALIDATION_STATISTICS_H_

#include <limits>
#include <string>
#include <vector>

#include "plantkit/data_formats/status.h"

namespace plantkit {

/// Agreement of a model's predictions P with measurements O (i = 1..n). All
/// standard deviations use divisor n, so both MSD decompositions add up
/// exactly. Undefined statistics are NaN and `notes` says why (constant
/// observations make EF, d, r undefined; constant predictions NU, r).
struct ValidationStatistics {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  int n = 0;
  double mean_observed = kNaN;   ///< O bar
  double mean_predicted = kNaN;  ///< P bar
  /// mean(P - O): positive = the model over-predicts.
  double bias = kNaN;
  double msd = kNaN;    ///< mean (P - O)^2 (= MSE)
  double rmsd = kNaN;   ///< sqrt(MSD), divisor n
  double rrmse = kNaN;  ///< 100 RMSD / O bar [%]
  /// Sum of squared prediction errors sum (O - P)^2 (= n MSD); the
  /// per-point values are in `squared_errors`.
  double spe = kNaN;
  double mae = kNaN;  ///< mean |P - O|
  double ef = kNaN;   ///< modelling efficiency 1 - SSE / sum (O - O bar)^2
  double d = kNaN;    ///< Willmott (1981) index of agreement, both about O bar
  double r = kNaN;    ///< Pearson correlation of P and O
  double r2 = kNaN;   ///< r^2 (precision only; EF is the 1 - SSE/SST kind)
  // Kobayashi & Salam (2000): MSD = SB + SDSD + LCS.
  double sb = kNaN;    ///< (P bar - O bar)^2, squared bias
  double sdsd = kNaN;  ///< (SD_P - SD_O)^2
  double lcs = kNaN;   ///< 2 SD_P SD_O (1 - r)
  // Gauch, Hwang & Fick (2003): MSD = SB + NU + LC.
  double slope = kNaN;  ///< b of the regression O = a + b P (O on P)
  double nu = kNaN;     ///< (1 - b)^2 var(P), non-unity slope
  double lc = kNaN;     ///< (1 - r^2) var(O), lack of correlation
  std::vector<double> squared_errors;  ///< (O_i - P_i)^2, one per point
  std::string notes;                   ///< why some values are NaN

  /// Table for a terminal, with the sign convention of the bias.
  std::string Report() const;
  /// One object with the keys n, bias, msd, rmsd, rrmse, spe, mae, ef, d, r,
  /// r2, sb, sdsd, lcs, nu, lc, plus mean_observed, mean_predicted, slope,
  /// bias_convention, notes; NaN as null.
  std::string ToJson() const;
};

/// Computes the statistics. InvalidInput when the sizes differ, n < 2 or a
/// value is not finite.
Status ComputeValidationStatistics(const std::vector<double>& observed,
                                   const std::vector<double>& predicted,
                                   ValidationStatistics* stats);

}  // namespace plantkit

#endif  // PLANTKIT_FITTING_VALIDATION_STATISTICS_H_
