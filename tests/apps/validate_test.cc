// End-to-end: plantkit validate against the hand-computed vector of the
// reference notes (fitting.md 1.3): the seed's apple law as the "fit".
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "common/test_util.h"

namespace plantkit {
namespace {

using testing::PlantkitExecutable;
using testing::RunCommand;
using testing::TempDir;

void WriteSeedFit(const std::string& path) {
  std::ofstream(path) << R"({"model": "quadratic", "x": "rank", "y": "length",
    "params": {"p1": -0.06, "p2": 0.821, "p3": 3.707}, "converged": true})";
}

void WriteObserved(const std::string& path) {
  std::ofstream out(path);
  out << "rank,length\n";
  const double o[] = {4.3, 5.1, 5.6, 6.4, 6.5, 6.9, 6.6, 6.8, 6.1, 5.8};
  for (int i = 0; i < 10; ++i) out << i + 1 << "," << o[i] << "\n";
}

TEST(ValidateCommandTest, JsonMatchesHandComputedVector) {
  const std::string dir = TempDir("validate_cmd");
  WriteSeedFit(dir + "/fit.json");
  WriteObserved(dir + "/obs.csv");
  const auto r = RunCommand(PlantkitExecutable() + " validate --fit " + dir +
                            "/fit.json " + dir + "/obs.csv --json 2>/dev/null");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  const double kTol = 1e-10;
  EXPECT_EQ(j["n"], 10);
  EXPECT_NEAR(j["bias"].get<double>(), -0.0975, kTol);
  EXPECT_NEAR(j["msd"].get<double>(), 0.0555845, kTol);
  EXPECT_NEAR(j["rmsd"].get<double>(), 0.2357636528, kTol);
  EXPECT_NEAR(j["rrmse"].get<double>(), 3.9228561204, kTol);
  EXPECT_NEAR(j["spe"].get<double>(), 0.555845, kTol);
  EXPECT_NEAR(j["mae"].get<double>(), 0.1895, kTol);
  EXPECT_NEAR(j["ef"].get<double>(), 0.9093090227, kTol);
  EXPECT_NEAR(j["d"].get<double>(), 0.9721671767, kTol);
  EXPECT_NEAR(j["r"].get<double>(), 0.9755071993, kTol);
  EXPECT_NEAR(j["r2"].get<double>(), 0.9516142960, kTol);
  EXPECT_NEAR(j["sb"].get<double>(), 0.00950625, kTol);
  EXPECT_NEAR(j["sdsd"].get<double>(), 0.0217048920, kTol);
  EXPECT_NEAR(j["lcs"].get<double>(), 0.0243733580, kTol);
  EXPECT_NEAR(j["nu"].get<double>(), 0.0164226520, kTol);
  EXPECT_NEAR(j["lc"].get<double>(), 0.0296555980, kTol);
}

TEST(ValidateCommandTest, TextReportAndCrossValidation) {
  const std::string dir = TempDir("validate_cv");
  WriteSeedFit(dir + "/fit.json");
  WriteObserved(dir + "/obs.csv");
  auto r = RunCommand(PlantkitExecutable() + " validate --fit " + dir +
                      "/fit.json " + dir + "/obs.csv --cv 5");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("mean(P - O)"), std::string::npos);
  EXPECT_NE(r.output.find("Kobayashi"), std::string::npos);
  EXPECT_NE(r.output.find("5-fold"), std::string::npos);
  r = RunCommand(PlantkitExecutable() + " validate --fit " + dir +
                 "/fit.json " + dir + "/obs.csv --cv 5 --json 2>/dev/null");
  ASSERT_EQ(r.exit_code, 0);
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["cross_validation"]["n"], 10);
}

TEST(ValidateCommandTest, BadInput) {
  const std::string dir = TempDir("validate_bad");
  WriteObserved(dir + "/obs.csv");
  std::ofstream(dir + "/unknown.json")
      << R"({"model": "cubic", "params": {"a": 1}, "converged": true})";
  std::ofstream(dir + "/failed.json")
      << R"({"model": "quadratic", "params": {"p1": 1, "p2": 1, "p3": 1}, "converged": false})";
  WriteSeedFit(dir + "/fit.json");
  for (const auto& [args, message] :
       std::vector<std::pair<std::string, std::string>>{
           {"--fit " + dir + "/unknown.json " + dir + "/obs.csv",
            "unknown model 'cubic'"},
           {"--fit " + dir + "/failed.json " + dir + "/obs.csv",
            "did not converge"},
           {"--fit " + dir + "/fit.json " + dir + "/obs.csv --y width",
            "no column 'width'"},
           {"--fit " + dir + "/fit.json " + dir + "/obs.csv --cv 1",
            "K must be >= 2"}}) {
    const auto r =
        RunCommand(PlantkitExecutable() + " validate " + args + " 2>&1");
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
  }
}

}  // namespace
}  // namespace plantkit
