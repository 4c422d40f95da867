// Fits on real measurements: the 'Fuji' apple leaf table (vmapplet) and the
// digitized 'Braeburn' apple tree agraf.mtg (OpenAlea).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <iomanip>
#include <map>
#include <regex>

#include "common/test_util.h"
#include "plantkit/data_formats/csv_table.h"
#include "plantkit/fitting/curve_fit.h"
#include "plantkit/fitting/model.h"
#include "plantkit/fitting/plant_measurements.h"
#include "plantkit/reconstruct/read_plant.h"

namespace plantkit {
namespace {

// agraf.mtg fit recorded on 2026-12-17 from `plantkit measure agraf.mtg`
// (measured segments, weighted by their internode count; the same numbers
// came from a weighted least-squares solve of that CSV in Python with exact
// fractions); they depend on the PlantFrame interpolation of
// reconstruct/plant_from_mtg.h, hence the 1e-4 relative tolerance below.
constexpr int kAgrafN = 734;
constexpr double kAgrafP1 = -0.0002892223712254433;
constexpr double kAgrafP2 = 0.03815612730945761;
constexpr double kAgrafP3 = 0.9223902909391531;

// Leaf blade length [cm] by rank from the shoot top for the shoots with at
// least 10 leaves. Rank from the top = (highest label k on the shoot) - k + 1
// for label Lk (L1 is basal; some labels carry a '*').
FitData FujiLeafLengths() {
  MeasurementTable t;
  EXPECT_TRUE(
      ReadCsvTable(
          testing::DataPath("allometry/vmapplet_fuji_digitized/leaves.csv"), &t)
          .ok());
  const int shoot = t.ColumnIndex("code rameau");
  const int label = t.ColumnIndex("Nbr feuille");
  const int length = t.ColumnIndex("L feuille(mm)");
  std::map<std::string, int> max_k;
  const std::regex re("L([0-9]+)\\*?");
  std::vector<int> ks;
  for (const auto& row : t.rows) {
    std::smatch m;
    EXPECT_TRUE(std::regex_match(row[label], m, re)) << row[label];
    const int k = std::stoi(m[1]);
    ks.push_back(k);
    max_k[row[shoot]] = std::max(max_k[row[shoot]], k);
  }
  FitData d;
  d.x_name = "rank";
  d.y_name = "blade_length_cm";
  for (size_t i = 0; i < t.rows.size(); ++i) {
    const int n = max_k[t.rows[i][shoot]];
    if (n < 10) continue;
    d.x.push_back(n - ks[i] + 1);
    d.y.push_back(std::stod(t.rows[i][length]) / 10.0);
  }
  return d;
}

TEST(RealDataTest, FujiLeafLengthQuadratic) {
  const FitData d = FujiLeafLengths();
  ASSERT_EQ(d.y.size(), 418u);  // 29 shoots, as counted in the data notes
  auto m = CreateModel("quadratic");
  FitSummary s;
  ASSERT_TRUE(FitCurve(*m, d, FitOptions(), &s).ok());
  ASSERT_TRUE(s.converged) << s.message;
  // Independent values: numpy.linalg.lstsq on the same 418 leaves gives
  // -0.01374343, 0.16303742, 6.92000434 (the reference notes round them to
  // -0.0137, 0.163, 6.92).
  EXPECT_NEAR(s.parameters[0], -0.01374343, 5e-8);
  EXPECT_NEAR(s.parameters[1], 0.16303742, 5e-8);
  EXPECT_NEAR(s.parameters[2], 6.92000434, 5e-8);
  // The seed's shape: concave, with a maximum inside the measured ranks.
  EXPECT_LT(s.parameters[0] + 3 * s.std_errors[0], 0.0);
  const double peak = -s.parameters[1] / (2 * s.parameters[0]);
  EXPECT_GT(peak, 3.0);
  EXPECT_LT(peak, 10.0);
  std::cout << s.FullReport();
}

TEST(RealDataTest, AgrafInternodeLengthQuadratic) {
  PlantGraph plant;
  ReadPlantOptions ro;
  ro.mtg.classes = {"E"};  // internodes only, not the flowers F
  ASSERT_TRUE(ReadPlant(testing::DataPath("mtg/agraf.mtg"), ro, &plant).ok());
  MeasurementTable t;
  ASSERT_TRUE(
      MeasureInternodeLengths(plant, PlantMeasurementOptions(), &t).ok());
  FitData d;
  ASSERT_TRUE(
      FitDataFromTable(t, "rank", "internode_length_cm", "count", &d).ok());
  // One row per digitized segment (a mean of `count` internodes); the
  // measured and interpolated internodes add up to the same length.
  int placed_by_rule = 0;
  double measured_length = 0.0;
  for (int i = 1; i < plant.size(); ++i) {
    const PositionSource src = plant.node(i).position_source;
    if (src == PositionSource::kMeasured ||
        src == PositionSource::kInterpolated) {
      measured_length += plant.InternodeLength(i);
    }
    placed_by_rule += src != PositionSource::kMeasured;
  }
  EXPECT_LE(t.num_rows(), plant.size() - 1 - placed_by_rule);
  double total = 0.0;
  for (size_t i = 0; i < d.y.size(); ++i) total += d.y[i] * d.weights[i];
  EXPECT_NEAR(total, measured_length * 100.0, 1e-6 * total);
  auto m = CreateModel("quadratic");
  FitSummary s;
  ASSERT_TRUE(FitCurve(*m, d, FitOptions(), &s).ok());
  ASSERT_TRUE(s.converged) << s.message;
  // Oracle: closed-form weighted least squares on the extracted table.
  const int n = static_cast<int>(d.y.size());
  Eigen::MatrixXd a(n, 3);
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) {
    const double w = std::sqrt(d.weights[i]);
    a.row(i) << w * d.x[i] * d.x[i], w * d.x[i], w;
    b[i] = w * d.y[i];
  }
  const Eigen::Vector3d c = a.householderQr().solve(b);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(s.parameters[k], c[k], 1e-9 * std::abs(c[k]));
  std::cout << std::setprecision(17) << "agraf n=" << s.n
            << " p1=" << s.parameters[0] << " p2=" << s.parameters[1]
            << " p3=" << s.parameters[2] << "\n";
  std::cout << s.FullReport();
  // Recorded values (agraf.mtg, measured segments weighted by their
  // internode count); see the report printed above.
  EXPECT_EQ(s.n, kAgrafN);
  EXPECT_NEAR(s.parameters[0], kAgrafP1, 1e-4 * std::abs(kAgrafP1));
  EXPECT_NEAR(s.parameters[1], kAgrafP2, 1e-4 * std::abs(kAgrafP2));
  EXPECT_NEAR(s.parameters[2], kAgrafP3, 1e-4 * std::abs(kAgrafP3));
}

}  // namespace
}  // namespace plantkit
