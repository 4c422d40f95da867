// The fit report beside a published law: the seed's apple leaf-inclination
// law is drawn dashed next to a law fitted to leaves generated from it, and
// its values are reported inside the fitted confidence intervals; a law far
// from the data is reported outside them.
#include "plantkit/fitting/fit_report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "plantkit/fitting/curve_fit.h"
#include "plantkit/fitting/model.h"

namespace plantkit {
namespace {

// Leaf inclinations [deg] from LI = 116.7 exp(-LP / 1.525) - 29.11 + noise,
// 30 shoots of 8 leaves, LP = rank from the shoot top.
FitData AppleLeaves(double noise_deg) {
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, noise_deg);
  FitData data;
  data.x_name = "rank";
  data.y_name = "leaf_inclination_deg";
  for (int s = 0; s < 30; ++s) {
    for (int rank = 1; rank <= 8; ++rank) {
      data.x.push_back(rank);
      data.y.push_back(116.7 * std::exp(-rank / 1.525) - 29.11 + noise(rng));
    }
  }
  return data;
}

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos;
       at = text.find(what, at + 1))
    ++n;
  return n;
}

TEST(SeedAppleLaw, ConvertsToTheTableUnit) {
  std::vector<double> p;
  std::string label;
  ASSERT_TRUE(SeedAppleLaw("leaf_inclination", "exp-decay", "deg", &p, &label));
  EXPECT_EQ(p, (std::vector<double>{116.7, 1.525, -29.11}));
  ASSERT_TRUE(SeedAppleLaw("leaf_inclination", "exp-decay", "rad", &p, &label));
  EXPECT_NEAR(p[0], 116.7 * M_PI / 180.0, 1e-12);
  EXPECT_EQ(p[1], 1.525);  // a decay length in ranks is not an angle
  ASSERT_TRUE(SeedAppleLaw("internode_length", "quadratic", "mm", &p, &label));
  EXPECT_NEAR(p[2], 37.07, 1e-12);
  EXPECT_FALSE(SeedAppleLaw("leaf_inclination", "exp-decay", "cm", &p, &label));
  EXPECT_FALSE(
      SeedAppleLaw("leaf_inclination", "quadratic", "deg", &p, &label));
  EXPECT_TRUE(IsAppleSpeciesName("Malus domestica"));
  EXPECT_TRUE(IsAppleSpeciesName("apple"));
  EXPECT_FALSE(IsAppleSpeciesName("Vitis vinifera"));
}

TEST(FitReport, ShowsTheSeedLawBesideTheFittedOne) {
  const FitData data = AppleLeaves(2.0);
  const auto model = CreateModel("exp-decay");
  FitSummary fit;
  ASSERT_TRUE(FitCurve(*model, data, FitOptions(), &fit).ok());
  ASSERT_TRUE(fit.converged);
  FitReportOptions options;
  options.y_unit = "deg";
  const std::string plain = FitReportHtml(*model, data, fit, {}, options);
  EXPECT_EQ(Count(plain, "class=\"ref\""), 0);
  EXPECT_EQ(plain.find("seed apple law"), std::string::npos);

  ASSERT_TRUE(SeedAppleLaw("leaf_inclination", "exp-decay", "deg",
                           &options.reference_parameters,
                           &options.reference_label));
  const std::string html = FitReportHtml(*model, data, fit, {}, options);
  EXPECT_EQ(Count(html, "<polyline class=\"ref\""), 1);
  EXPECT_NE(html.find("seed apple law: LI = 116.7 exp(-LP / 1.525) - 29.11"),
            std::string::npos);
  EXPECT_NE(html.find("<th>reference</th><th>in CI</th>"), std::string::npos);
  // Data made from the seed law: each seed value inside its fitted CI.
  EXPECT_EQ(Count(html, "</td><td>yes</td>"), 3);
  EXPECT_EQ(Count(html, "</td><td>no</td>"), 0);

  // A law far from these leaves is reported outside the intervals.
  options.reference_parameters = {60.0, 4.0, -10.0};
  const std::string far = FitReportHtml(*model, data, fit, {}, options);
  EXPECT_EQ(Count(far, "</td><td>no</td>"), 3);
}

}  // namespace
}  // namespace plantkit
