#include "plantkit/fitting/model.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace plantkit {
namespace {

int CountDistinct(const std::vector<double>& x) {
  std::set<double> s(x.begin(), x.end());
  return static_cast<int>(s.size());
}

// Least squares y ~ A c by column-pivoting QR on column-scaled A; false when
// A is rank deficient.
bool SolveLinearLeastSquares(const Eigen::MatrixXd& a,
                             const Eigen::VectorXd& y,
                             Eigen::VectorXd* c) {
  Eigen::VectorXd scale = a.colwise().norm().transpose();
  for (int j = 0; j < scale.size(); ++j) {
    if (!(scale[j] > 0.0)) return false;
  }
  const Eigen::MatrixXd as = a * scale.cwiseInverse().asDiagonal();
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(as);
  qr.setThreshold(1e-12);
  if (qr.rank() < a.cols()) return false;
  *c = qr.solve(y).cwiseQuotient(scale);
  return c->allFinite();
}

class QuadraticModel : public Model {
 public:
  std::string Name() const override { return "quadratic"; }
  std::string Formula() const override { return "y = p1 x^2 + p2 x + p3"; }
  std::vector<ParameterInfo> Parameters() const override {
    return {{"p1", "[y]/[x]^2", "curvature"},
            {"p2", "[y]/[x]", "slope at the branch top"},
            {"p3", "[y]", "value extrapolated to rank 0"}};
  }
  bool IsLinearInParameters() const override { return true; }
  double Evaluate(const double* x, const double* p, double* g) const override {
    const double v = x[0];
    if (g) {
      g[0] = v * v;
      g[1] = v;
      g[2] = 1.0;
    }
    return (p[0] * v + p[1]) * v + p[2];
  }
  void EvaluateMany(int n,
                    const double* x,
                    const double* p,
                    double* values,
                    double* jac) const override {
    for (int i = 0; i < n; ++i) {
      const double v = x[i];
      values[i] = (p[0] * v + p[1]) * v + p[2];
      if (jac) {
        jac[3 * i] = v * v;
        jac[3 * i + 1] = v;
        jac[3 * i + 2] = 1.0;
      }
    }
  }
  bool InitialGuess(const std::vector<double>& x,
                    const std::vector<double>& y,
                    std::vector<double>* p,
                    std::string* why) const override {
    if (CountDistinct(x) < 3) {
      *why = "the quadratic law needs at least 3 distinct x values";
      return false;
    }
    const int n = static_cast<int>(x.size());
    Eigen::MatrixXd a(n, 3);
    for (int i = 0; i < n; ++i) a.row(i) << x[i] * x[i], x[i], 1.0;
    Eigen::VectorXd c;
    if (!SolveLinearLeastSquares(
            a, Eigen::Map<const Eigen::VectorXd>(y.data(), n), &c)) {
      *why = "the design matrix [x^2, x, 1] is rank deficient";
      return false;
    }
    p->assign(c.data(), c.data() + 3);
    return true;
  }
};

class LinearModel : public Model {
 public:
  std::string Name() const override { return "linear"; }
  std::string Formula() const override { return "y = a + b x"; }
  std::vector<ParameterInfo> Parameters() const override {
    return {{"a", "[y]", "intercept"}, {"b", "[y]/[x]", "slope"}};
  }
  bool IsLinearInParameters() const override { return true; }
  double Evaluate(const double* x, const double* p, double* g) const override {
    if (g) {
      g[0] = 1.0;
      g[1] = x[0];
    }
    return p[0] + p[1] * x[0];
  }
  void EvaluateMany(int n,
                    const double* x,
                    const double* p,
                    double* values,
                    double* jac) const override {
    for (int i = 0; i < n; ++i) {
      values[i] = p[0] + p[1] * x[i];
      if (jac) {
        jac[2 * i] = 1.0;
        jac[2 * i + 1] = x[i];
      }
    }
  }
  bool InitialGuess(const std::vector<double>& x,
                    const std::vector<double>& y,
                    std::vector<double>* p,
                    std::string* why) const override {
    if (CountDistinct(x) < 2) {
      *why = "the linear law needs at least 2 distinct x values";
      return false;
    }
    const int n = static_cast<int>(x.size());
    Eigen::MatrixXd a(n, 2);
    for (int i = 0; i < n; ++i) a.row(i) << 1.0, x[i];
    Eigen::VectorXd c;
    if (!SolveLinearLeastSquares(
            a, Eigen::Map<const Eigen::VectorXd>(y.data(), n), &c)) {
      *why = "the design matrix [1, x] is rank deficient";
      return false;
    }
    p->assign(c.data(), c.data() + 2);
    return true;
  }
};

class ExpDecayModel : public Model {
 public:
  std::string Name() const override { return "exp-decay"; }
  std::string Formula() const override { return "y = a0 exp(-x / a1) + a2"; }
  std::vector<ParameterInfo> Parameters() const override {
    return {{"a0", "[y]", "amplitude of the decay"},
            {"a1", "[x]", "decay length (e-folding rank)"},
            {"a2", "[y]", "asymptote at high rank"}};
  }
  double Evaluate(const double* x, const double* p, double* g) const override {
    const double e = std::exp(-x[0] / p[1]);
    if (g) {
      g[0] = e;
      g[1] = p[0] * e * x[0] / (p[1] * p[1]);
      g[2] = 1.0;
    }
    return p[0] * e + p[2];
  }
  void EvaluateMany(int n,
                    const double* x,
                    const double* p,
                    double* values,
                    double* jac) const override {
    const double inv = 1.0 / p[1];
    const double d1 = p[0] * inv * inv;
    for (int i = 0; i < n; ++i) {
      const double e = std::exp(-x[i] * inv);
      values[i] = p[0] * e + p[2];
      if (jac) {
        jac[3 * i] = e;
        jac[3 * i + 1] = d1 * e * x[i];
        jac[3 * i + 2] = 1.0;
      }
    }
  }
  // Variable projection on a grid of a1: for a fixed decay length the law is
  // linear in (a0, a2), so each grid point is a closed-form fit; the best one
  // starts the nonlinear fit.
  bool InitialGuess(const std::vector<double>& x,
                    const std::vector<double>& y,
                    std::vector<double>* p,
                    std::string* why) const override {
    if (CountDistinct(x) < 3) {
      *why = "the exp-decay law needs at least 3 distinct x values";
      return false;
    }
    const int n = static_cast<int>(x.size());
    const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
    const double range = *hi - *lo;
    // A subsample keeps the search cheap on large tables.
    const int stride = std::max(1, n / 500);
    std::vector<int> rows;
    for (int i = 0; i < n; i += stride) rows.push_back(i);
    const int m = static_cast<int>(rows.size());
    double best_rss = std::numeric_limits<double>::infinity();
    Eigen::Vector3d best(0, 0, 0);
    const int kGrid = 60;
    for (int k = 0; k < kGrid; ++k) {
      // a1 from range/200 to 20 range, both signs (a growth law is a
      // negative decay length).
      const double mag = range * std::pow(10.0, -2.3 + 3.6 * k / (kGrid - 1));
      for (double a1 : {mag, -mag}) {
        Eigen::MatrixXd a(m, 2);
        Eigen::VectorXd yy(m);
        const double shift = a1 > 0 ? *lo : *hi;  // keeps exp() in range
        for (int r = 0; r < m; ++r) {
          a(r, 0) = std::exp(-(x[rows[r]] - shift) / a1);
          a(r, 1) = 1.0;
          yy[r] = y[rows[r]];
        }
        Eigen::VectorXd c;
        if (!SolveLinearLeastSquares(a, yy, &c)) continue;
        const double rss = (a * c - yy).squaredNorm();
        if (rss < best_rss) {
          best_rss = rss;
          best << c[0] * std::exp(shift / a1), a1, c[1];
        }
      }
    }
    if (!std::isfinite(best_rss) || !best.allFinite()) {
      *why = "no decay length fits the data";
      return false;
    }
    p->assign(best.data(), best.data() + 3);
    return true;
  }
};

class PowerModel : public Model {
 public:
  std::string Name() const override { return "power"; }
  std::string Formula() const override { return "y = a x^b"; }
  std::vector<ParameterInfo> Parameters() const override {
    return {{"a", "[y]", "value at x = 1"}, {"b", "1", "exponent"}};
  }
  double Evaluate(const double* x, const double* p, double* g) const override {
    const double xb = std::pow(x[0], p[1]);
    if (g) {
      g[0] = xb;
      g[1] = p[0] * xb * std::log(x[0]);
    }
    return p[0] * xb;
  }
  bool InitialGuess(const std::vector<double>& x,
                    const std::vector<double>& y,
                    std::vector<double>* p,
                    std::string* why) const override {
    for (double v : x) {
      if (!(v > 0.0)) {
        *why = "the power law needs x > 0";
        return false;
      }
    }
    if (CountDistinct(x) < 2) {
      *why = "the power law needs at least 2 distinct x values";
      return false;
    }
    // log|y| = log|a| + b log x on the points whose y has the majority sign.
    int positive = 0;
    for (double v : y) positive += v > 0.0;
    const double sign = 2 * positive >= static_cast<int>(y.size()) ? 1.0 : -1.0;
    std::vector<double> lx, ly;
    for (size_t i = 0; i < x.size(); ++i) {
      if (sign * y[i] > 0.0) {
        lx.push_back(std::log(x[i]));
        ly.push_back(std::log(sign * y[i]));
      }
    }
    if (CountDistinct(lx) < 2) {
      p->assign({sign, 0.0});
      return true;
    }
    const int m = static_cast<int>(lx.size());
    Eigen::MatrixXd a(m, 2);
    for (int i = 0; i < m; ++i) a.row(i) << 1.0, lx[i];
    Eigen::VectorXd c;
    if (!SolveLinearLeastSquares(
            a, Eigen::Map<const Eigen::VectorXd>(ly.data(), m), &c)) {
      *why = "log-log design matrix is rank deficient";
      return false;
    }
    p->assign({sign * std::exp(c[0]), c[1]});
    return true;
  }
};

class LogisticModel : public Model {
 public:
  std::string Name() const override { return "logistic"; }
  std::string Formula() const override {
    return "y = K / (1 + exp(-r (x - x0)))";
  }
  std::vector<ParameterInfo> Parameters() const override {
    return {{"K", "[y]", "upper asymptote"},
            {"r", "1/[x]", "growth rate"},
            {"x0", "[x]", "inflection point"}};
  }
  double Evaluate(const double* x, const double* p, double* g) const override {
    const double e = std::exp(-p[1] * (x[0] - p[2]));
    const double s = 1.0 / (1.0 + e);
    if (g) {
      const double ds = p[0] * s * s * e;  // K * ds/du, u = r (x - x0)
      g[0] = s;
      g[1] = ds * (x[0] - p[2]);
      g[2] = -ds * p[1];
      if (!std::isfinite(e)) g[1] = g[2] = 0.0;
    }
    return p[0] * s;
  }
  bool InitialGuess(const std::vector<double>& x,
                    const std::vector<double>& y,
                    std::vector<double>* p,
                    std::string* why) const override {
    if (CountDistinct(x) < 3) {
      *why = "the logistic law needs at least 3 distinct x values";
      return false;
    }
    const auto [ymin, ymax] = std::minmax_element(y.begin(), y.end());
    const auto [xmin, xmax] = std::minmax_element(x.begin(), x.end());
    const bool falling = [&] {
      // Correlation sign of y with x decides the direction of the curve.
      double mx = 0, my = 0;
      for (size_t i = 0; i < x.size(); ++i) mx += x[i], my += y[i];
      mx /= x.size();
      my /= y.size();
      double sxy = 0;
      for (size_t i = 0; i < x.size(); ++i) sxy += (x[i] - mx) * (y[i] - my);
      return sxy < 0;
    }();
    const double big = std::abs(*ymax) >= std::abs(*ymin) ? *ymax : *ymin;
    const double k = big * 1.05 + (big == 0.0 ? 1.0 : 0.0);
    // Linearize logit(y / K) = r (x - x0) on points strictly inside (0, K).
    std::vector<double> lx, ly;
    for (size_t i = 0; i < x.size(); ++i) {
      const double f = y[i] / k;
      if (f > 0.0 && f < 1.0) {
        lx.push_back(x[i]);
        ly.push_back(std::log(f / (1.0 - f)));
      }
    }
    double r = (falling ? -4.0 : 4.0) / (*xmax - *xmin);
    double x0 = 0.5 * (*xmin + *xmax);
    if (CountDistinct(lx) >= 2) {
      const int m = static_cast<int>(lx.size());
      Eigen::MatrixXd a(m, 2);
      for (int i = 0; i < m; ++i) a.row(i) << 1.0, lx[i];
      Eigen::VectorXd c;
      if (SolveLinearLeastSquares(
              a, Eigen::Map<const Eigen::VectorXd>(ly.data(), m), &c) &&
          c[1] != 0.0) {
        r = c[1];
        x0 = -c[0] / c[1];
      }
    }
    p->assign({k, r, x0});
    return true;
  }
};

}  // namespace

