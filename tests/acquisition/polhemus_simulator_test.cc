#include "plantkit/acquisition/polhemus_simulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace plantkit {
namespace {

std::vector<PolhemusFrame> Parse(const PolhemusStreamOptions& o,
                                 const std::string& bytes) {
  PolhemusStreamParser p(o);
  p.Append(bytes);
  std::vector<PolhemusFrame> out;
  PolhemusFrame f;
  while (p.Next(&f)) out.push_back(f);
  EXPECT_EQ(p.stats().bytes_discarded, 0);
  return out;
}

PolhemusSimulatorOptions Exact() {
  PolhemusSimulatorOptions o;
  o.bias_rms_m = 0;
  o.jitter_per_m = 0;
  o.orientation_bias_rms_deg = 0;
  return o;
}

TEST(PolhemusSimulatorTest, FactoryDefaultsAndPWithoutCr) {
  PolhemusSimulator sim(Exact());
  EXPECT_EQ(sim.units(), PolhemusUnits::kInches);
  EXPECT_EQ(sim.format(), PolhemusFormat::kAscii);
  EXPECT_EQ(sim.stylus_mode(), StylusMode::kMarker);
  const std::string out = sim.HandleInput("P", 0.0);  // no CR needed
  // Two stations, default O*,2,4,1: two 60-byte records.
  ASSERT_EQ(out.size(), 120u);
  auto frames = Parse(PolhemusStreamOptions(), out);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].record.station, 1);
  EXPECT_EQ(frames[1].record.station, 2);
}

TEST(PolhemusSimulatorTest, CommandGrammarCaseInsensitiveSilentSetsQueries) {
  PolhemusSimulator sim(Exact());
  EXPECT_EQ(sim.HandleInput("u1\r", 0), "");  // set commands are silent
  EXPECT_EQ(sim.units(), PolhemusUnits::kCentimetres);
  EXPECT_EQ(sim.HandleInput("o*,2,7,10,1\rh*,1,0,0\rl1,1\r", 0), "");
  EXPECT_EQ(sim.output_list(), (std::vector<int>{2, 7, 10, 1}));
  EXPECT_EQ(sim.stylus_mode(), StylusMode::kPoint);
  EXPECT_EQ(sim.HandleInput("F\r", 0), "00F  0\r\n");
  EXPECT_EQ(sim.HandleInput("L1\r", 0), "01L  1\r\n");
  auto frames = Parse(PolhemusStreamOptions(), sim.HandleInput("\x15"
                                                               "0\r",
                                                               0));
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].reply.command, 'u');
  EXPECT_EQ(frames[0].reply.body, "00030003");
  frames = Parse(PolhemusStreamOptions(), sim.HandleInput("\x16\r", 0));
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].reply.command, 'v');
  EXPECT_NE(frames[0].reply.body.find("PATRIOT"), std::string::npos);
  EXPECT_EQ(sim.HandleInput("f1\r", 0), "");
  EXPECT_EQ(sim.format(), PolhemusFormat::kBinary);
  // Binary ^U0: 8-byte header, command 21, 32-bit bitmap.
  const std::string u = sim.HandleInput(
      "\x15"
      "0\r",
      0);
  ASSERT_EQ(u.size(), 12u);
  EXPECT_EQ(u.substr(0, 2), "PA");
  EXPECT_EQ(u[3], 0x15);
  EXPECT_EQ(static_cast<uint8_t>(u[8]), 0x03);
  EXPECT_EQ(static_cast<uint8_t>(u[10]), 0x03);
  EXPECT_NE(sim.HandleInput("K\r", 0), "");  // unknown: an error message
}

TEST(PolhemusSimulatorTest, SourceFrameIsZDownInInches) {
  PolhemusSimulatorOptions o = Exact();
  o.stations = 1;
  o.plant_origin_m = Eigen::Vector3d(0.5, 0.1, -0.3);
  o.presses = {Eigen::Vector3d(0.0, 0.0, 0.2)};
  PolhemusSimulator sim(o);
  sim.HandleInput("L1,1\r", 0.0);
  const std::string out = sim.Tick(1.0);  // quiet for > start_delay: press
  auto frames = Parse(PolhemusStreamOptions(), out);
  ASSERT_EQ(frames.size(), 1u);
  // Z up (0.5, 0.1, -0.1) m -> source (0.5, -0.1, +0.1) m -> inches.
  const Eigen::Vector3d want = Eigen::Vector3d(0.5, -0.1, 0.1) / 0.0254;
  EXPECT_LT((*frames[0].record.position - want).norm(), 0.002);
}

