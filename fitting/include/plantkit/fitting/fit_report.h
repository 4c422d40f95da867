#ifndef PLANTKIT_FITTING_FIT_REPORT_H_
#define PLANTKIT_FITTING_FIT_REPORT_H_

#include <string>
#include <vector>

#include "plantkit/data_formats/status.h"
#include "plantkit/fitting/curve_fit.h"
#include "plantkit/fitting/fit_quality.h"
#include "plantkit/fitting/model.h"
#include "plantkit/fitting/validation_statistics.h"

namespace plantkit {

struct FitReportOptions {
  std::string title = "plantkit fit report";
  std::string data_source;      ///< file name shown under the title
  std::string x_unit = "rank";  ///< substituted for [x] in parameter units
  std::string y_unit;           ///< substituted for [y]; empty = "y units"
  /// At most this many points are drawn per plot (an even subsample; the
  /// statistics always use every point).
  int max_plotted_points = 4000;
  /// What the law pools (axes, branch orders; PoolingOfTable); shown under
  /// the law and in the poor-fit warning. Default: unknown, not shown.
  FitPooling pooling;
  /// Thresholds of the poor-fit warning (AssessFitQuality).
  FitQualityOptions quality;
  /// A published law to show beside the fitted one (e.g. the seed's apple
  /// law, SeedAppleLaw): its curve dashed on the plot, its values in the
  /// parameter table with whether each lies in the fitted CI. Same model and
  /// y unit as the fit; empty parameters: none.
  std::string reference_label;
  std::vector<double> reference_parameters;
};

/// The seed's apple laws in the units the measure tables use: role
/// "leaf_inclination" (exp-decay, LI = 116.7 exp(-LP / 1.525) - 29.11, deg)
/// and "internode_length" (quadratic, y = -0.06 x^2 + 0.821 x + 3.707, cm),
/// x = rank from the shoot top. False for another role, model or a y unit
/// the law cannot be converted to ("deg"/"rad"; "cm"/"mm"/"m").
bool SeedAppleLaw(const std::string& role,
                  const std::string& model,
                  const std::string& y_unit,
                  std::vector<double>* parameters,
                  std::string* label);

/// True when a species name means apple: "apple", "Malus domestica",
/// "Malus x domestica", "Malus" ... (case-insensitive).
bool IsAppleSpeciesName(const std::string& name);

/// One self-contained HTML page (inline SVG and CSS, no scripts, no network):
/// the data and the fitted law against x with the confidence band of the
/// mean, the residuals against x, observed against predicted with the 1:1
/// line, the parameter table with standard errors and confidence intervals,
/// goodness of fit, the validation statistics of the law on its own data,
/// and, when given, one row per group fit. A poor fit (AssessFitQuality: low
/// R²/EF, patterned residuals) is shown in a red warning box, with what was
/// pooled and the --group suggestion, instead of the green law box.
std::string FitReportHtml(const Model& model,
                          const FitData& data,
                          const FitSummary& fit,
                          const std::vector<FitSummary>& groups,
                          const FitReportOptions& options);

/// Writes FitReportHtml all or nothing.
Status WriteFitReport(const std::string& path,
                      const Model& model,
                      const FitData& data,
                      const FitSummary& fit,
                      const std::vector<FitSummary>& groups,
                      const FitReportOptions& options);

}  // namespace plantkit

#endif  // PLANTKIT_FITTING_FIT_REPORT_H_