void Model::EvaluateMany(int n,
                         const double* x,
                         const double* p,
                         double* values,
                         double* jacobian) const {
  const int d = NumInputs();
  const int np = NumParameters();
  for (int i = 0; i < n; ++i) {
    values[i] =
        Evaluate(x + static_cast<size_t>(i) * d, p,
                 jacobian ? jacobian + static_cast<size_t>(i) * np : nullptr);
  }
}

bool Model::InitialGuess(const std::vector<double>&,
                         const std::vector<double>&,
                         std::vector<double>*,
                         std::string* why) const {
  *why = "model '" + Name() +
         "' has no automatic starting values; give initial_parameters";
  return false;
}

std::vector<std::string> ModelNames() {
  return {"exp-decay", "linear", "logistic", "power", "quadratic"};
}

std::unique_ptr<Model> CreateModel(const std::string& name) {
  if (name == "quadratic") return std::make_unique<QuadraticModel>();
  if (name == "exp-decay") return std::make_unique<ExpDecayModel>();
  if (name == "linear") return std::make_unique<LinearModel>();
  if (name == "power") return std::make_unique<PowerModel>();
  if (name == "logistic") return std::make_unique<LogisticModel>();
  return nullptr;
}

std::string SpeciesRoleOfModel(const std::string& name) {
  if (name == "quadratic") return "internode_length";
  if (name == "exp-decay") return "leaf_inclination";
  return "";
}

}  // namespace plantkit
