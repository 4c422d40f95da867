#include "plantkit/pipeline/law_function.h"

#include <gtest/gtest.h>

#include <memory>

#include "plantkit/fitting/model.h"

namespace plantkit {
namespace {

TEST(LawFunction, EvaluatesTheFittingModelInSi) {
  const Species seed = DefaultAppleSpecies();
  std::function<double(int)> y;
  ASSERT_TRUE(
      InternodeLengthFunction(*seed.FindLaw(kInternodeLengthLaw), "seed", &y)
          .ok());
  for (int x = 1; x <= 12; ++x)
    EXPECT_NEAR(y(x), (-0.06 * x * x + 0.821 * x + 3.707) / 100.0, 1e-15);

  Law leaf;
  ASSERT_TRUE(MakeLaw("exp-decay", {"a0", "a1", "a2"}, {60, 2, -30}, "rank",
                      "deg", "t", &leaf)
                  .ok());
  std::function<double(double)> f;
  ASSERT_TRUE(LawFunction(leaf, "t", &f).ok());
  const double deg = 3.14159265358979323846 / 180.0;
  EXPECT_NEAR(f(3.0), (60 * std::exp(-3.0 / 2) - 30) * deg, 1e-14);
}

TEST(LawFunction, ErrorsNameTheLaw) {
  Law law;
  ASSERT_TRUE(MakeLaw("mine", {"k"}, {1}, "rank", "m", "t", &law).ok());
  std::function<double(double)> f;
  Status s = LawFunction(law, "a.json: /laws/x", &f);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("a.json: /laws/x/model: unknown law 'mine'"),
            std::string::npos)
      << s.message();
  ASSERT_TRUE(
      MakeLaw("linear", {"a", "b"}, {1, 2}, "height", "cm", "t", &law).ok());
  std::function<double(int)> g;
  s = InternodeLengthFunction(law, "a.json: /laws/internode_length", &g);
  EXPECT_NE(s.message().find("/x_unit: 'height'"), std::string::npos)
      << s.message();
  ASSERT_TRUE(
      MakeLaw("linear", {"a", "b"}, {1, 2}, "rank", "count", "t", &law).ok());
  s = InternodeLengthFunction(law, "a.json: /laws/internode_length", &g);
  EXPECT_NE(s.message().find("/y_unit: 'count' is not a length"),
            std::string::npos)
      << s.message();
}

// The species file converts a law's parameters by the power of y in their
// units (LawYPowers); the fitting module declares those units itself. The two
// must agree for every built-in model.
TEST(LawFunction, SpeciesUnitTableAgreesWithTheFittingModels) {
  for (const std::string& name : ModelNames()) {
    std::unique_ptr<Model> model = CreateModel(name);
    std::vector<int> powers;
    ASSERT_TRUE(LawYPowers(name, &powers)) << name;
    const std::vector<ParameterInfo> params = model->Parameters();
    ASSERT_EQ(powers.size(), params.size()) << name;
    for (size_t i = 0; i < params.size(); ++i) {
      const bool has_y = params[i].unit.find("[y]") != std::string::npos;
      EXPECT_EQ(powers[i], has_y ? 1 : 0)
          << name << " " << params[i].name << " [" << params[i].unit << "]";
    }
  }
}

}  // namespace
}  // namespace plantkit
