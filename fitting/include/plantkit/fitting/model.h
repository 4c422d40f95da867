#ifndef PLANTKIT_FITTING_MODEL_H_
#define PLANTKIT_FITTING_MODEL_H_

#include <memory>
#include <string>
#include <vector>

namespace plantkit {

/// One parameter of a law. Units are written with the placeholders [x] and
/// [y] for the units of the data ("[y]/[x]^2"), which the report substitutes.
struct ParameterInfo {
  std::string name;         ///< e.g. "p1"
  std::string unit;         ///< e.g. "[y]/[x]^2"
  std::string description;  ///< one line, botanist's words
};

/// A law y = f(x; p) fitted by least squares. Built-in laws come from
/// CreateModel(); a caller may implement its own (the NIST certification
/// tests do) and fit it through the same FitCurve() path.
///
/// Implementations must be thread-compatible: Evaluate() is const and keeps
/// no state.
class Model {
 public:
  virtual ~Model() = default;

  /// Registry name, e.g. "quadratic".
  virtual std::string Name() const = 0;
  /// Human formula, e.g. "y = p1 x^2 + p2 x + p3".
  virtual std::string Formula() const = 0;
  virtual std::vector<ParameterInfo> Parameters() const = 0;
  int NumParameters() const { return static_cast<int>(Parameters().size()); }
  /// Predictor values per observation: 1 for the plant laws (the rank).
  virtual int NumInputs() const { return 1; }

  /// f(x; p); when `gradient` is not null also writes df/dp_j, j = 0..p-1.
  /// `x` has NumInputs() values, `p` NumParameters().
  virtual double Evaluate(const double* x,
                          const double* p,
                          double* gradient) const = 0;

  /// Evaluates n observations at once: `x` is n x NumInputs() row-major,
  /// `values` n, `jacobian` n x NumParameters() row-major or null. The
  /// default loops over Evaluate(); built-in laws override it for speed.
  virtual void EvaluateMany(int n,
                            const double* x,
                            const double* p,
                            double* values,
                            double* jacobian) const;

  /// Starting values estimated from the data (x has NumInputs() values per
  /// observation). Returns false with the reason when the data cannot
  /// support an estimate; the default has none (a user model supplies
  /// FitOptions::initial_parameters).
  virtual bool InitialGuess(const std::vector<double>& x,
                            const std::vector<double>& y,
                            std::vector<double>* p,
                            std::string* why) const;

  /// True when f is linear in p (the least-squares solution is closed form
  /// and the starting values already are the solution).
  virtual bool IsLinearInParameters() const { return false; }
};

/// Names understood by CreateModel: "exp-decay", "linear", "logistic",
/// "power", "quadratic" (sorted).
std::vector<std::string> ModelNames();

/// A built-in law by name; nullptr for an unknown name.
///  - "quadratic": y = p1 x^2 + p2 x + p3, the organ-size (internode length)
///    law, x = internode rank from the branch top.
///  - "exp-decay": y = a0 exp(-x / a1) + a2, the leaf-inclination law,
///    x = leaf rank.
///  - "linear": y = a + b x.
///  - "power": y = a x^b (x > 0).
///  - "logistic": y = K / (1 + exp(-r (x - x0))).
std::unique_ptr<Model> CreateModel(const std::string& name);

/// The species-file role a built-in law fills: "internode_length" for
/// quadratic, "leaf_inclination" for exp-decay, empty for the others.
std::string SpeciesRoleOfModel(const std::string& name);

}  // namespace plantkit

#endif  // PLANTKIT_FITTING_MODEL_H_
