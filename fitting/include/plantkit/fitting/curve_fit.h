#ifndef PLANTKIT_FITTING_CURVE_FIT_H_
#define PLANTKIT_FITTING_CURVE_FIT_H_

#include <Eigen/Core>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "plantkit/data_formats/measurement_table.h"
#include "plantkit/data_formats/status.h"
#include "plantkit/fitting/model.h"

namespace plantkit {

/// Robust loss applied to each scaled residual r / loss_scale (the same
/// functions and 1/2 sum rho convention as Ceres and SciPy least_squares).
enum class LossType { kNone, kHuber, kCauchy, kSoftL1 };
/// "none", "huber", "cauchy", "soft-l1".
const char* ToString(LossType type);
/// Inverse of ToString (also accepts "soft_l1", "softl1", "linear" = none).
bool FromString(const std::string& name, LossType* type);

/// Observations to fit: n rows of NumInputs() predictors and one response.
struct FitData {
  std::vector<double> x;        ///< n x model.NumInputs(), row-major
  std::vector<double> y;        ///< n responses
  std::vector<double> weights;  ///< empty (all 1) or n values w_i = 1/sigma_i^2
  std::string x_name = "x";     ///< column names, recorded in the summary
  std::string y_name = "y";
};

struct FitOptions {
  /// Starting values; empty = Model::InitialGuess from the data.
  std::vector<double> initial_parameters;
  /// Bounds per parameter; empty = none, else NumParameters() values, +-inf
  /// for an unbounded side.
  std::vector<double> lower_bounds;
  std::vector<double> upper_bounds;
  LossType loss = LossType::kNone;
  /// [y] residual size where the robust loss starts down-weighting; <= 0
  /// picks 1.345 x the robust residual scale (1.4826 MAD) at the start.
  double loss_scale = 0.0;
  /// Levenberg-Marquardt with DENSE_QR. The tolerances are machine epsilon,
  /// because Ceres' defaults (1e-6, 1e-10, 1e-8) stop NIST problems with 0-6
  /// correct digits while reporting convergence.
  int max_num_iterations = 10000;
  double function_tolerance = std::numeric_limits<double>::epsilon();
  double gradient_tolerance = std::numeric_limits<double>::epsilon();
  double parameter_tolerance = std::numeric_limits<double>::epsilon();
  /// Laws linear in their parameters (Model::IsLinearInParameters: quadratic,
  /// linear) fitted without a robust loss or finite bounds are solved
  /// directly, one Householder QR of the design matrix, instead of by
  /// Levenberg-Marquardt; the summary is the same (parameters, standard
  /// errors, intervals, AIC, ... agree with the iterative path to 1e-10),
  /// with iterations = 0. Where the iterative path starts off the solution
  /// (weighted data, guess from the unweighted fit) it stops once a step no
  /// longer changes the cost in double precision, with parameters up to
  /// ~sqrt(eps) off along the flattest direction; the direct path is then the
  /// exact one. false forces the iterative path.
  bool direct_linear_solve = true;
  /// Coverage of the confidence intervals, in (0, 1).
  double confidence_level = 0.95;
  /// Scale the covariance by the residual variance s^2 = RSS/(n - p) (the
  /// usual choice). false: the weights are 1/sigma^2 of known errors
  /// (SciPy's absolute_sigma).
  bool scale_covariance = true;
  /// Jacobian columns (scaled to unit norm) whose smallest singular value is
  /// below this fraction of the largest make the covariance singular.
  double rank_tolerance = 1e-10;

  /// False with a message naming the bad field and value.
  bool IsValid(std::string* error) const;
};

/// Everything a paper needs from one fit. Numbers are NaN when undefined.
struct FitSummary {
  std::string model;    ///< registry name or the user model's Name()
  std::string formula;  ///< "y = p1 x^2 + p2 x + p3"
  std::string x_name, y_name;
  std::vector<std::string> parameter_names;
  std::vector<std::string> parameter_units;  ///< with [x] / [y] placeholders
  std::vector<double> initial_parameters;
  std::vector<double> parameters;
  std::vector<double> std_errors;  ///< sqrt(diag(covariance))
  std::vector<std::pair<double, double>> confidence_intervals;  ///< Wald t
  double confidence_level = 0.95;
  Eigen::MatrixXd covariance;   ///< p x p, scaled by s^2 unless told not to
  Eigen::MatrixXd correlation;  ///< p x p
  bool covariance_ok = false;
  std::string covariance_message;  ///< why it is missing or approximate

