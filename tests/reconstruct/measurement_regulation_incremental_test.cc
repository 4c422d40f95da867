// The regulation edits its graph in place (splits, undo by inverse edits):
// whatever the order of presses and undos, the plant and every outcome equal
// those of a fresh regulation fed the presses still in effect.
#include <gtest/gtest.h>

#include <random>

#include "plantkit/data_formats/plant_graph_json.h"
#include "plantkit/reconstruct/measurement_regulation.h"

namespace plantkit {
namespace {

// Presses of a random plant digitized by the regulation [m]: branches
// inserted on random internodes (often mid-internode, so they split it,
// sometimes exactly on a node, so ties happen), repeated tip presses.
std::vector<Eigen::Vector3d> RandomSession(std::mt19937& rng, int nodes) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<std::vector<Eigen::Vector3d>> axes;
  std::vector<Eigen::Vector3d> presses;
  std::vector<Eigen::Vector3d> trunk{Eigen::Vector3d::Zero()};
  for (int k = 0; k < 6; ++k) {
    trunk.push_back(trunk.back() + Eigen::Vector3d(0.01 * u(rng), 0.01 * u(rng),
                                                   0.08 + 0.03 * u(rng)));
  }
  presses = trunk;
  presses.push_back(trunk.back() + Eigen::Vector3d(0, 0, 0.001));
  axes.push_back(trunk);
  int count = static_cast<int>(trunk.size());
  while (count < nodes) {
    const auto& poly = axes[rng() % axes.size()];
    const size_t k = rng() % (poly.size() - 1);
    const double choices[] = {0.0, 1.0, 0.3, 0.5, 0.7, 0.05};
    const double t = choices[rng() % 6];
    const Eigen::Vector3d foot = poly[k] + t * (poly[k + 1] - poly[k]);
    const Eigen::Vector3d insertion =
        rng() % 4 == 0 ? foot
                       : foot + 0.003 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    if ((insertion - presses.back()).norm() < 0.01) continue;
    presses.push_back(insertion);
    Eigen::Vector3d dir(u(rng), u(rng), 0.5 + 0.5 * u(rng));
    dir.normalize();
    std::vector<Eigen::Vector3d> branch{foot};
    const int m = 1 + static_cast<int>(rng() % 5);
    for (int j = 0; j < m; ++j) {
      branch.push_back(branch.back() + (0.03 + 0.02 * u(rng)) * dir +
                       0.004 * Eigen::Vector3d(u(rng), u(rng), u(rng)));
      presses.push_back(branch.back());
    }
    presses.push_back(branch.back() + Eigen::Vector3d(0, 0, 0.001));
    if (rng() % 5 == 0)
      presses.push_back(branch.back() + Eigen::Vector3d(0, 0, 0.002));
    axes.push_back(branch);
    count += m + 1;
  }
  return presses;
}

std::string Json(const MeasurementRegulation& r) {
  std::string text;
  const Status s = PlantGraphToJson(r.FinishedGraph(), &text, -1);
  EXPECT_TRUE(s.ok()) << s.message();
  return text;
}

TEST(MeasurementRegulationIncremental, UndoAndSplitsEqualAFreshReplay) {
  for (unsigned seed = 1; seed <= 12; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937 rng(seed);
    const std::vector<Eigen::Vector3d> session = RandomSession(rng, 120);
    MeasurementRegulation live;
    std::vector<Eigen::Vector3d> in_effect;
    int splits = 0;
    for (size_t i = 0; i < session.size(); ++i) {
      PressOutcome outcome;
      const Status s = live.AddPoint(session[i], 0, &outcome);
      ASSERT_TRUE(s.ok()) << i << ": " << s.message();
      in_effect.push_back(session[i]);
      splits += outcome.split_node >= 0;
      // The same press on a fresh regulation fed what is in effect.
      MeasurementRegulation fresh;
      PressOutcome expected;
      for (size_t k = 0; k < in_effect.size(); ++k) {
        ASSERT_TRUE(fresh.AddPoint(in_effect[k], 0, &expected).ok());
      }
      ASSERT_EQ(outcome.ToString(), expected.ToString()) << i;
      ASSERT_EQ(outcome.kind, expected.kind);
      ASSERT_EQ(outcome.split_from, expected.split_from);
      ASSERT_EQ(outcome.bearing_node, expected.bearing_node);
      ASSERT_EQ(live.state(), fresh.state());
      if (i % 7 == 0) {
        ASSERT_EQ(Json(live), Json(fresh)) << i;
      }
      // Undo one or two presses now and then, then press them again.
      if (rng() % 6 == 0) {
        const int n = 1 + static_cast<int>(rng() % 3);
        for (int k = 0; k < n && !in_effect.empty(); ++k) {
          ASSERT_TRUE(live.Undo().ok());
          in_effect.pop_back();
        }
        MeasurementRegulation replay;
        for (const Eigen::Vector3d& p : in_effect) {
          ASSERT_TRUE(replay.AddPoint(p, 0, nullptr).ok());
        }
        ASSERT_EQ(Json(live), Json(replay)) << "after undo at " << i;
        ASSERT_EQ(live.state(), replay.state());
        // In effect is a prefix of the session: press the rest again (the
        // unsigned wrap for an empty prefix makes the next press number 0).
        i = in_effect.size() - 1;
      }
    }
    EXPECT_GT(splits, 0);
  }
}

// Moving the finished graph out of a done regulation gives the graph a copy
// gives, and leaves the regulation reset.
TEST(MeasurementRegulationIncremental, MovedFinishedGraphEqualsTheCopy) {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937 rng(seed);
    MeasurementRegulation r;
    for (const Eigen::Vector3d& p : RandomSession(rng, 200)) {
      ASSERT_TRUE(r.AddPoint(p, 0, nullptr).ok());
    }
    const PlantGraph copy = r.FinishedGraph();
    const PlantGraph moved = std::move(r).FinishedGraph();
    std::string difference;
    EXPECT_TRUE(moved.SameAs(copy, &difference)) << difference;
    EXPECT_EQ(r.num_presses(), 0);
    EXPECT_EQ(r.graph().size(), 0);
    EXPECT_EQ(r.state(), MeasurementRegulation::State::kExpectFirstPoint);
  }
}

}  // namespace
}  // namespace plantkit
