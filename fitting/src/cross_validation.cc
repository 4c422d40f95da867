#include "plantkit/fitting/cross_validation.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <random>
#include <sstream>

namespace plantkit {
namespace {

// Fits on every fold's complement and predicts the fold.
Status RunFolds(const Model& model,
                const FitData& data,
                const std::vector<int>& fold_of_row,
                int num_folds,
                const FitOptions& fit_options,
                CrossValidationSummary* out) {
  const int n = static_cast<int>(data.y.size());
  const int d = model.NumInputs();
  std::vector<double> predicted(n, std::numeric_limits<double>::quiet_NaN());
  out->num_failed_folds = 0;
  out->failures.clear();
  for (int f = 0; f < num_folds; ++f) {
    std::vector<int> train, test;
    for (int i = 0; i < n; ++i)
      (fold_of_row[i] == f ? test : train).push_back(i);
    if (test.empty()) continue;
    FitSummary fit;
    Status st = FitCurve(model, SelectRows(data, d, train), fit_options, &fit);
    std::string why;
    if (!st.ok())
      why = st.message();
    else if (!fit.converged)
      why = fit.message;
    if (!why.empty()) {
      ++out->num_failed_folds;
      out->failures +=
          "fold " + std::to_string(f + 1) +
          (out->fold_labels.empty() ? "" : " (" + out->fold_labels[f] + ")") +
          ": " + why + "; ";
      continue;
    }
    for (int i : test)
      predicted[i] =
          fit.Predict(model, data.x.data() + static_cast<size_t>(i) * d);
  }
  std::vector<double> o, p;
  for (int i = 0; i < n; ++i) {
    if (std::isfinite(predicted[i])) {
      o.push_back(data.y[i]);
      p.push_back(predicted[i]);
    }
  }
  if (o.size() < 2) {
    return Status::InvalidInput("cross-validation: no fold could be fitted: " +
                                out->failures);
  }
  out->fold_of_row = fold_of_row;
  out->num_folds = num_folds;
  out->observed = data.y;
  out->predicted = predicted;
  return ComputeValidationStatistics(o, p, &out->statistics);
}

}  // namespace

bool CrossValidationOptions::IsValid(std::string* error) const {
  if (num_folds < 2) {
    if (error)
      *error = "num_folds = " + std::to_string(num_folds) + " must be >= 2";
    return false;
  }
  return fit.IsValid(error);
}

Status KFoldCrossValidation(const Model& model,
                            const FitData& data,
                            const CrossValidationOptions& options,
                            CrossValidationSummary* summary) {
  std::string error;
  if (!options.IsValid(&error))
    return Status::InvalidInput("cross-validation options: " + error);
  const int n = static_cast<int>(data.y.size());
  if (options.num_folds > n) {
    return Status::InvalidInput(
        "cross-validation: " + std::to_string(options.num_folds) +
        " folds for " + std::to_string(n) + " rows");
  }
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 rng(options.seed);
  // Fisher-Yates with our own index draw: std::shuffle's result differs
  // between standard libraries, the folds must not.
  for (int i = n - 1; i > 0; --i) {
    const int j = static_cast<int>(rng() % static_cast<std::uint64_t>(i + 1));
    std::swap(order[i], order[j]);
  }
  std::vector<int> fold_of_row(n);
  for (int k = 0; k < n; ++k) fold_of_row[order[k]] = k % options.num_folds;
  CrossValidationSummary out;
  out.scheme = std::to_string(options.num_folds) + "-fold";
  Status st =
      RunFolds(model, data, fold_of_row, options.num_folds, options.fit, &out);
  if (!st.ok()) return st;
  *summary = std::move(out);
  return Status::Ok();
}

Status LeaveOneGroupOutCrossValidation(
    const Model& model,
    const FitData& data,
    const std::vector<std::string>& group_of_row,
    const FitOptions& fit_options,
    CrossValidationSummary* summary) {
  if (group_of_row.size() != data.y.size()) {
    return Status::InvalidInput(
        "cross-validation: " + std::to_string(group_of_row.size()) +
        " group labels for " + std::to_string(data.y.size()) + " rows");
  }
  CrossValidationSummary out;
  out.scheme = "leave-one-group-out";
  std::map<std::string, int> index;
  std::vector<int> fold_of_row(group_of_row.size());
  for (size_t i = 0; i < group_of_row.size(); ++i) {
    auto it = index.find(group_of_row[i]);
    if (it == index.end()) {
      it = index.emplace(group_of_row[i], static_cast<int>(index.size())).first;
      out.fold_labels.push_back(group_of_row[i]);
    }
    fold_of_row[i] = it->second;
  }
  if (index.size() < 2) {
    return Status::InvalidInput(
        "cross-validation: leave-one-group-out needs at least 2 groups, got " +
        std::to_string(index.size()));
  }
  Status st = RunFolds(model, data, fold_of_row, static_cast<int>(index.size()),
                       fit_options, &out);
  if (!st.ok()) return st;
  *summary = std::move(out);
  return Status::Ok();
}

std::string CrossValidationSummary::Report() const {
  std::ostringstream o;
  o << "Cross-validation: " << scheme << ", " << num_folds << " folds";
  if (num_failed_folds > 0)
    o << ", " << num_failed_folds << " failed (" << failures << ")";
  o << "\n" << statistics.Report();
  return o.str();
}

}  // namespace plantkit