  int n = 0;                                              ///< observations
  int num_parameters = 0;                                 ///< p
  int dof = 0;                                            ///< n - p
  double rss = std::numeric_limits<double>::quiet_NaN();  ///< sum w r^2
  double residual_std_error = std::numeric_limits<double>::quiet_NaN();
  /// R convention (stats::logLik.nls): the residual variance counts as a
  /// parameter, logLik = -n/2 (ln 2 pi + 1 - ln n + ln RSS) + sum ln w / 2.
  double log_likelihood = std::numeric_limits<double>::quiet_NaN();
  double aic = std::numeric_limits<double>::quiet_NaN();  ///< -2 LL + 2 (p+1)
  double bic = std::numeric_limits<double>::quiet_NaN();  ///< + ln n (p+1)
  double r2 = std::numeric_limits<double>::quiet_NaN();   ///< 1 - RSS / SST
  LossType loss = LossType::kNone;
  double loss_scale = 0.0;  ///< [y] the scale used

  /// True only when the solver converged to a usable point with a regular
  /// Jacobian. A false fit is not a result: print `message`, not the values.
  bool converged = false;
  std::string termination;  ///< Ceres termination type, e.g. "CONVERGENCE"
  std::string message;      ///< solver message or why the fit failed
  int iterations = 0;
  double initial_cost = 0.0, final_cost = 0.0;  ///< Ceres 1/2 sum rho
  double time_seconds = 0.0;

  std::string group;  ///< group value for grouped fits, empty when pooled

  /// Predicted y at one x (NumInputs() values) with these parameters.
  double Predict(const Model& model, const double* x) const;
  /// One line: "quadratic n=120: p1=-0.0601 p2=... RSE=0.3 (CONVERGENCE)".
  std::string BriefReport() const;
  /// Parameter table, uncertainty, correlation, goodness of fit, solver.
  std::string FullReport() const;
  /// The FIT.json object: model, formula, x, y, params, std_errors, ci95 (or
  /// ciNN), correlation, n, dof, rss, residual_std_error, aic, bic, r2,
  /// log_likelihood, loss, converged, termination, message, iterations.
  std::string ToJson() const;
};

/// Parses what ToJson() wrote (model, params, x, y, ... ); the parameters'
/// order follows the model's. Errors name `source` and the key.
Status FitSummaryFromJson(const std::string& json_text,
                          const std::string& source,
                          FitSummary* summary);

/// Fits `model` to `data` with Ceres. Returns InvalidInput (message naming
/// the problem) when the data cannot be fitted at all: fewer points than
/// parameters + 1, non-finite values, non-positive weights, no starting
/// values (e.g. constant x), bad options. A solver that does not converge is
/// not an error: the summary says so (converged = false).
Status FitCurve(const Model& model,
                const FitData& data,
                const FitOptions& options,
                FitSummary* summary);

/// One law per group (cultivar, plant, shoot) plus the pooled fit.
struct GroupedFit {
  FitSummary pooled;
  /// In order of first appearance of the group value. A group too small to
  /// fit carries converged = false and the reason in message.
  std::vector<FitSummary> groups;
};

/// `group_of_row` has one label per observation of `data`.
Status FitGroups(const Model& model,
                 const FitData& data,
                 const std::vector<std::string>& group_of_row,
                 const FitOptions& options,
                 GroupedFit* result);

/// JSON of a grouped fit: the pooled object with "groups": {label: object}.
std::string GroupedFitToJson(const GroupedFit& fit);

/// Two-sided Student t quantile: P(|T| <= q) = level for `dof` degrees of
/// freedom (dof >= 1, level in (0, 1)).
double StudentTQuantile(double level, int dof);

/// Builds FitData from the numeric columns `x` and `y` of a table (and
/// `weight` when not empty). Errors name the table's source, the line and the
/// column: a missing column is kNotFound, a table without data rows or a
/// cell that is not a finite number kInvalidInput.
Status FitDataFromTable(const MeasurementTable& table,
                        const std::string& x,
                        const std::string& y,
                        const std::string& weight,
                        FitData* data);

/// Subset of the rows of `data` (shared by grouping and cross-validation).
FitData SelectRows(const FitData& data,
                   int num_inputs,
                   const std::vector<int>& rows);

}  // namespace plantkit

#endif  // PLANTKIT_FITTING_CURVE_FIT_H_
