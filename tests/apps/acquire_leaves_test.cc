// Leaf mode end to end: `plantkit simulate-polhemus` presses the leaves of a
// script (double-clicking the button to switch modes) and `plantkit acquire`
// journals them; the session reads back as the script's leaves (positions,
// stylus angles, lengths, inclinations), survives JSON and MTG, and a SIGKILL
// followed by --resume loses no leaf. Bad leaf records exit 2 and write
// nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "apps/child_process.h"
#include "common/test_util.h"
#include "plantkit/acquisition/digitizing_session.h"
#include "plantkit/data_formats/digitizer_text.h"
#include "plantkit/data_formats/mtg.h"
#include "plantkit/data_formats/plant_graph_json.h"
#include "plantkit/reconstruct/measurement_regulation.h"
#include "plantkit/reconstruct/plant_from_mtg.h"

namespace plantkit {
namespace {

using testing_child::Child;
using testing_child::CountLines;
using testing_child::WaitForFile;

constexpr double kPi = 3.14159265358979323846;

std::string Script() {
  return testing::DataPath("digitizer/young_apple_leaves.txt");
}

struct LeafRun {
  std::string dir, tty, session;
};

LeafRun MakeRun(const std::string& name) {
  LeafRun r;
  r.dir = testing::TempDir("acquire_leaves_" + name);
  r.tty = r.dir + "/tty";
  r.session = r.dir + "/session.txt";
  return r;
}

std::vector<std::string> SimArgs(const LeafRun& r,
                                 const std::vector<std::string>& extra) {
  std::vector<std::string> a = {testing::PlantkitExecutable(),
                                "simulate-polhemus",
                                Script(),
                                "--link",
                                r.tty,
                                "--timeout",
                                "60",
                                "--origin",
                                "0.4,0,-0.6",
                                "--stations",
                                "1",
                                "--summary-json",
                                r.dir + "/sim.json"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

std::vector<std::string> AcqArgs(const LeafRun& r,
                                 const std::vector<std::string>& extra) {
  std::vector<std::string> a = {testing::PlantkitExecutable(),
                                "acquire",
                                "--device",
                                "serial:" + r.tty,
                                "--origin",
                                "0.4,0,-0.6",
                                "-o",
                                r.session};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

// Presses of the script: its points and leaf records.
int ScriptPresses(int* leaves) {
  DigitizerRecording rec;
  EXPECT_TRUE(ReadDigitizerText(Script(), &rec).ok());
  int n = static_cast<int>(rec.points.size());
  for (const DigitizerLeaf& l : rec.leaves)
    n += 1 + l.has_tip + l.has_width_point;
  *leaves = static_cast<int>(rec.leaves.size());
  return n;
}

PlantGraph GraphOf(const std::string& path) {
  PlantGraph g;
  const Status s =
      ReadPlantGraphFromDigitizerFile(path, MeasurementRegulationOptions(), &g);
  EXPECT_TRUE(s.ok()) << s.message();
  return g;
}

Eigen::Vector3d StylusAngles(const Organ& o) {
  Eigen::Vector3d a = Eigen::Vector3d::Constant(std::nan(""));
  const auto it = o.features.find("stylus_angles_deg");
  if (it != o.features.end()) {
    std::istringstream s(it->second);
    s >> a[0] >> a[1] >> a[2];
  }
  return a;
}

double AngleDiffDeg(double a, double b) {
  return std::abs(std::remainder(a - b, 360.0));
}

// The session's leaves are the script's leaves, measured: same bearers, same
// parts, positions within the tracker's error, the stylus angles within its
// orientation error, lengths and inclinations as their points say.
void ExpectSameLeavesAsScript(const PlantGraph& got,
                              const PlantGraph& want,
                              double max_err_m) {
  ASSERT_EQ(got.size(), want.size());
  ASSERT_EQ(got.num_organs(), want.num_organs());
  ASSERT_GT(want.num_organs(), 10);
  const std::vector<OrganId> a = got.organ_ids(), b = want.organ_ids();
  double worst_angle = 0, worst_length = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    const Organ& x = got.organ(a[k]);
    const Organ& y = want.organ(b[k]);
    SCOPED_TRACE("leaf " + std::to_string(k));
    EXPECT_EQ(x.type, OrganType::kLeaf);
    EXPECT_LT((got.node(x.node).position - want.node(y.node).position).norm(),
              max_err_m);
    const double e_base = (x.position - y.position).norm();
    EXPECT_LT(e_base, max_err_m);
    ASSERT_EQ(x.tip.has_value(), y.tip.has_value());
    ASSERT_EQ(x.width_point.has_value(), y.width_point.has_value());
    if (y.tip) {
      const double e_tip = (*x.tip - *y.tip).norm();
      EXPECT_LT(e_tip, max_err_m);
      // Length and inclination follow from the measured points: recomputed
      // here, and off the script's by no more than the point errors allow.
      const Eigen::Vector3d m = *x.tip - x.position;
      EXPECT_NEAR(x.length, m.norm(), 1e-12);
      ASSERT_TRUE(x.inclination.has_value());
      EXPECT_NEAR(*x.inclination, std::atan2(m.z(), m.head<2>().norm()), 1e-12);
      EXPECT_LE(std::abs(x.length - y.length), e_base + e_tip + 1e-9);
      const double bound =
          std::asin(std::min(1.0, (e_base + e_tip) / y.length));
      EXPECT_LE(std::abs(*x.inclination - *y.inclination), bound + 1e-9);
      worst_length = std::max(worst_length, std::abs(x.length - y.length));
    }
    if (y.width_point) {
      EXPECT_LT((*x.width_point - *y.width_point).norm(), max_err_m);
      EXPECT_GT(x.width, 0.0);
      EXPECT_NEAR(x.width, y.width, 4 * max_err_m);
    }
    // The stylus orientation: the simulator's 0.4 deg RMS bias, no more.
    const Eigen::Vector3d sa = StylusAngles(x), sb = StylusAngles(y);
    ASSERT_TRUE(sb.allFinite());
    ASSERT_TRUE(sa.allFinite()) << "no stylus angles on the session's leaf";
    for (int i = 0; i < 3; ++i) {
      EXPECT_LT(AngleDiffDeg(sa[i], sb[i]), 2.0) << "angle " << i;
      worst_angle = std::max(worst_angle, AngleDiffDeg(sa[i], sb[i]));
    }
    EXPECT_GT(AngleDiffDeg(sa[0], sb[0]) + AngleDiffDeg(sa[2], sb[2]), 0.0);
    ASSERT_TRUE(x.roll.has_value() && y.roll.has_value());
    EXPECT_LT(AngleDiffDeg(*x.roll * 180 / kPi, *y.roll * 180 / kPi), 2.0);
  }
  std::printf(
      "[leaves] %d leaves; worst stylus angle error %.2f deg, worst "
      "length error %.2f mm\n",
      got.num_organs(), worst_angle, worst_length * 1e3);
}

// Leaves of b matched to a's by position (the MTG orders subtrees its own
// way); every field the formats keep must survive.
void ExpectSameLeaves(const PlantGraph& a, const PlantGraph& b) {
  ASSERT_EQ(a.num_organs(), b.num_organs());
  for (OrganId ia : a.organ_ids()) {
    const Organ& x = a.organ(ia);
    const Organ* y = nullptr;
    for (OrganId ib : b.organ_ids()) {
      if ((b.organ(ib).position - x.position).norm() < 1e-6) y = &b.organ(ib);
    }
    ASSERT_NE(y, nullptr) << "leaf at " << x.position.transpose() << " lost";
    EXPECT_EQ(y->type, OrganType::kLeaf);
    EXPECT_LT((a.node(x.node).position - b.node(y->node).position).norm(),
              1e-6);
    ASSERT_EQ(x.tip.has_value(), y->tip.has_value());
    if (x.tip) EXPECT_LT((*x.tip - *y->tip).norm(), 1e-6);
    EXPECT_NEAR(x.length, y->length, 1e-6);
    EXPECT_NEAR(x.width, y->width, 1e-6);
    ASSERT_EQ(x.inclination.has_value(), y->inclination.has_value());
    if (x.inclination) EXPECT_NEAR(*x.inclination, *y->inclination, 1e-5);
    ASSERT_EQ(x.azimuth.has_value(), y->azimuth.has_value());
    if (x.azimuth) EXPECT_NEAR(*x.azimuth, *y->azimuth, 1e-5);
    ASSERT_EQ(x.roll.has_value(), y->roll.has_value());
    if (x.roll) EXPECT_NEAR(*x.roll, *y->roll, 1e-5);
  }
}

TEST(AcquireLeavesTest, SimulatedLeafSessionRoundTripsThroughJsonAndMtg) {
  const LeafRun r = MakeRun("roundtrip");
  int leaves = 0;
  const int presses = ScriptPresses(&leaves);
  Child sim(SimArgs(r, {"--seed", "21"}), r.dir + "/sim.log");
  ASSERT_TRUE(WaitForFile(r.tty, 10.0));
  Child acq(AcqArgs(r, {"--json"}), r.dir + "/acq.log");
  ASSERT_TRUE(acq.ReadUntil(
      [&](const std::string& out) {
        return CountLines(out, "accepted ") >= presses;
      },
      45.0))
      << acq.output();
  acq.Signal(SIGINT);  // before the simulator hangs up
  EXPECT_EQ(acq.Wait(10.0), 0);
  EXPECT_EQ(sim.Wait(20.0), 0);
  EXPECT_EQ(CountLines(acq.output(), "accepted "), presses);
  // 10 nodes bear leaves (one bears two, the first with all its parts, so
  // its second leaf needs no switch): 10 switches into leaf mode.
  EXPECT_EQ(CountLines(acq.output(), "mode leaf mode (double click)"), 10);

  // The journal is digitizer text with leaf records: the reader reads it.
  DigitizerRecording session, script;
  ASSERT_TRUE(ReadDigitizerText(r.session, &session).ok());
  ASSERT_TRUE(ReadDigitizerText(Script(), &script).ok());
  ASSERT_EQ(session.points.size(), script.points.size());
  ASSERT_EQ(static_cast<int>(session.leaves.size()), leaves);
  for (size_t k = 0; k < script.leaves.size(); ++k) {
    EXPECT_EQ(session.leaves[k].after_points, script.leaves[k].after_points);
    EXPECT_TRUE(session.leaves[k].has_angles);
  }
  const PlantGraph from_session = GraphOf(r.session);
  ExpectSameLeavesAsScript(from_session, GraphOf(Script()), 0.007);

  // session -> PlantGraph (the CLI) -> JSON -> MTG -> PlantGraph.
  const auto rec =
      testing::RunCommand(testing::PlantkitExecutable() + " reconstruct '" +
                          r.session + "' -o '" + r.dir + "/plant.json'");
  ASSERT_EQ(rec.exit_code, 0) << rec.output;
  PlantGraph from_json;
  ASSERT_TRUE(ReadPlantGraphJson(r.dir + "/plant.json", &from_json).ok());
  ExpectSameLeaves(from_session, from_json);
  ASSERT_TRUE(WriteMtg(r.dir + "/plant.mtg", from_json).ok());
  PlantGraph from_mtg;
  PlantFromMtgSummary summary;
  const Status s = ReadPlantGraphFromMtgFile(
      r.dir + "/plant.mtg", PlantFromMtgOptions(), &from_mtg, &summary);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(summary.organs, leaves);
  EXPECT_EQ(from_mtg.size(), from_session.size());
  ExpectSameLeaves(from_session, from_mtg);
}

// Marker mode (60 Hz records, the button flag edge-detected: a double click
// is two short holds) with the reference sensor on the pot, bumped (4 deg, 2
// cm) after press 20: positions and stylus angles of the leaves pressed after
// the bump are compensated like the nodes.
TEST(AcquireLeavesTest, MarkerModeWithReferenceSensorCompensatesLeaves) {
  const LeafRun r = MakeRun("marker");
  int leaves = 0;
  const int presses = ScriptPresses(&leaves);
  std::vector<std::string> sim_args =
      SimArgs(r, {"--seed", "41", "--bump-after", "20"});
  sim_args[std::find(sim_args.begin(), sim_args.end(), "--stations") -
           sim_args.begin() + 1] = "2";
  Child sim(sim_args, r.dir + "/sim.log");
  ASSERT_TRUE(WaitForFile(r.tty, 10.0));
  Child acq(AcqArgs(r, {"--mode", "marker", "--reference"}),
            r.dir + "/acq.log");
  ASSERT_TRUE(acq.ReadUntil(
      [&](const std::string& out) {
        return CountLines(out, "accepted ") >= presses;
      },
      60.0))
      << acq.output();
  acq.Signal(SIGINT);
  EXPECT_EQ(acq.Wait(10.0), 0);
  EXPECT_EQ(sim.Wait(20.0), 0);
  EXPECT_EQ(CountLines(acq.output(), "accepted "), presses);
  ExpectSameLeavesAsScript(GraphOf(r.session), GraphOf(Script()), 0.008);
}

// The keys on a real terminal (stdin): `l` switches to leaf mode and back,
// `u` undoes a mistaken blade tip; the stylus pattern is off (--click-ms 0),
// so the simulator's presses of a plain point script become what the keys
// say.
TEST(AcquireLeavesTest, KeysOnTheTerminalSwitchModesAndUndo) {
  const LeafRun r = MakeRun("keys");
  // Presses: two nodes, a leaf base, a wrong tip, the tip, a node.
  const std::string script = r.dir + "/script.txt";
  std::ofstream(script) << "# units: m\n0 0 0\n0 0 0.1\n0.003 0 0.102\n"
                           "0.2 0.1 0.3\n0.06 0.01 0.13\n0 0 0.2\n";
  std::vector<std::string> sim_args =
      SimArgs(r, {"--seed", "51", "--press-interval", "1.0"});
  sim_args[2] = script;
  Child sim(sim_args, r.dir + "/sim.log");
  ASSERT_TRUE(WaitForFile(r.tty, 10.0));
  Child acq(AcqArgs(r, {"--click-ms", "0"}), r.dir + "/acq.log",
            /*stdin_terminal=*/true);
  auto accepted = [&](int n) {
    return acq.ReadUntil(
        [&](const std::string& out) {
          return CountLines(out, "accepted ") >= n;
        },
        20.0);
  };
  ASSERT_TRUE(accepted(2)) << acq.output();
  ASSERT_TRUE(acq.Type("l\n"));
  ASSERT_TRUE(acq.ReadUntil(
      [](const std::string& out) {
        return out.find("mode leaf mode (key l)") != std::string::npos;
      },
      5.0))
      << acq.output();
  ASSERT_TRUE(accepted(4)) << acq.output();
  ASSERT_TRUE(acq.Type("u\n"));
  ASSERT_TRUE(acq.ReadUntil(
      [](const std::string& out) { return CountLines(out, "undone ") == 1; },
      5.0))
      << acq.output();
  ASSERT_TRUE(accepted(5)) << acq.output();
  ASSERT_TRUE(acq.Type("l\n"));
  ASSERT_TRUE(acq.ReadUntil(
      [](const std::string& out) {
        return out.find("mode node mode (key l)") != std::string::npos;
      },
      5.0))
      << acq.output();
  ASSERT_TRUE(accepted(6)) << acq.output();
  acq.Signal(SIGINT);
  EXPECT_EQ(acq.Wait(10.0), 0);
  sim.Wait(20.0);
  DigitizerRecording rec;
  ASSERT_TRUE(ReadDigitizerText(r.session, &rec).ok());
  ASSERT_EQ(rec.points.size(), 3u);
  ASSERT_EQ(rec.leaves.size(), 1u);
  const DigitizerLeaf& leaf = rec.leaves[0];
  EXPECT_EQ(leaf.after_points, 2);
  EXPECT_LT((leaf.base - Eigen::Vector3d(0.003, 0, 0.102)).norm(), 0.007);
  ASSERT_TRUE(leaf.has_tip);
  EXPECT_LT((leaf.tip - Eigen::Vector3d(0.06, 0.01, 0.13)).norm(), 0.007);
  EXPECT_FALSE(leaf.has_width_point);
  EXPECT_LT((rec.points[2].position - Eigen::Vector3d(0, 0, 0.2)).norm(),
            0.007);
}

// "accepted N at x y z m; ..." -> x y z as printed, in order.
std::vector<std::string> Confirmed(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream s(text);
  std::string line;
  while (std::getline(s, line)) {
    if (line.rfind("accepted ", 0) != 0) continue;
    const size_t at = line.find(" at ") + 4;
    out.push_back(line.substr(at, line.find(" m", at) - at));
  }
  return out;
}

// The x y z of each record line of a journal (points and leaf records).
std::vector<std::string> JournalCoordinates(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    std::string w, x, y, z;
    s >> w;
    if (w.rfind("leaf", 0) != 0) x = w, w.clear();
    if (w.empty()) {
      s >> y >> z;
    } else {
      s >> x >> y >> z;
    }
    out.push_back(x + " " + y + " " + z);
  }
  return out;
}

TEST(AcquireLeavesTest, SigkillAndResumeLoseNoLeaf) {
  const LeafRun r = MakeRun("sigkill");
  int leaves = 0;
  const int presses = ScriptPresses(&leaves);
  std::string confirmed_text;
  int journaled = 0;
  {
    Child sim(SimArgs(r, {"--seed", "31", "--press-interval", "0.03"}),
              r.dir + "/sim1.log");
    ASSERT_TRUE(WaitForFile(r.tty, 10.0));
    Child acq(AcqArgs(r, {}), r.dir + "/acq1.log");
    // Kill it in the middle of the leaves of main branch 1.
    ASSERT_TRUE(acq.ReadUntil(
        [](const std::string& out) {
          return CountLines(out, "accepted ") >= 18;
        },
        30.0));
    acq.Signal(SIGKILL);
    EXPECT_EQ(acq.Wait(10.0), 128 + SIGKILL);
    confirmed_text = acq.output();
    sim.Wait(20.0);
    // Every confirmed press is on disk, in order (at most one more: synced
    // but killed before its confirmation was printed).
    const std::vector<std::string> confirmed = Confirmed(confirmed_text);
    const std::vector<std::string> journal = JournalCoordinates(r.session);
    ASSERT_GE(confirmed.size(), 18u);
    ASSERT_GE(journal.size(), confirmed.size());
    ASSERT_LE(journal.size(), confirmed.size() + 1);
    for (size_t i = 0; i < confirmed.size(); ++i)
      EXPECT_EQ(journal[i], confirmed[i]) << i;
    JournalContents contents;
    ASSERT_TRUE(ReadJournal(r.session, &contents).ok());
    journaled = static_cast<int>(contents.records.size());
    int leaf_records = 0;
    for (const JournalRecord& rec : contents.records)
      leaf_records += rec.role != PressRole::kNode;
    ASSERT_GT(leaf_records, 3) << "the kill came before any leaf";
  }
  {
    // The operator goes on where the journal ends; the session resumes in
    // the mode its last record implies and the simulator presses from there.
    Child sim(SimArgs(r, {"--seed", "32", "--first-press",
                          std::to_string(journaled)}),
              r.dir + "/sim2.log");
    ASSERT_TRUE(WaitForFile(r.tty, 10.0));
    Child acq(AcqArgs(r, {"--resume"}), r.dir + "/acq2.log");
    ASSERT_TRUE(acq.ReadUntil(
        [&](const std::string& out) {
          return CountLines(out, "accepted ") >= presses - journaled;
        },
        45.0))
        << acq.output();
    acq.Signal(SIGINT);
    EXPECT_EQ(acq.Wait(10.0), 0);
    EXPECT_EQ(sim.Wait(20.0), 0);
    std::ifstream log(r.dir + "/acq2.log");
    std::stringstream text;
    text << log.rdbuf();
    EXPECT_NE(text.str().find("resumed "), std::string::npos) << text.str();
  }
  DigitizerRecording session, script;
  ASSERT_TRUE(ReadDigitizerText(r.session, &session).ok());
  ASSERT_TRUE(ReadDigitizerText(Script(), &script).ok());
  EXPECT_EQ(session.points.size(), script.points.size());
  EXPECT_EQ(static_cast<int>(session.leaves.size()), leaves);
  ExpectSameLeavesAsScript(GraphOf(r.session), GraphOf(Script()), 0.007);
}

TEST(AcquireLeavesTest, BadLeafRecordsNameTheLineExitTwoWriteNothing) {
  const std::string dir = testing::TempDir("acquire_leaves_bad");
  struct Case {
    const char* name;
    const char* text;
    const char* line;  // ":N:"
    const char* reason;
  } cases[] = {
      {"tip_before_base", "0 0 0\n0 0 0.1\nleaf_tip 0.05 0 0.1\n",
       ":3:", "leaf_tip without a leaf before it"},
      {"leaf_before_node", "# units: m\nleaf 0 0 0 10 20 30\n0 0 0\n",
       ":2:", "a leaf before any node"},
      {"nan_angles", "0 0 0\n0 0 0.1\nleaf 0 0 0.1 nan 20 30\n",
       ":3:", "non-finite number 'nan'"},
      {"width_before_tip",
       "0 0 0\n0 0 0.1\nleaf 0 0 0.1\nleaf_width 0 0.02 0.1\n"
       "leaf_tip 0.05 0 0.1\n",
       ":5:", "leaf_tip after leaf_width"},
      {"tip_on_base", "0 0 0\n0 0 0.1\nleaf 0 0 0.1\nleaf_tip 0 0 0.1\n",
       ":4:", "the leaf tip is on its base"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string txt = dir + "/" + c.name + ".txt";
    std::ofstream(txt) << c.text;
    for (const char* ext : {".json", ".mtg", ".ply"}) {
      const std::string out = dir + "/" + c.name + ext;
      const auto res =
          testing::RunCommand(testing::PlantkitExecutable() + " reconstruct '" +
                              txt + "' -o '" + out + "'");
      EXPECT_EQ(res.exit_code, 2) << res.output;
      EXPECT_NE(res.output.find(txt + c.line + " " + c.reason),
                std::string::npos)
          << res.output;
      struct stat st;
      EXPECT_NE(stat(out.c_str(), &st), 0) << out << " was written";
    }
    // A session file with the bad record is not resumed, and not touched.
    const std::string empty = dir + "/empty_stream";
    std::ofstream(empty) << "";
    std::string before;
    {
      std::ifstream in(txt);
      std::stringstream s;
      s << in.rdbuf();
      before = s.str();
    }
    const auto res = testing::RunCommand(
        testing::PlantkitExecutable() + " acquire --device replay:" + empty +
        " -o '" + txt + "' --resume </dev/null");
    EXPECT_EQ(res.exit_code, 2) << res.output;
    EXPECT_NE(res.output.find(txt + c.line), std::string::npos) << res.output;
    EXPECT_NE(res.output.find(c.reason), std::string::npos) << res.output;
    std::ifstream in(txt);
    std::stringstream after;
    after << in.rdbuf();
    EXPECT_EQ(after.str(), before);
  }
}

TEST(AcquireLeavesTest, BadClickWindowExitsTwoBeforeAnyFile) {
  const std::string dir = testing::TempDir("acquire_leaves_click");
  std::ofstream(dir + "/empty") << "";
  const auto res = testing::RunCommand(
      testing::PlantkitExecutable() + " acquire --device replay:" + dir +
      "/empty -o " + dir + "/s.txt --click-ms 5000 </dev/null");
  EXPECT_EQ(res.exit_code, 2) << res.output;
  EXPECT_NE(res.output.find("--click-ms 5000: expected 0 (no stylus pattern) "
                            "to 2000 ms"),
            std::string::npos)
      << res.output;
  struct stat st;
  EXPECT_NE(stat((dir + "/s.txt").c_str(), &st), 0);
}

}  // namespace
}  // namespace plantkit
