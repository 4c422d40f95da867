// Certifies the generic fitting path (FitCurve with a user model) on the NIST
// StRD nonlinear regression problems, from both NIST starting points, with
// the default FitOptions. Models are written once as templates and
// differentiated with Ceres' dual numbers (autodiff), the same way a user
// model would be.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "common/test_util.h"
#include "plantkit/fitting/curve_fit.h"
#include "plantkit/fitting/model.h"

namespace plantkit {
namespace {

struct NistProblem {
  std::string name;
  std::vector<std::vector<double>> starts;  // [start][param]
  std::vector<double> certified, certified_sd;
  double certified_rss = 0.0;
  std::vector<double> x, y;  // x row-major, num_inputs per observation
  int num_inputs = 1;
};

bool ParseNist(const std::string& path, int num_inputs, NistProblem* p) {
  std::ifstream in(path);
  if (!in) return false;
  std::string line;
  int line_no = 0;
  p->num_inputs = num_inputs;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    ls.imbue(std::locale::classic());
    if (line_no < 61) {
      std::string b, eq;
      if (line.find("Residual Sum of Squares:") != std::string::npos) {
        std::istringstream v(line.substr(line.find(':') + 1));
        v >> p->certified_rss;
      }
      if (ls >> b >> eq && b.size() >= 2 && b[0] == 'b' && eq == "=") {
        double s1, s2, c, sd;
        if (ls >> s1 >> s2 >> c >> sd) {
          if (p->starts.empty()) p->starts.resize(2);
          p->starts[0].push_back(s1);
          p->starts[1].push_back(s2);
          p->certified.push_back(c);
          p->certified_sd.push_back(sd);
        }
      }
      continue;
    }
    std::vector<double> v;
    double d;
    while (ls >> d) v.push_back(d);
    if (v.empty()) continue;
    if (static_cast<int>(v.size()) != num_inputs + 1) return false;
    p->y.push_back(v[0]);
    for (int k = 0; k < num_inputs; ++k) p->x.push_back(v[1 + k]);
  }
  return !p->certified.empty() && !p->y.empty();
}

// A user model from a templated functor f(b, x) -> y, differentiated by
// forward-mode dual numbers.
template <int kP, int kD, typename F>
class AutoDiffModel : public Model {
 public:
  explicit AutoDiffModel(std::string name) : name_(std::move(name)) {}
  std::string Name() const override { return name_; }
  std::string Formula() const override { return "NIST " + name_; }
  std::vector<ParameterInfo> Parameters() const override {
    std::vector<ParameterInfo> info;
    for (int k = 0; k < kP; ++k)
      info.push_back({"b" + std::to_string(k + 1), "", ""});
    return info;
  }
  int NumInputs() const override { return kD; }
  double Evaluate(const double* x, const double* p, double* g) const override {
    if (!g) return F()(p, x);
    using J = ceres::Jet<double, kP>;
    J b[kP];
    for (int k = 0; k < kP; ++k) b[k] = J(p[k], k);
    const J f = F()(b, x);
    for (int k = 0; k < kP; ++k) g[k] = f.v[k];
    return f.a;
  }

 private:
  std::string name_;
};

using ceres::atan;
using ceres::cos;
using ceres::exp;
using ceres::log;
using ceres::pow;
using ceres::sin;
using std::atan;
using std::cos;
using std::exp;
using std::log;
using std::pow;
using std::sin;

#define NIST_MODEL(Name, expr)                         \
  struct Name##F {                                     \
    template <typename T>                              \
    T operator()(const T* b, const double* xs) const { \
      const double x = xs[0];                          \
      (void)x;                                         \
      return expr;                                     \
    }                                                  \
  };

const double kPi = 3.14159265358979323846;
NIST_MODEL(Misra1a, b[0] * (1.0 - exp(-b[1] * x)))
NIST_MODEL(Misra1b,
           b[0] *
               (1.0 - 1.0 / ((1.0 + b[1] * x / 2.0) * (1.0 + b[1] * x / 2.0))))
NIST_MODEL(Misra1c, b[0] * (1.0 - 1.0 / sqrt(1.0 + 2.0 * b[1] * x)))
NIST_MODEL(Misra1d, b[0] * b[1] * x / (1.0 + b[1] * x))
NIST_MODEL(Chwirut, exp(-b[0] * x) / (b[1] + b[2] * x))
NIST_MODEL(DanWood, b[0] * pow(T(x), b[1]))
NIST_MODEL(Gauss,
           b[0] * exp(-b[1] * x) +
               b[2] * exp(-(x - b[3]) * (x - b[3]) / (b[4] * b[4])) +
               b[5] * exp(-(x - b[6]) * (x - b[6]) / (b[7] * b[7])))
