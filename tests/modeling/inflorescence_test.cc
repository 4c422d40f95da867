#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "common/test_util.h"
#include "plantkit/data_formats/scene_io.h"
#include "plantkit/modeling/inflorescence/inflorescence_model.h"
#include "plantkit/modeling/inflorescence/inflorescence_pattern.h"
#include "plantkit/modeling/inflorescence/inflorescence_spec.h"

namespace plantkit {
namespace inflorescence {
namespace {

InflorescencePattern Preset(const std::string& name) {
  InflorescencePattern p;
  EXPECT_TRUE(InflorescencePreset(name, &p)) << name;
  return p;
}

// Smallest singular value of the centred points over the largest: 0 when
// planar.
double Flatness(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) mean += p;
  mean /= points.size();
  Eigen::MatrixXd m(points.size(), 3);
  for (size_t i = 0; i < points.size(); ++i)
    m.row(i) = (points[i] - mean).transpose();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(m);
  return svd.singularValues()(2) / svd.singularValues()(0);
}

std::vector<Eigen::Vector3d> FlowerPositions(
    const InflorescenceLayout& layout) {
  std::vector<Eigen::Vector3d> p;
  for (const FlowerPlacement& f : layout.flowers) p.push_back(f.position);
  return p;
}

TEST(Inflorescence, FibonacciDivergenceAngles) {
  const double expected[] = {180.0,    120.0,    144.0,    135.0,
                             138.4615, 137.1429, 137.6471, 137.4545};
  for (int n = 1; n <= 8; ++n)
    EXPECT_NEAR(FibonacciDivergenceDeg(n), expected[n - 1], 1e-4) << n;
  EXPECT_NEAR(FibonacciDivergenceDeg(40), kGoldenAngleDeg, 1e-9);
  EXPECT_THROW(FibonacciDivergenceDeg(0), std::invalid_argument);
}

TEST(Inflorescence, SuccessiveRacemeFlowersRotateByTheDivergence) {
  for (double divergence :
       {kGoldenAngleDeg, 180.0, FibonacciDivergenceDeg(3)}) {
    InflorescencePattern p = Preset("raceme");
    p.levels[0].divergence_deg = divergence;
    const InflorescenceLayout layout = LayoutInflorescence(p);
    ASSERT_EQ(layout.flowers.size(), 12u);
    // The axis is +Z: a flower's azimuth is the angle of its position in XY.
    for (size_t i = 1; i < layout.flowers.size(); ++i) {
      const Eigen::Vector3d a = layout.flowers[i - 1].position,
                            b = layout.flowers[i].position;
      const double step = std::atan2(b.y(), b.x()) - std::atan2(a.y(), a.x());
      EXPECT_NEAR(std::remainder(step - divergence * M_PI / 180.0, 2 * M_PI),
                  0.0, 1e-9)
          << i;
    }
  }
}

TEST(Inflorescence, CorymbFlowersEndLevel) {
  for (const char* name : {"corymb"}) {
    const InflorescencePattern p = Preset(name);
    const InflorescenceLayout layout = LayoutInflorescence(p);
    double lo = 1e9, hi = -1e9;
    for (const FlowerPlacement& f : layout.flowers)
      lo = std::min(lo, f.position.z()), hi = std::max(hi, f.position.z());
    EXPECT_LE(hi - lo, 0.01 * hi) << name;
    // A raceme with the same parameters is not level.
    InflorescencePattern raceme = p;
    raceme.levels[0].level_tops = false;
    const InflorescenceLayout r = LayoutInflorescence(raceme);
    lo = 1e9, hi = -1e9;
    for (const FlowerPlacement& f : r.flowers)
      lo = std::min(lo, f.position.z()), hi = std::max(hi, f.position.z());
    EXPECT_GT(hi - lo, 0.1 * hi);
  }
}

TEST(Inflorescence, CymeFlowerCountsFollowTheirRecursion) {
  for (int depth = 0; depth <= 5; ++depth) {
    InflorescencePattern p = Preset("dichasium");
    p.levels[0].depth = depth;
    EXPECT_EQ(static_cast<int>(LayoutInflorescence(p).flowers.size()),
              (1 << (depth + 1)) - 1)
        << depth;
    EXPECT_EQ(CountFlowers(p), (1 << (depth + 1)) - 1);
    p = Preset("drepanium");
    p.levels[0].depth = depth;
    EXPECT_EQ(static_cast<int>(LayoutInflorescence(p).flowers.size()),
              depth + 1);
  }
  EXPECT_EQ(LayoutInflorescence(Preset("pleiochasium")).flowers.size(),
            13u);  // 1 + 3 + 9
  // Thyrse: 10 laterals, each a dichasium of depth 2 (7 flowers).
  EXPECT_EQ(LayoutInflorescence(Preset("thyrse")).flowers.size(), 70u);
  // Too many flowers are refused before building.
  InflorescencePattern big = Preset("compound-dichasium");
  big.levels[0].depth = 20;
  EXPECT_THROW(LayoutInflorescence(big), std::invalid_argument);
}

TEST(Inflorescence, PlanarAndTransverseMonochasia) {
  EXPECT_LT(Flatness(FlowerPositions(LayoutInflorescence(Preset("drepanium")))),
            1e-9);
  EXPECT_LT(Flatness(FlowerPositions(LayoutInflorescence(Preset("rhipidium")))),
            1e-9);
  EXPECT_GT(Flatness(FlowerPositions(LayoutInflorescence(Preset("bostryx")))),
            0.05);
  EXPECT_GT(Flatness(FlowerPositions(LayoutInflorescence(Preset("cincinnus")))),
            0.05);
  // The drepanium curls to one side (a sickle): its units turn the same way
  // each generation; the rhipidium zig-zags, even generations parallel.
  auto direction = [](const InflorescenceLayout& l, int generation) {
    for (const FlowerPlacement& f : l.flowers) {
      if (f.generation == generation) return Eigen::Vector3d(f.rotation.col(2));
    }
    return Eigen::Vector3d(0, 0, 0);
  };
  const InflorescenceLayout d = LayoutInflorescence(Preset("drepanium"));
  const InflorescenceLayout r = LayoutInflorescence(Preset("rhipidium"));
  const double turn =
      Preset("drepanium").levels[0].lateral_angle_deg * M_PI / 180.0;
  EXPECT_NEAR(std::acos(direction(d, 0).dot(direction(d, 2))), 2 * turn, 1e-9);
  EXPECT_NEAR(direction(r, 0).dot(direction(r, 2)), 1.0, 1e-9);
  EXPECT_NEAR(direction(r, 2).dot(direction(r, 4)), 1.0, 1e-9);
  EXPECT_NEAR(std::acos(direction(r, 0).dot(direction(r, 1))), turn, 1e-9);
}

TEST(Inflorescence, BloomingOrderPerPattern) {
  // Raceme: acropetal, the bottom flower oldest.
  InflorescenceLayout l = LayoutInflorescence(Preset("raceme"), 2);
  std::vector<FlowerPlacement> f = l.flowers;
  std::sort(f.begin(), f.end(),
            [](const FlowerPlacement& a, const FlowerPlacement& b) {
              return a.position.z() < b.position.z();
            });
  for (size_t i = 0; i < f.size(); ++i)
    EXPECT_EQ(f[i].order, static_cast<int>(i));
  EXPECT_DOUBLE_EQ(f.front().age, 1.0);
  EXPECT_DOUBLE_EQ(f.back().age, 0.0);
  // Two models: the lower half old (model 1), the upper half young (Ijiri fig.
  // 8).
  EXPECT_EQ(f.front().model, 1);
  EXPECT_EQ(f.back().model, 0);
  int old_models = 0;
  for (const FlowerPlacement& x : f) old_models += x.model;
  EXPECT_EQ(old_models, 6);
  // Head: the margin first (centripetal).
  l = LayoutInflorescence(Preset("head"));
  f = l.flowers;
  ASSERT_GT(f.size(), 100u);
  std::sort(f.begin(), f.end(),
            [](const FlowerPlacement& a, const FlowerPlacement& b) {
              return a.order < b.order;
            });
  EXPECT_GT(std::hypot(f.front().position.x(), f.front().position.y()),
            std::hypot(f.back().position.x(), f.back().position.y()));
  // Dichasium: the terminal flower first, then generation by generation.
  l = LayoutInflorescence(Preset("compound-dichasium"));
  for (const FlowerPlacement& a : l.flowers) {
    if (a.generation == 0) EXPECT_EQ(a.order, 0);
    for (const FlowerPlacement& b : l.flowers) {
      if (a.generation < b.generation) EXPECT_LT(a.order, b.order);
    }
  }
  // Compound raceme: level by level, every flower of a lower lateral first.
  l = LayoutInflorescence(Preset("compound-raceme"));
  for (const FlowerPlacement& a : l.flowers) {
    for (const FlowerPlacement& b : l.flowers) {
      if (a.bloom_key[0] < b.bloom_key[0]) EXPECT_LT(a.order, b.order);
    }
  }
  // Thyrse: main axis acropetal, its cymes centrifugal.
  l = LayoutInflorescence(Preset("thyrse"));
  for (const FlowerPlacement& a : l.flowers) {
    for (const FlowerPlacement& b : l.flowers) {
      if (a.bloom_key[0] == b.bloom_key[0] && a.generation < b.generation)
        EXPECT_LT(a.order, b.order);
    }
  }
}

TEST(Inflorescence, ContinuousAgeForTimeSeries) {
  InflorescencePattern p = Preset("raceme");
  std::vector<double> previous(12, -1.0);
  for (double t : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    p.time = t;
    const InflorescenceLayout l = LayoutInflorescence(p, 3);
    for (size_t i = 0; i < l.flowers.size(); ++i) {
      EXPECT_GE(l.flowers[i].age, previous[i]);
      if (t == 0.0) EXPECT_EQ(l.flowers[i].age, 0.0);
      if (t == 1.0) EXPECT_EQ(l.flowers[i].age, 1.0);
      previous[i] = l.flowers[i].age;
    }
  }
}

TEST(Inflorescence, SineStrokeAxisBecomesAHelix) {
  InflorescencePattern p = Preset("raceme");
  for (int i = 0; i <= 400; ++i) {
    const double y = 0.2 * i / 400;  // two turns over 20 cm
    p.axis_stroke.emplace_back(0.01 * std::sin(2 * M_PI * y / 0.1), y);
  }
  const InflorescenceLayout l = LayoutInflorescence(p);
  const std::vector<Eigen::Vector3d>& axis = l.axes.front().points;
  double mean = 0.0;
  for (const Eigen::Vector3d& q : axis) mean += q.y();
  mean /= axis.size();
  for (const Eigen::Vector3d& q : axis)
    EXPECT_NEAR(std::hypot(q.x(), q.y() - mean), 0.01, 0.0002);
}

TEST(Inflorescence, HeadAndSpadixFillByArea) {
  const InflorescencePattern head = Preset("head");
  const InflorescenceLayout l = LayoutInflorescence(head);
  const PatternLevel& h = head.levels[0];
  // Surface of the receptacle dome over pi rho^2, within the polyline's error.
  const double a = h.head_radius, c = h.head_height;
  const double e = std::sqrt(1 - c * c / (a * a));
  const double spheroid_half =
      M_PI * a * a + M_PI * c * c / (2 * e) * std::log((1 + e) / (1 - e));
  EXPECT_NEAR(static_cast<double>(l.flowers.size()),
              spheroid_half / (M_PI * h.floret_radius * h.floret_radius),
              0.03 * l.flowers.size());
  const InflorescenceLayout s = LayoutInflorescence(Preset("spadix"));
  EXPECT_GT(s.flowers.size(), 200u);
  for (const FlowerPlacement& f : s.flowers) {
    // On the thick axis: at its radius (or on its top).
    EXPECT_LE(std::hypot(f.position.x(), f.position.y()), 0.006 + 1e-9);
  }
}

TEST(Inflorescence, EveryPresetBuildsAValidGlb) {
  const std::string dir = testing::TempDir("inflorescence_presets");
  const std::vector<FlowerModel> models = DefaultFlowerModels();
  ASSERT_EQ(models.size(), 2u);
  const std::vector<std::string> names = InflorescencePresetNames();
  EXPECT_GE(names.size(), 22u);
  for (const char* seed : {"raceme", "spike", "umbel", "corymb", "dichasium",
                           "drepanium", "compound-raceme", "compound-umbel"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), seed), names.end()) << seed;
  }
  for (const std::string& name : names) {
    Scene scene;
    InflorescenceSummary summary;
    const Status s = BuildInflorescence(
        Preset(name), models, InflorescenceOptions(), &scene, &summary);
    ASSERT_TRUE(s.ok()) << name << ": " << s.message();
    EXPECT_GT(summary.flowers, 0) << name;
    int flower_nodes = 0;
    for (const SceneNode& n : scene.nodes) {
      if (n.organ == OrganType::kFlower && !n.string_metadata.count("part")) {
        ++flower_nodes;
        EXPECT_EQ(n.string_metadata.at("pattern"), name);
        EXPECT_TRUE(n.number_metadata.count("order") &&
                    n.number_metadata.count("age"));
        EXPECT_TRUE(n.string_metadata.count("model"));
      }
    }
    EXPECT_EQ(flower_nodes, summary.flowers) << name;
    const std::string path = dir + "/" + name + ".glb";
    ASSERT_TRUE(WriteScene(path, scene).ok()) << name;
    const testing::CommandResult v = testing::ValidateGltf(path);
    EXPECT_EQ(v.exit_code, 0) << name << "\n" << v.output;
  }
}

