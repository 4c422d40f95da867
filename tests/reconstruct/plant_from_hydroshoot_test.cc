// The HydroShoot potted grapevine: leaf count, per-leaf inclination and
// length against an independent computation from the CSV rows, ranks from
// the shoot top; bad leaf records name the line.
#include "plantkit/reconstruct/plant_from_hydroshoot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "common/test_util.h"
#include "plantkit/reconstruct/read_plant.h"

namespace plantkit {
namespace {

const std::string kFile = std::string(PLANTKIT_TEST_DATA_DIR) +
                          "/mtg/hydroshoot_potted_grapevine_pot.csv";

struct RowLeaf {
  double inclination_deg;
  double length_m;
  int shoot;  // RAM of the last shoot row before it
};

// Straight from the rows: a p row, then F3; midrib p -> F3 (cm -> m).
std::vector<RowLeaf> LeavesFromRows() {
  std::ifstream in(kFile);
  std::string line;
  std::getline(in, line);
  std::vector<RowLeaf> out;
  double px = 0, py = 0, pz = 0;
  int shoot = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> c;
    std::stringstream s(line);
    std::string cell;
    while (std::getline(s, cell, ';')) c.push_back(cell);
    const double x = std::stod(c[6]), y = std::stod(c[7]), z = std::stod(c[8]);
    if (c[4] == "p") {
      px = x, py = y, pz = z;
    } else if (c[4] == "F3") {
      const double dx = x - px, dy = y - py, dz = z - pz;
      const double len = std::sqrt(dx * dx + dy * dy + dz * dz);
      out.push_back({std::asin(dz / len) * 180.0 / M_PI, len / 100.0, shoot});
    } else if (c[4] != "F1" && c[4] != "F2" && c[4] != "F4" && c[4] != "F5") {
      shoot = std::stoi(c[4]);
    }
  }
  return out;
}

TEST(PlantFromHydroShoot, LeavesEqualTheRows) {
  PlantGraph g;
  const Status s = ReadHydroShootCsv(kFile, {}, &g);
  ASSERT_TRUE(s.ok()) << s.message();
  std::string error;
  ASSERT_TRUE(g.IsValid(&error)) << error;
  const std::vector<RowLeaf> rows = LeavesFromRows();
  ASSERT_EQ(rows.size(), 46u);
  const std::vector<OrganId> leaves = g.organ_ids();
  ASSERT_EQ(leaves.size(), rows.size());
  for (size_t k = 0; k < rows.size(); ++k) {
    const Organ& leaf = g.organ(leaves[k]);
    EXPECT_EQ(leaf.type, OrganType::kLeaf);
    ASSERT_TRUE(leaf.inclination.has_value());
    EXPECT_NEAR(*leaf.inclination * 180.0 / M_PI, rows[k].inclination_deg, 0.01)
        << k;
    EXPECT_NEAR(leaf.length, rows[k].length_m, 1e-4) << k;
    EXPECT_GT(leaf.width, 0.0);
  }
  // 55 axis rows: base, 3 elements, the cane, 2 shoots of 25 nodes.
  EXPECT_EQ(g.size(), 55);
  EXPECT_EQ(g.Axes().size(), 4u);  // trunk, cane, two shoots
}

TEST(PlantFromHydroShoot, EveryLeafIsOnAShootNode) {
  PlantGraph g;
  ASSERT_TRUE(ReadHydroShootCsv(kFile, {}, &g).ok());
  int on_shoots = 0;
  for (const Axis& axis : g.Axes()) {
    for (int node : axis.nodes) {
      const int n = static_cast<int>(g.organs_of(g.id_of(node)).size());
      if (axis.branch_type == BranchType::kShoot) on_shoots += n;
    }
  }
  EXPECT_EQ(on_shoots, 46);
}

TEST(PlantFromHydroShoot, BadLeafRecordsNameTheLine) {
  const std::string head =
      "Plant;TRONC;ELMNT;SAR;RAM;RANG;Xabs;Yabs;Zabs;DIAM\n";
  struct Case {
    std::string text;
    std::string message;
  } cases[] = {
      {head + "101;0;2.a;1;p;0;1;1;1;0\n",
       "t.csv:2: a leaf (p row) before any node"},
      {head + "101;base;0;0;0;0;0;0;0;0\n101;0;2.a;1;F1;0;1;1;1;0\n",
       "t.csv:3: lobe tip F1 without its petiole tip (p row)"},
      {head + "101;base;0;0;0;0;0;0;0;0\n101;0;2.a;1;p;0;1;1;1;0\n"
              "101;0;2.a;1;F1;0;1;2;1;0\n",
       "t.csv:3: leaf without its lobe tip F2 (a p row is followed by F1..F5)"},
      {head + "101;base;0;0;0;0;0;0;nan;0\n",
       "t.csv:2: column Zabs: 'nan' is not a finite number"},
      {head + "101;base;0;0;0;0;0;0;0;0\n101;0;1;0;0;0;0;0;1;0\n"
              "101;0;1;1;1;0;0;0;2;0\n",
       "t.csv:4: shoot 1 before its cane 1"},
  };
  for (const Case& c : cases) {
    PlantGraph g;
    const Status s = ParseHydroShootCsv(c.text, "t.csv", {}, &g);
    EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
    EXPECT_EQ(s.message(), c.message);
  }
}

TEST(PlantFromHydroShoot, ReadPlantTakesTheCsv) {
  PlantGraph g;
  ReadPlantSummary summary;
  const Status s = ReadPlant(kFile, ReadPlantOptions(), &g, &summary);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(summary.format, "hydroshoot_csv");
  EXPECT_EQ(g.num_organs(), 46);
}

}  // namespace
}  // namespace plantkit