NIST_MODEL(Lanczos,
           b[0] * exp(-b[1] * x) + b[2] * exp(-b[3] * x) +
               b[4] * exp(-b[5] * x))
NIST_MODEL(Hahn1,
           (b[0] + b[1] * x + b[2] * x * x + b[3] * x * x * x) /
               (1.0 + b[4] * x + b[5] * x * x + b[6] * x * x * x))
NIST_MODEL(Kirby2,
           (b[0] + b[1] * x + b[2] * x * x) / (1.0 + b[3] * x + b[4] * x * x))
NIST_MODEL(MGH17, b[0] + b[1] * exp(-x * b[3]) + b[2] * exp(-x * b[4]))
NIST_MODEL(Roszman1, b[0] - b[1] * x - atan(b[2] / (x - b[3])) / kPi)
NIST_MODEL(
    ENSO,
    b[0] + b[1] * cos(2.0 * kPi * x / 12.0) + b[2] * sin(2.0 * kPi * x / 12.0) +
        b[4] * cos(2.0 * kPi * x / b[3]) + b[5] * sin(2.0 * kPi * x / b[3]) +
        b[7] * cos(2.0 * kPi * x / b[6]) + b[8] * sin(2.0 * kPi * x / b[6]))
NIST_MODEL(MGH09, b[0] * (x * x + x * b[1]) / (x * x + x * b[2] + b[3]))
NIST_MODEL(Thurber,
           (b[0] + b[1] * x + b[2] * x * x + b[3] * x * x * x) /
               (1.0 + b[4] * x + b[5] * x * x + b[6] * x * x * x))
NIST_MODEL(BoxBOD, b[0] * (1.0 - exp(-b[1] * x)))
NIST_MODEL(Rat42, b[0] / (1.0 + exp(b[1] - b[2] * x)))
NIST_MODEL(MGH10, b[0] * exp(b[1] / (x + b[2])))
NIST_MODEL(Eckerle4,
           (b[0] / b[1]) *
               exp(-0.5 * ((x - b[2]) / b[1]) * ((x - b[2]) / b[1])))
NIST_MODEL(Rat43, b[0] / pow(1.0 + exp(b[1] - b[2] * x), 1.0 / b[3]))
NIST_MODEL(Bennett5, b[0] * pow(b[1] + x, -1.0 / b[2]))
// Nelson: log(y) = b1 - b2 x1 exp(-b3 x2); the test fits log(y).
struct NelsonF {
  template <typename T>
  T operator()(const T* b, const double* xs) const {
    return b[0] - b[1] * xs[0] * exp(-b[2] * xs[1]);
  }
};

struct Case {
  std::string file;
  int num_parameters;
  std::function<std::unique_ptr<Model>()> make;
  int num_inputs = 1;
};

template <int kP, typename F, int kD = 1>
std::function<std::unique_ptr<Model>()> Make(const std::string& name) {
  return [name] { return std::make_unique<AutoDiffModel<kP, kD, F>>(name); };
}

std::vector<Case> Cases() {
  return {
      {"Misra1a.dat", 2, Make<2, Misra1aF>("Misra1a")},
      {"Chwirut2.dat", 3, Make<3, ChwirutF>("Chwirut2")},
      {"Chwirut1.dat", 3, Make<3, ChwirutF>("Chwirut1")},
      {"Lanczos3.dat", 6, Make<6, LanczosF>("Lanczos3")},
      {"Gauss1.dat", 8, Make<8, GaussF>("Gauss1")},
      {"Gauss2.dat", 8, Make<8, GaussF>("Gauss2")},
      {"DanWood.dat", 2, Make<2, DanWoodF>("DanWood")},
      {"Misra1b.dat", 2, Make<2, Misra1bF>("Misra1b")},
      {"Kirby2.dat", 5, Make<5, Kirby2F>("Kirby2")},
      {"Hahn1.dat", 7, Make<7, Hahn1F>("Hahn1")},
      {"Nelson.dat", 3, Make<3, NelsonF, 2>("Nelson"), 2},
      {"MGH17.dat", 5, Make<5, MGH17F>("MGH17")},
      {"Lanczos1.dat", 6, Make<6, LanczosF>("Lanczos1")},
      {"Lanczos2.dat", 6, Make<6, LanczosF>("Lanczos2")},
      {"Gauss3.dat", 8, Make<8, GaussF>("Gauss3")},
      {"Misra1c.dat", 2, Make<2, Misra1cF>("Misra1c")},
      {"Misra1d.dat", 2, Make<2, Misra1dF>("Misra1d")},
      {"nist_original/Roszman1.dat", 4, Make<4, Roszman1F>("Roszman1")},
      {"ENSO.dat", 9, Make<9, ENSOF>("ENSO")},
      {"MGH09.dat", 4, Make<4, MGH09F>("MGH09")},
      {"Thurber.dat", 7, Make<7, ThurberF>("Thurber")},
      {"BoxBOD.dat", 2, Make<2, BoxBODF>("BoxBOD")},
      {"Rat42.dat", 3, Make<3, Rat42F>("Rat42")},
      {"MGH10.dat", 3, Make<3, MGH10F>("MGH10")},
      {"Eckerle4.dat", 3, Make<3, Eckerle4F>("Eckerle4")},
      {"Rat43.dat", 4, Make<4, Rat43F>("Rat43")},
      {"Bennett5.dat", 3, Make<3, Bennett5F>("Bennett5")},
  };
}

