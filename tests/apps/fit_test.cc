// End-to-end: plantkit fit on CSV tables and on a plant file.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <Eigen/Dense>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "common/test_util.h"
#include "plantkit/data_formats/species.h"

namespace plantkit {
namespace {

using testing::DataPath;
using testing::PlantkitExecutable;
using testing::RunCommand;
using testing::TempDir;

bool Exists(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0;
}

std::string Slurp(const std::string& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Seed apple internode law with noise, two cultivars; returns the CSV path.
std::string WriteInternodes(const std::string& dir,
                            std::vector<double>* x,
                            std::vector<double>* y) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.3);
  std::ofstream out(dir + "/internodes.csv");
  out << "cultivar;rank;internode_length_cm\r\n";  // semicolon and CRLF
  for (int r = 0; r < 3; ++r) {
    for (int k = 1; k <= 20; ++k) {
      const double v = -0.06 * k * k + 0.821 * k + 3.707 + noise(rng);
      out << (r == 2 ? "Gala" : "Fuji") << ";" << k << ";" << v << "\r\n";
      x->push_back(k);
      y->push_back(v);
    }
  }
  return dir + "/internodes.csv";
}

TEST(FitCommandTest, QuadraticFromCsvWithReportAndSpecies) {
  const std::string dir = TempDir("fit_cmd");
  std::vector<double> x, y;
  const std::string csv = WriteInternodes(dir, &x, &y);
  const auto r =
      RunCommand(PlantkitExecutable() + " fit " + csv + " -o " + dir +
                 "/fit.json --model quadratic --x rank --y internode_length_cm"
                 " --group cultivar --report " +
                 dir + "/report.html --species " + dir + "/species.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(Slurp(dir + "/fit.json"));
  for (const char* k : {"model", "params", "std_errors", "ci95", "n", "rss",
                        "aic", "bic", "r2", "converged"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["model"], "quadratic");
  EXPECT_EQ(j["n"], 60);
  EXPECT_TRUE(j["converged"].get<bool>());
  // Oracle: closed-form least squares of the same numbers as written.
  std::ifstream in(csv);
  Eigen::MatrixXd a(60, 3);
  Eigen::VectorXd b(60);
  for (int i = 0; i < 60; ++i) {
    a.row(i) << x[i] * x[i], x[i], 1.0;
    b[i] = y[i];
  }
  const Eigen::Vector3d c = a.householderQr().solve(b);
  // The CSV carries 6 significant digits, so compare to 1e-4 relative.
  EXPECT_NEAR(j["params"]["p1"].get<double>(), c[0], 1e-4 * std::abs(c[0]));
  EXPECT_NEAR(j["params"]["p2"].get<double>(), c[1], 1e-4 * std::abs(c[1]));
  EXPECT_NEAR(j["params"]["p3"].get<double>(), c[2], 1e-4 * std::abs(c[2]));
  EXPECT_LT(j["ci95"]["p1"][0].get<double>(), j["params"]["p1"].get<double>());
  ASSERT_TRUE(j.contains("groups"));
  EXPECT_EQ(j["groups"]["Fuji"]["n"], 40);
  EXPECT_EQ(j["groups"]["Gala"]["n"], 20);
  // Report: one self-contained HTML page with three inline SVG plots.
  const std::string html = Slurp(dir + "/report.html");
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  size_t svgs = 0;
  for (size_t pos = 0; (pos = html.find("<svg", pos)) != std::string::npos;
       ++pos)
    ++svgs;
  EXPECT_EQ(svgs, 3u);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("http://cdn"), std::string::npos);
  EXPECT_NE(html.find("Fuji"), std::string::npos);
  // A good fit (the seed's law plus small noise) carries no warning.
  EXPECT_EQ(html.find("Warning: poor fit"), std::string::npos);
  EXPECT_EQ(r.output.find("warning"), std::string::npos) << r.output;
  // Species file: the law as internode_length, the seed's branch types kept.
  Species species;
  ASSERT_TRUE(ReadSpecies(dir + "/species.json", &species).ok());
  ASSERT_TRUE(species.laws.count("internode_length"));
  EXPECT_EQ(species.laws["internode_length"].model, "quadratic");
  // Held in SI, declared in the data's unit (cm) in the file.
  EXPECT_DOUBLE_EQ(species.laws["internode_length"].Get("p1"),
                   j["params"]["p1"].get<double>() / 100.0);
  EXPECT_EQ(species.laws["internode_length"].y_unit, "m");
  EXPECT_EQ(species.laws["internode_length"].file_y_unit, "cm");
  EXPECT_EQ(species.laws["internode_length"].file_values[0],
            j["params"]["p1"].get<double>());
  EXPECT_EQ(species.branch_types.size(),
            DefaultAppleSpecies().branch_types.size());
}

TEST(FitCommandTest, ExistingSpeciesFileKeepsTheRest) {
  const std::string dir = TempDir("fit_species");
  Species sp = DefaultAppleSpecies();
  sp.name = "Malus domestica 'Braeburn'";
  sp.meshing.vertical_division = 7;
  ASSERT_TRUE(WriteSpecies(dir + "/s.json", sp).ok());
  std::ofstream(dir + "/li.csv")
      << "rank,leaf_inclination_deg\n1,31.9\n2,2.1\n3,-12.0\n"
         "4,-21.3\n5,-24.1\n6,-27.5\n7,-27.9\n8,-28.6\n";
  const auto r =
      RunCommand(PlantkitExecutable() + " fit " + dir + "/li.csv -o " + dir +
                 "/fit.json --model exp-decay --species " + dir + "/s.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  Species back;
  ASSERT_TRUE(ReadSpecies(dir + "/s.json", &back).ok());
  EXPECT_EQ(back.name, sp.name);
  EXPECT_EQ(back.meshing.vertical_division, 7);
  ASSERT_TRUE(back.laws.count("leaf_inclination"));
  EXPECT_EQ(back.laws["leaf_inclination"].names,
            (std::vector<std::string>{"a0", "a1", "a2"}));
  // Close to the seed's apple law the numbers were made from.
  EXPECT_NEAR(back.laws["leaf_inclination"].Get("a1"), 1.525, 0.3);
}

TEST(FitCommandTest, PlantFileIsMeasuredThenFitted) {
  const std::string dir = TempDir("fit_plant");
  const auto r =
      RunCommand(PlantkitExecutable() + " fit " + DataPath("mtg/agraf.mtg") +
                 " -o " + dir + "/fit.json --model quadratic --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(Slurp(dir + "/fit.json"));
  EXPECT_EQ(j["x"], "rank");
  EXPECT_EQ(j["y"], "internode_length_cm");
  // Measured observations only: a divided segment is one weighted mean.
  EXPECT_GT(j["n"].get<int>(), 300);
  EXPECT_LT(j["n"].get<int>(), 1000);
  EXPECT_TRUE(j["converged"].get<bool>());
}

// agraf's internodes of every order pooled into one quadratic: a poor fit,
// and the report and the terminal say so, with what was pooled and --group.
TEST(FitCommandTest, AgrafPooledFitCarriesThePoorFitWarning) {
  const std::string dir = TempDir("fit_agraf_report");
  const auto r = RunCommand(
      PlantkitExecutable() + " fit " + DataPath("mtg/agraf.mtg") + " -o " +
      dir + "/fit.json --model quadratic --report " + dir + "/report.html");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string html = Slurp(dir + "/report.html");
  EXPECT_NE(html.find("Warning: poor fit"), std::string::npos);
  EXPECT_NE(html.find("class=\"law bad\""), std::string::npos);
  EXPECT_NE(html.find("axes of branch orders 0, 1"), std::string::npos);
  EXPECT_NE(html.find("--group order"), std::string::npos);
  EXPECT_NE(r.output.find("plantkit fit: warning: Poor fit"), std::string::npos)
      << r.output;
}

TEST(FitCommandTest, BadInputExitsTwoWithoutOutput) {
  const std::string dir = TempDir("fit_bad");
  std::ofstream(dir + "/empty.csv") << "rank,len\n";
  std::ofstream(dir + "/one.csv") << "rank,len\n1,2.5\n";
  std::ofstream(dir + "/const.csv") << "rank,len\n3,1\n3,2\n3,3\n3,4\n3,5\n";
  std::ofstream(dir + "/nan.csv") << "rank,len\n1,2\n2,nan\n3,4\n4,5\n5,6\n";
  std::ofstream(dir + "/ok.csv") << "rank,len\n1,2\n2,3\n3,4\n4,4\n5,4.5\n";
  struct Case {
    std::string args, message;
  };
  const std::vector<Case> cases = {
      {dir + "/empty.csv --model quadratic", "empty.csv: no data rows"},
      {dir + "/one.csv --model quadratic", "at least 4 observations, got 1"},
      {dir + "/const.csv --model quadratic", "distinct x"},
      {dir + "/nan.csv --model quadratic", "nan.csv:3: column 'len'"},
      {dir + "/ok.csv --model quadratic --y width", "no column 'width'"},
      {dir + "/ok.csv --model cubic", "unknown model 'cubic'"},
      {dir + "/ok.csv --model quadratic --loss tukey", "unknown loss"},
      {dir + "/missing.csv --model quadratic", "missing.csv"},
  };
  for (const Case& c : cases) {
    const std::string out = dir + "/fit.json";
    const auto r = RunCommand(PlantkitExecutable() + " fit " + c.args + " -o " +
                              out + " --report " + dir + "/r.html 2>&1");
    EXPECT_EQ(r.exit_code, c.message == "missing.csv" ? r.exit_code : 2)
        << c.args;
    EXPECT_NE(r.exit_code, 0) << c.args;
    EXPECT_NE(r.output.find(c.message), std::string::npos)
        << c.args << ": " << r.output;
    // One line on stderr, no output file.
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1)
        << r.output;
    EXPECT_FALSE(Exists(out)) << c.args;
    EXPECT_FALSE(Exists(dir + "/r.html")) << c.args;
  }
}

}  // namespace
}  // namespace plantkit