TEST(PolhemusSimulatorTest, HemisphereFolding) {
  PolhemusSimulatorOptions o = Exact();
  o.stations = 1;
  o.plant_origin_m = Eigen::Vector3d(-0.5, 0.2, 0.0);  // behind the source
  o.presses = {Eigen::Vector3d::Zero()};
  PolhemusSimulator sim(o);
  sim.HandleInput("L1,1\rU1\r", 0.0);
  auto frames = Parse(PolhemusStreamOptions(), sim.Tick(1.0));
  ASSERT_EQ(frames.size(), 1u);
  // Reported as if X never went negative (+X hemisphere): mirrored.
  EXPECT_NEAR(frames[0].record.position->x(), 50.0, 0.01);
  EXPECT_NEAR(frames[0].record.position->y(), 20.0, 0.01);
}

TEST(PolhemusSimulatorTest, BiasIsRepeatableWithSpecRms) {
  PolhemusSimulator sim{PolhemusSimulatorOptions()};
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  double sum = 0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p(0.6 + u(rng), u(rng), u(rng));
    const Eigen::Vector3d b = sim.Bias(p);
    EXPECT_EQ(b, sim.Bias(p));
    sum += b.squaredNorm();
  }
  const double rms_mm = std::sqrt(sum / n) * 1e3;
  EXPECT_GT(rms_mm, 1.0);
  EXPECT_LT(rms_mm, 2.0);
  // Beyond the specified range the error grows.
  EXPECT_GT(sim.Bias(Eigen::Vector3d(3.0, 0, 0)).norm() +
                sim.Bias(Eigen::Vector3d(3.0, 0.3, 0)).norm(),
            0.004);
}

TEST(PolhemusSimulatorTest, ContinuousOutputAt60HzTwoStations) {
  PolhemusSimulator sim{PolhemusSimulatorOptions()};
  sim.HandleInput("C\r", 0.0);
  std::string out;
  for (int ms = 0; ms <= 1000; ms += 7) out += sim.Tick(ms / 1000.0);
  auto frames = Parse(PolhemusStreamOptions(), out);
  int s1 = 0, s2 = 0;
  for (auto& f : frames) (f.record.station == 1 ? s1 : s2)++;
  EXPECT_NEAR(s1, 61, 1);
  EXPECT_EQ(s1, s2);
  sim.HandleInput("P", 1.0);  // P stops continuous mode
  EXPECT_FALSE(sim.continuous());
}

TEST(PolhemusSimulatorTest, MarkerModeHoldsTheStylusFlag) {
  PolhemusSimulatorOptions o;
  o.stations = 1;
  o.presses = {Eigen::Vector3d(0, 0, 0.1)};
  PolhemusSimulator sim(o);
  sim.HandleInput("O*,2,10,1\rC\r", 0.0);
  PolhemusStreamOptions so;
  so.items = {2, 10, 1};
  std::string out;
  for (int ms = 0; ms <= 1500; ms += 5) out += sim.Tick(ms / 1000.0);
  auto frames = Parse(so, out);
  int down = 0, edges = 0, prev = 0;
  for (auto& f : frames) {
    down += *f.record.stylus;
    edges += (*f.record.stylus == 1 && prev == 0);
    prev = *f.record.stylus;
  }
  EXPECT_EQ(edges, 1);
  EXPECT_NEAR(down, 15, 1);  // 0.25 s at 60 Hz
  EXPECT_TRUE(sim.script_done());
}

TEST(PolhemusSimulatorTest, DroppedPressIsReported) {
  PolhemusSimulatorOptions o = Exact();
  o.stations = 1;
  o.drop_probability = 1.0;
  o.presses = {Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 0.1)};
  PolhemusSimulator sim(o);
  sim.HandleInput("L1,1\r", 0.0);
  std::string out;
  for (int ms = 0; ms <= 2000; ms += 10) out += sim.Tick(ms / 1000.0);
  EXPECT_EQ(out, "");
  ASSERT_EQ(sim.summary().fates.size(), 2u);
  EXPECT_EQ(sim.summary().fates[1].second, PressFate::kDropped);
}

TEST(PolhemusSimulatorTest, OptionsNameTheBadField) {
  PolhemusSimulatorOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error));
  o.drop_probability = 2.0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("drop_probability"), std::string::npos);
}

}  // namespace
}  // namespace plantkit