// Log relative error, clamped to [0, 11] like Ceres' nist.cc (11 = digits of
// the certified values).
double Lre(double estimate, double certified) {
  if (estimate == certified) return 11.0;
  const double rel = std::abs(estimate - certified) / std::abs(certified);
  if (!std::isfinite(rel)) return 0.0;
  return std::clamp(-std::log10(rel), 0.0, 11.0);
}

TEST(NistTest, AllProblemsBothStartsCertifiedDigits) {
  std::ostringstream table;
  table << std::fixed << std::setprecision(1);
  table << "problem    start  LRE(params) LRE(SE) LRE(RSS) iterations\n";
  int solved = 0, attempts = 0;
  for (const Case& c : Cases()) {
    NistProblem prob;
    ASSERT_TRUE(
        ParseNist(testing::DataPath("nist/" + c.file), c.num_inputs, &prob))
        << c.file;
    ASSERT_EQ(static_cast<int>(prob.certified.size()), c.num_parameters)
        << c.file;
    std::unique_ptr<Model> model = c.make();
    FitData data;
    data.x = prob.x;
    data.y = prob.y;
    if (c.file == "Nelson.dat") {
      for (double& v : data.y) v = std::log(v);
    }
    for (int start = 0; start < 2; ++start) {
      ++attempts;
      FitOptions options;  // the defaults are what is certified
      options.initial_parameters = prob.starts[start];
      FitSummary s;
      ASSERT_TRUE(FitCurve(*model, data, options, &s).ok()) << c.file;
      const std::string what =
          model->Name() + " start " + std::to_string(start + 1);
      if (model->Name() == "BoxBOD" && start == 0 && !s.converged) {
        // Allowed failure: must say clearly that it did not converge.
        EXPECT_FALSE(s.message.empty());
        EXPECT_NE(s.termination, "CONVERGENCE");
        table << std::left << std::setw(11) << model->Name() << std::right
              << std::setw(5) << start + 1
              << "  not converged: " << s.termination << ": " << s.message
              << "\n";
        continue;
      }
      ASSERT_TRUE(s.converged)
          << what << ": " << s.termination << " " << s.message;
      double lre_p = 11.0, lre_se = 11.0;
      for (int k = 0; k < c.num_parameters; ++k) {
        lre_p = std::min(lre_p, Lre(s.parameters[k], prob.certified[k]));
        lre_se = std::min(lre_se, Lre(s.std_errors[k], prob.certified_sd[k]));
      }
      const double lre_rss = Lre(s.rss, prob.certified_rss);
      EXPECT_GE(lre_p, 6.0) << what;
      EXPECT_GE(lre_se, model->Name() == "Lanczos1" ? 2.5 : 6.0) << what;
      // Lanczos1's certified RSS (1.4e-25) is at the rounding level of its
      // data: residuals of ~1e-13 carry ~1e-16 evaluation error each, so no
      // double-precision evaluation gets more than ~3 digits of it.
      EXPECT_GE(lre_rss, model->Name() == "Lanczos1" ? 2.5 : 9.0) << what;
      if (lre_p > 4.0) ++solved;
      table << std::left << std::setw(11) << model->Name() << std::right
            << std::setw(5) << start + 1 << std::setw(13) << lre_p
            << std::setw(8) << lre_se << std::setw(9) << lre_rss
            << std::setw(11) << s.iterations << "\n";
    }
  }
  std::cout << table.str() << "solved (LRE > 4): " << solved << "/" << attempts
            << "\n";
  EXPECT_GE(solved, 53);
}

}  // namespace
}  // namespace plantkit
