// Fits on real measurements: the 'Fuji' apple leaf table (vmapplet) and the
// digitized 'Braeburn' apple tree agraf.mtg (OpenAlea).
#include <gtest/gtest.h>

#include <Eigen/Dense>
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

// agraf.mtg fit recorded from this test's run on 2026-12-13 (printed as
// "agraf n=..."); they depend on the PlantFrame interpolation of
// reconstruct/plant_from_mtg.h, hence the 1e-4 relative tolerance below.
constexpr int kAgrafN = 2937;
constexpr double kAgrafP1 = -0.00024400949452280538;
constexpr double kAgrafP2 = 0.033924999073846947;
constexpr double kAgrafP3 = 0.98297174464653903;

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
  ASSERT_TRUE(FitDataFromTable(t, "rank", "internode_length_cm", "", &d).ok());
  // Every internode of the tree is a row; their lengths add up to the tree.
  EXPECT_EQ(t.num_rows(), plant.size() - 1);
  double total = 0.0;
  for (double v : d.y) total += v;
  EXPECT_NEAR(total, plant.TotalLength() * 100.0, 1e-6 * total);
  auto m = CreateModel("quadratic");
  FitSummary s;
  ASSERT_TRUE(FitCurve(*m, d, FitOptions(), &s).ok());
  ASSERT_TRUE(s.converged) << s.message;
  // Oracle: closed-form least squares on the extracted table.
  const int n = static_cast<int>(d.y.size());
  Eigen::MatrixXd a(n, 3);
  for (int i = 0; i < n; ++i) a.row(i) << d.x[i] * d.x[i], d.x[i], 1.0;
  const Eigen::Vector3d c =
      a.householderQr().solve(Eigen::Map<const Eigen::VectorXd>(d.y.data(), n));
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(s.parameters[k], c[k], 1e-9 * std::abs(c[k]));
  std::cout << std::setprecision(17) << "agraf n=" << s.n
            << " p1=" << s.parameters[0] << " p2=" << s.parameters[1]
            << " p3=" << s.parameters[2] << "\n";
  std::cout << s.FullReport();
  // Recorded values (agraf.mtg with the PlantFrame interpolation of
  // reconstruct/plant_from_mtg.h); see the report printed above.
  EXPECT_EQ(s.n, kAgrafN);
  EXPECT_NEAR(s.parameters[0], kAgrafP1, 1e-4 * std::abs(kAgrafP1));
  EXPECT_NEAR(s.parameters[1], kAgrafP2, 1e-4 * std::abs(kAgrafP2));
  EXPECT_NEAR(s.parameters[2], kAgrafP3, 1e-4 * std::abs(kAgrafP3));
}

}  // namespace
}  // namespace plantkit
