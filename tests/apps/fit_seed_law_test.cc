// End-to-end: plantkit fit --model exp-decay on leaf inclinations with an
// apple species file shows the seed's apple law beside the fitted one in the
// report; with a species of another name it does not.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "common/test_util.h"

namespace plantkit {
namespace {

using testing::PlantkitExecutable;
using testing::RunCommand;
using testing::TempDir;

std::string Slurp(const std::string& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string WriteLeaves(const std::string& dir) {
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 2.0);
  std::ofstream out(dir + "/leaves.csv");
  out << "shoot,rank,leaf_inclination_deg\n";
  for (int s = 0; s < 25; ++s) {
    for (int rank = 1; rank <= 8; ++rank) {
      out << s << "," << rank << ","
          << 116.7 * std::exp(-rank / 1.525) - 29.11 + noise(rng) << "\n";
    }
  }
  return dir + "/leaves.csv";
}

TEST(FitCommandTest, AppleSpeciesReportShowsTheSeedLeafLaw) {
  const std::string dir = TempDir("fit_seed_law");
  const std::string csv = WriteLeaves(dir);
  // A species file that does not exist yet starts from the seed's apple.
  auto r = RunCommand(PlantkitExecutable() + " fit " + csv + " -o " + dir +
                      "/fit.json --model exp-decay --x rank --y "
                      "leaf_inclination_deg --species " +
                      dir + "/apple.json --report " + dir + "/apple.html 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string html = Slurp(dir + "/apple.html");
  EXPECT_NE(html.find("seed apple law: LI = 116.7 exp(-LP / 1.525) - 29.11"),
            std::string::npos);
  EXPECT_NE(html.find("<polyline class=\"ref\""), std::string::npos);

  // The same fit for a grapevine: no apple law in its report.
  {
    std::ofstream vine(dir + "/vine.json");
    vine << "{\"format\": \"plantkit-species\", \"version\": 1, "
            "\"name\": \"Vitis vinifera\"}\n";
  }
  r = RunCommand(PlantkitExecutable() + " fit " + csv + " -o " + dir +
                 "/fit2.json --model exp-decay --x rank --y "
                 "leaf_inclination_deg --species " +
                 dir + "/vine.json --report " + dir + "/vine.html 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string vine_html = Slurp(dir + "/vine.html");
  EXPECT_EQ(vine_html.find("seed apple law"), std::string::npos);
  EXPECT_EQ(vine_html.find("<polyline class=\"ref\""), std::string::npos);
}

}  // namespace
}  // namespace plantkit
