#ifndef PLANTKIT_FITTING_CROSS_VALIDATION_H_
#define PLANTKIT_FITTING_CROSS_VALIDATION_H_

#include <cstdint>
#include <string>
#include <vector>

#include "plantkit/data_formats/status.h"
#include "plantkit/fitting/curve_fit.h"
#include "plantkit/fitting/model.h"
#include "plantkit/fitting/validation_statistics.h"

namespace plantkit {

struct CrossValidationOptions {
  /// k of k-fold; 2 <= k <= n. Ignored by leave-one-group-out.
  int num_folds = 10;
  /// Seed of the shuffle that assigns rows to folds (same seed, same folds).
  std::uint64_t seed = 1;
  FitOptions fit;  ///< options of every training fit

  bool IsValid(std::string* error) const;
};

/// Out-of-sample predictions: every row is predicted by the law fitted
/// without its fold (or group).
struct CrossValidationSummary {
  std::string scheme;  ///< "10-fold" or "leave-one-group-out"
  int num_folds = 0;
  std::vector<int> fold_of_row;          ///< fold index of each row
  std::vector<double> observed;          ///< y of each row
  std::vector<double> predicted;         ///< out-of-fold prediction of each row
  std::vector<std::string> fold_labels;  ///< group label per fold (LOGO)
  /// Folds whose training fit failed; their rows are left out of the
  /// statistics.
  int num_failed_folds = 0;
  std::string failures;             ///< "fold 3: ..." for each failed fold
  ValidationStatistics statistics;  ///< over all predicted rows

  std::string Report() const;
};

/// k-fold cross-validation of `model` on `data`. InvalidInput for bad
/// options, too few rows, or when every fold fails.
Status KFoldCrossValidation(const Model& model,
                            const FitData& data,
                            const CrossValidationOptions& options,
                            CrossValidationSummary* summary);

/// Leave-one-group-out (e.g. one plant or cultivar at a time): `group_of_row`
/// has one label per row; at least 2 groups.
Status LeaveOneGroupOutCrossValidation(
    const Model& model,
    const FitData& data,
    const std::vector<std::string>& group_of_row,
    const FitOptions& fit_options,
    CrossValidationSummary* summary);

}  // namespace plantkit

#endif  // PLANTKIT_FITTING_CROSS_VALIDATION_H_