TEST(Inflorescence, BadSpecsNameTheField) {
  InflorescenceSpec spec;
  auto error = [&spec](const std::string& text) {
    const Status s = ParseInflorescenceSpec(text, "s.json", ".", &spec);
    EXPECT_FALSE(s.ok()) << text;
    return s.message();
  };
  EXPECT_NE(error(R"({"preset": "raceme", "levels": [{"laterals": -3}]})")
                .find("field 'levels[0].laterals'"),
            std::string::npos);
  EXPECT_NE(error(R"({"preset": "nope"})").find("field 'preset'"),
            std::string::npos);
  EXPECT_NE(
      error(R"({"preset": "raceme", "levels": [{"branch_angle_deg": "wide"}]})")
          .find("'levels[0].branch_angle_deg'"),
      std::string::npos);
  EXPECT_NE(error(R"({"preset": "dichasium", "levels": [{"side": "left"}]})")
                .find("'levels[0].side'"),
            std::string::npos);
  EXPECT_NE(error(R"({"preset": "raceme", "levels": [{"fibonacci": 0}]})")
                .find("'levels[0].fibonacci'"),
            std::string::npos);
  EXPECT_NE(
      error(R"({"preset": "raceme", "axis": [[0, 0], [0]]})").find("'axis[1]'"),
      std::string::npos);
  EXPECT_NE(
      error(R"({"preset": "raceme", "flowers": [3]})").find("'flowers[0]'"),
      std::string::npos);
  EXPECT_NE(error(R"({"preset": "raceme", "colour": 1})")
                .find("'colour': unknown key"),
            std::string::npos);
  EXPECT_NE(error(R"({"preset": "raceme", "time": 2})").find("'time'"),
            std::string::npos);
  EXPECT_NE(error("{\"preset\": \"raceme\",\n}").find("s.json:2:1"),
            std::string::npos);
  const Status ok = ParseInflorescenceSpec(
      R"({"preset": "raceme", "levels": [{"laterals": 5, "fibonacci": 2}],
      "flowers": ["bud.json", {"formula": "* K5 C5 A5 G1"}]})",
      "s.json", "/data", &spec);
  ASSERT_TRUE(ok.ok()) << ok.message();
  EXPECT_EQ(spec.pattern.levels[0].laterals, 5);
  EXPECT_DOUBLE_EQ(spec.pattern.levels[0].divergence_deg, 120.0);
  EXPECT_EQ(spec.flowers[0].path, "/data/bud.json");
  EXPECT_EQ(spec.flowers[1].formula, "* K5 C5 A5 G1");
}

}  // namespace
}  // namespace inflorescence
}  // namespace plantkit
