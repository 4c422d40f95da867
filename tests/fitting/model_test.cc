#include "plantkit/fitting/model.h"

#include <gtest/gtest.h>

#include <cmath>

namespace plantkit {
namespace {

TEST(ModelTest, RegistryKnowsTheFiveLaws) {
  for (const std::string& name : ModelNames()) {
    std::unique_ptr<Model> m = CreateModel(name);
    ASSERT_NE(m, nullptr) << name;
    EXPECT_EQ(m->Name(), name);
    EXPECT_FALSE(m->Formula().empty());
    EXPECT_EQ(m->NumInputs(), 1);
  }
  EXPECT_EQ(CreateModel("cubic"), nullptr);
  EXPECT_EQ(SpeciesRoleOfModel("quadratic"), "internode_length");
  EXPECT_EQ(SpeciesRoleOfModel("exp-decay"), "leaf_inclination");
  const auto q = CreateModel("quadratic")->Parameters();
  ASSERT_EQ(q.size(), 3u);
  EXPECT_EQ(q[0].name, "p1");
  EXPECT_EQ(q[2].name, "p3");
  const auto e = CreateModel("exp-decay")->Parameters();
  EXPECT_EQ(e[0].name, "a0");
  EXPECT_EQ(e[1].name, "a1");
  EXPECT_EQ(e[2].name, "a2");
}

TEST(ModelTest, SeedLawValues) {
  // Values of the apple leaf-inclination law from the reference notes.
  const double p[] = {116.7, 1.525, -29.11};
  const double expected[] = {31.464, 2.332, -12.790, -20.639, -24.713, -26.828};
  auto m = CreateModel("exp-decay");
  for (int lp = 1; lp <= 6; ++lp) {
    const double x = lp;
    EXPECT_NEAR(m->Evaluate(&x, p, nullptr), expected[lp - 1], 1e-3);
  }
  const double q[] = {-0.06, 0.821, 3.707};
  const double x = 5;
  EXPECT_NEAR(CreateModel("quadratic")->Evaluate(&x, q, nullptr), 6.312, 1e-12);
}

// Analytic derivatives against central differences, and EvaluateMany
// against Evaluate.
TEST(ModelTest, GradientsMatchFiniteDifferences) {
  struct Case {
    std::string name;
    std::vector<double> p;
  };
  const std::vector<Case> cases = {{"quadratic", {-0.06, 0.821, 3.707}},
                                   {"exp-decay", {116.7, 1.525, -29.11}},
                                   {"linear", {2.0, -0.3}},
                                   {"power", {3.0, 0.7}},
                                   {"logistic", {10.0, 0.8, 5.0}}};
  for (const Case& c : cases) {
    auto m = CreateModel(c.name);
    const int np = m->NumParameters();
    std::vector<double> xs = {0.5, 1, 2, 3.5, 7, 12};
    std::vector<double> values(xs.size()), jac(xs.size() * np);
    m->EvaluateMany(static_cast<int>(xs.size()), xs.data(), c.p.data(),
                    values.data(), jac.data());
    for (size_t i = 0; i < xs.size(); ++i) {
      std::vector<double> g(np);
      const double f = m->Evaluate(&xs[i], c.p.data(), g.data());
      EXPECT_DOUBLE_EQ(f, values[i]) << c.name;
      for (int k = 0; k < np; ++k) {
        EXPECT_DOUBLE_EQ(g[k], jac[i * np + k]) << c.name;
        std::vector<double> hi = c.p, lo = c.p;
        const double h = 1e-6 * std::max(1.0, std::abs(c.p[k]));
        hi[k] += h;
        lo[k] -= h;
        const double fd = (m->Evaluate(&xs[i], hi.data(), nullptr) -
                           m->Evaluate(&xs[i], lo.data(), nullptr)) /
                          (2 * h);
        EXPECT_NEAR(g[k], fd, 1e-6 * std::max(1.0, std::abs(fd)))
            << c.name << " param " << k << " x " << xs[i];
      }
    }
  }
}

TEST(ModelTest, InitialGuessOnExactData) {
  std::vector<double> x, y;
  const double p[] = {116.7, 1.525, -29.11};
  auto m = CreateModel("exp-decay");
  for (int i = 1; i <= 12; ++i) {
    x.push_back(i);
    y.push_back(m->Evaluate(&x.back(), p, nullptr));
  }
  std::vector<double> guess;
  std::string why;
  ASSERT_TRUE(m->InitialGuess(x, y, &guess, &why)) << why;
  // Grid of decay lengths: within a grid step (~11 %) of the truth.
  EXPECT_NEAR(guess[1], 1.525, 0.2);
  // Quadratic: closed form reproduces the law exactly.
  auto q = CreateModel("quadratic");
  std::vector<double> yq;
  const double pq[] = {-0.06, 0.821, 3.707};
  for (double v : x) yq.push_back(q->Evaluate(&v, pq, nullptr));
  ASSERT_TRUE(q->InitialGuess(x, yq, &guess, &why));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(guess[k], pq[k], 1e-12);
}

TEST(ModelTest, InitialGuessRefusesConstantX) {
  std::vector<double> x(10, 3.0), y(10, 1.0), guess;
  std::string why;
  for (const std::string& name : ModelNames()) {
    EXPECT_FALSE(CreateModel(name)->InitialGuess(x, y, &guess, &why)) << name;
    EXPECT_NE(why.find("distinct"), std::string::npos) << name << ": " << why;
  }
}

}  // namespace
}  // namespace plantkit
