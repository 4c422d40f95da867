// End to end over a real pseudo-terminal: `plantkit simulate-polhemus` and
// `plantkit acquire` run as separate processes (acquire with stdin from
// /dev/null); every wait is bounded.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "apps/child_process.h"
#include "common/test_util.h"
#include "plantkit/data_formats/digitizer_text.h"
#include "plantkit/reconstruct/measurement_regulation.h"

namespace plantkit {
namespace {

using testing_child::Child;
using testing_child::CountLines;
using testing_child::WaitForFile;

// "accepted N at x y z m..." -> the printed coordinates, in order.
std::vector<std::string> ConfirmedCoordinates(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream s(text);
  std::string line;
  while (std::getline(s, line)) {
    if (line.rfind("accepted ", 0) != 0) continue;
    const size_t at = line.find(" at ");
    const size_t m = line.find(" m", at + 4);
    out.push_back(line.substr(at + 4, m - at - 4));
  }
  return out;
}

std::vector<std::string> JournalPointLines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != '#') out.push_back(line);
  }
  return out;
}

std::string Script() { return testing::DataPath("digitizer/young_apple.txt"); }

std::vector<Eigen::Vector3d> ScriptPoints() {
  DigitizerRecording rec;
  EXPECT_TRUE(ReadDigitizerText(Script(), &rec).ok());
  std::vector<Eigen::Vector3d> out;
  for (const auto& p : rec.points) out.push_back(p.position);
  return out;
}

struct RunDirs {
  std::string dir, tty, session;
};

RunDirs MakeRun(const std::string& name) {
  RunDirs r;
  r.dir = testing::TempDir("acquire_" + name);
  r.tty = r.dir + "/tty";
  r.session = r.dir + "/session.txt";
  return r;
}

bool Has(const std::vector<std::string>& args, const std::string& flag) {
  return std::find(args.begin(), args.end(), flag) != args.end();
}

std::vector<std::string> SimArgs(const RunDirs& r,
                                 std::vector<std::string> extra) {
  std::vector<std::string> a = {testing::PlantkitExecutable(),
                                "simulate-polhemus",
                                Script(),
                                "--link",
                                r.tty,
                                "--timeout",
                                "40",
                                "--summary-json",
                                r.dir + "/sim.json"};
  if (!Has(extra, "--origin")) a.insert(a.end(), {"--origin", "0.4,0,-0.6"});
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

std::vector<std::string> AcqArgs(const RunDirs& r,
                                 std::vector<std::string> extra) {
  std::vector<std::string> a = {testing::PlantkitExecutable(),
                                "acquire",
                                "--device",
                                "serial:" + r.tty,
                                "--origin",
                                "0.4,0,-0.6"};
  if (!Has(extra, "-o")) a.insert(a.end(), {"-o", r.session});
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

struct ErrorStats {
  double rms_m = 0, max_m = 0;
};

ErrorStats CompareToScript(const std::vector<Eigen::Vector3d>& got,
                           const std::vector<Eigen::Vector3d>& want) {
  ErrorStats e;
  double sum = 0;
  for (size_t i = 0; i < got.size(); ++i) {
    const double d = (got[i] - want[i]).norm();
    sum += d * d;
    e.max_m = std::max(e.max_m, d);
  }
  e.rms_m = std::sqrt(sum / std::max<size_t>(1, got.size()));
  return e;
}

void DigitizeWholePlant(const std::string& name,
                        std::vector<std::string> sim_extra,
                        std::vector<std::string> acq_extra,
                        double max_rms_mm,
                        double max_err_mm) {
  const RunDirs r = MakeRun(name);
  const std::vector<Eigen::Vector3d> script = ScriptPoints();
  ASSERT_GT(script.size(), 20u);
  Child sim(SimArgs(r, sim_extra), r.dir + "/sim.log");
  ASSERT_TRUE(WaitForFile(r.tty, 10.0));
  Child acq(AcqArgs(r, acq_extra), r.dir + "/acq.log");
  const int n = static_cast<int>(script.size());
  ASSERT_TRUE(acq.ReadUntil(
      [&](const std::string& out) { return CountLines(out, "accepted ") >= n; },
      30.0))
      << acq.output();
  acq.Signal(SIGINT);  // Ctrl-C ends the session cleanly
  EXPECT_EQ(acq.Wait(10.0), 0);
  EXPECT_EQ(sim.Wait(10.0), 0);

  // The session file is a digitizer text file, one line per press.
  DigitizerRecording rec;
  ASSERT_TRUE(ReadDigitizerText(r.session, &rec).ok());
  ASSERT_EQ(rec.points.size(), script.size());
  std::vector<Eigen::Vector3d> got;
  for (const auto& p : rec.points) got.push_back(p.position);
  const ErrorStats e = CompareToScript(got, script);
  std::printf(
      "[%s] simulated digitizing error vs script: RMS %.2f mm, max %.2f mm\n",
      name.c_str(), e.rms_m * 1e3, e.max_m * 1e3);
  EXPECT_LT(e.rms_m * 1e3, max_rms_mm);
  EXPECT_LT(e.max_m * 1e3, max_err_mm);
  EXPECT_GT(e.rms_m * 1e3, 0.2);  // the error model is on: not a copy

  // The CLI reads the session file directly.
  const auto rec_cli =
      testing::RunCommand(testing::PlantkitExecutable() + " reconstruct '" +
                          r.session + "' -o '" + r.dir + "/plant.mtg'");
  EXPECT_EQ(rec_cli.exit_code, 0) << rec_cli.output;
  const auto info_cli = testing::RunCommand(testing::PlantkitExecutable() +
                                            " info '" + r.session + "'");
  EXPECT_EQ(info_cli.exit_code, 0) << info_cli.output;

  // The reconstructed skeleton matches the script's skeleton node by node.
  PlantGraph from_session, from_script;
  ASSERT_TRUE(ReadPlantGraphFromDigitizerFile(
                  r.session, MeasurementRegulationOptions(), &from_session)
                  .ok());
  ASSERT_TRUE(ReadPlantGraphFromDigitizerFile(
                  Script(), MeasurementRegulationOptions(), &from_script)
                  .ok());
  ASSERT_EQ(from_session.size(), from_script.size());
  ASSERT_EQ(from_session.Axes().size(), from_script.Axes().size());
  for (int i = 0; i < from_script.size(); ++i) {
    EXPECT_EQ(from_session.node(i).parent, from_script.node(i).parent) << i;
    EXPECT_LT(
        (from_session.node(i).position - from_script.node(i).position).norm(),
        max_err_mm / 1e3)
        << "node " << i;
  }
}

TEST(AcquireEndToEndTest, BinaryPointModeDigitizesKnownPlant) {
  DigitizeWholePlant("binary", {"--stations", "1", "--seed", "3"}, {}, 3.0,
                     7.0);
}

TEST(AcquireEndToEndTest, AsciiInchesPointMode) {
  DigitizeWholePlant("ascii", {"--stations", "1", "--seed", "4"},
                     {"--format", "ascii", "--units", "in"}, 3.0, 7.0);
}

TEST(AcquireEndToEndTest, MarkerModeWithReferenceSensorCompensatesPotMotion) {
  // The pot is bumped (4 degrees, 2 cm) after press 10; the reference sensor
  // on station 2 moves with it.
  DigitizeWholePlant("reference",
                     {"--stations", "2", "--seed", "5", "--bump-after", "10"},
                     {"--mode", "marker", "--reference"}, 4.0, 8.0);
}

TEST(AcquireEndToEndTest, WithoutReferenceTheBumpShowsUp) {
  // Control for the test above: the same bump without compensation moves the
  // later points by centimetres.
  const RunDirs r = MakeRun("no_reference");
  const std::vector<Eigen::Vector3d> script = ScriptPoints();
  Child sim(
      SimArgs(r, {"--stations", "2", "--seed", "5", "--bump-after", "10"}),
      r.dir + "/sim.log");
  ASSERT_TRUE(WaitForFile(r.tty, 10.0));
  Child acq(AcqArgs(r, {"--end-tolerance-mm", "5", "--insertion-tolerance-mm",
                        "200"}),
            r.dir + "/acq.log");
  ASSERT_TRUE(acq.ReadUntil(
      [&](const std::string& out) {
        return CountLines(out, "accepted ") >= static_cast<int>(script.size());
      },
      30.0));
  acq.Signal(SIGINT);
  EXPECT_EQ(acq.Wait(10.0), 0);
  DigitizerRecording rec;
  ASSERT_TRUE(ReadDigitizerText(r.session, &rec).ok());
  ASSERT_EQ(rec.points.size(), script.size());
  double max_after = 0;
  for (size_t i = 10; i < script.size(); ++i) {
    max_after =
        std::max(max_after, (rec.points[i].position - script[i]).norm());
  }
  EXPECT_GT(max_after, 0.02);
}

// Faults: garbage, dropped and truncated records, then a hang-up and
// --resume. No confirmed point is lost or duplicated.
TEST(AcquireEndToEndTest, FaultsHangUpAndResumeLoseNothing) {
  const RunDirs r = MakeRun("faults");
  const std::vector<Eigen::Vector3d> script = ScriptPoints();
  const int hangup_after = 14;
  const std::vector<std::string> faults = {
      "--stations", "1",          "--garbage", "0.4",    "--drop",
      "0.1",        "--truncate", "0.1",       "--seed", "11"};
  std::string confirmed_text;
  std::vector<std::pair<int, std::string>> fates;
  auto read_fates = [&](const std::string& path) {
    std::ifstream in(path);
    nlohmann::json j = nlohmann::json::parse(in);
    for (const auto& f : j["fates"]) fates.emplace_back(f["press"], f["fate"]);
  };
  {
    std::vector<std::string> sim_args = faults;
    sim_args.insert(sim_args.end(),
                    {"--hangup-after", std::to_string(hangup_after)});
    Child sim(SimArgs(r, sim_args), r.dir + "/sim1.log");
    ASSERT_TRUE(WaitForFile(r.tty, 10.0));
    Child acq(AcqArgs(r, {}), r.dir + "/acq1.log");
    // The hang-up ends the session with an error, by itself.
    EXPECT_EQ(acq.Wait(30.0), 1);
    EXPECT_EQ(sim.Wait(10.0), 0);
    confirmed_text += acq.output();
    read_fates(r.dir + "/sim.json");
  }
  EXPECT_EQ(static_cast<int>(fates.size()), hangup_after);
  const int first_run_confirmed = CountLines(confirmed_text, "accepted ");
  EXPECT_EQ(static_cast<int>(JournalPointLines(r.session).size()),
            first_run_confirmed);
  {
    std::vector<std::string> sim_args = faults;
    sim_args.insert(sim_args.end(),
                    {"--first-press", std::to_string(hangup_after)});
    sim_args[sim_args.size() - 3] = "12";  // another seed for the second run
    Child sim(SimArgs(r, sim_args), r.dir + "/sim2.log");
    ASSERT_TRUE(WaitForFile(r.tty, 10.0));
    Child acq(AcqArgs(r, {"--resume"}), r.dir + "/acq2.log");
    // Wait until the simulator has made all presses and lingered, then stop.
    EXPECT_EQ(sim.Wait(30.0), 0);
    acq.Signal(SIGINT);
    const int code = acq.Wait(10.0);
    EXPECT_TRUE(code == 0 || code == 1) << code;  // Ctrl-C or the hang-up
    confirmed_text += acq.output();
    read_fates(r.dir + "/sim.json");
  }
  ASSERT_EQ(fates.size(), script.size());
  // Every confirmed point is in the journal exactly once, in order.
  const std::vector<std::string> confirmed =
      ConfirmedCoordinates(confirmed_text);
  const std::vector<std::string> journal = JournalPointLines(r.session);
  ASSERT_EQ(journal.size(), confirmed.size());
  for (size_t i = 0; i < journal.size(); ++i)
    EXPECT_EQ(journal[i], confirmed[i]) << i;
  // And they are the delivered presses, in press order, each near its script
  // point; none duplicated.
  DigitizerRecording rec;
  ASSERT_TRUE(ReadDigitizerText(r.session, &rec).ok());
  std::vector<int> delivered;
  for (const auto& [index, fate] : fates)
    if (fate == "delivered") delivered.push_back(index);
  int lost = 0;
  for (const auto& f : fates) lost += f.second != "delivered";
  EXPECT_GT(lost, 0) << "the fault model did not fire; the test proves nothing";
  size_t k = 0;
  for (const auto& p : rec.points) {
    while (k < delivered.size() &&
           (p.position - script[delivered[k]]).norm() > 0.008)
      ++k;
    ASSERT_LT(k, delivered.size()) << "journal point not matched to a press";
    ++k;
  }
  // Rejections by the regulation (a dropped tip press changes what the next
  // press means) are reported on stderr; everything else was accepted.
  std::ifstream l1(r.dir + "/acq1.log"), l2(r.dir + "/acq2.log");
  std::stringstream logs;
  logs << l1.rdbuf() << l2.rdbuf();
  const int rejected = [&] {
    int n = 0;
    std::string line;
    std::istringstream s(logs.str());
    while (std::getline(s, line))
      n += line.find("press rejected") != std::string::npos;
    return n;
  }();
  EXPECT_EQ(rec.points.size() + rejected, delivered.size()) << logs.str();
  EXPECT_NE(logs.str().find("resumed " + std::to_string(first_run_confirmed) +
                            " points"),
            std::string::npos);
}

TEST(AcquireEndToEndTest, SigkillKeepsEveryConfirmedPoint) {
  const RunDirs r = MakeRun("sigkill");
  Child sim(SimArgs(r, {"--stations", "1", "--press-interval", "0.03"}),
            r.dir + "/sim.log");
  ASSERT_TRUE(WaitForFile(r.tty, 10.0));
  Child acq(AcqArgs(r, {}), r.dir + "/acq.log");
  ASSERT_TRUE(acq.ReadUntil(
      [](const std::string& out) { return CountLines(out, "accepted ") >= 12; },
      30.0));
  acq.Signal(SIGKILL);
  EXPECT_EQ(acq.Wait(10.0), 128 + SIGKILL);
  const std::vector<std::string> confirmed = ConfirmedCoordinates(acq.output());
  const std::vector<std::string> journal = JournalPointLines(r.session);
  ASSERT_GE(confirmed.size(), 12u);
  // Every confirmed point is on disk (the journal may hold at most one more:
  // synced but killed before its confirmation was printed).
  ASSERT_GE(journal.size(), confirmed.size());
  ASSERT_LE(journal.size(), confirmed.size() + 1);
  for (size_t i = 0; i < confirmed.size(); ++i)
    EXPECT_EQ(journal[i], confirmed[i]);
  sim.Wait(10.0);
}

// A large plant: half digitized, transmitter moved (shifted and turned 20
// degrees), reference marks before and after, the rest digitized with
// --relocate. Every point lands in the original plant frame.
TEST(AcquireEndToEndTest, TransmitterRelocationKeepsThePlantFrame) {
  const RunDirs r = MakeRun("relocation");
  const std::vector<Eigen::Vector3d> script = ScriptPoints();
  const std::string marks = r.dir + "/marks_script.txt";
  std::ofstream(marks)
      << "# units: m\n0.3 0 0\n0 0.3 0\n-0.2 -0.2 0.1\n0.1 0.1 0.5\n";
  const std::vector<std::string> moved = {"--origin", "0.55,0.1,-0.5",
                                          "--yaw-deg", "20"};
  auto digitize = [&](const std::string& script_path,
                      std::vector<std::string> sim_extra,
                      std::vector<std::string> acq_extra, int expect,
                      const std::string& tag) {
    std::vector<std::string> sa = SimArgs(r, sim_extra);
    sa[2] = script_path;
    Child sim(sa, r.dir + "/sim_" + tag + ".log");
    if (!WaitForFile(r.tty, 10.0)) return false;
    Child acq(AcqArgs(r, acq_extra), r.dir + "/acq_" + tag + ".log");
    const bool ok = acq.ReadUntil(
        [&](const std::string& out) {
          return CountLines(out, "accepted ") >= expect;
        },
        30.0);
    acq.Signal(SIGINT);
    acq.Wait(10.0);
    sim.Wait(10.0);
    return ok;
  };
  ASSERT_TRUE(digitize(Script(), {"--stations", "1", "--hangup-after", "14"},
                       {}, 14, "part1"));
  ASSERT_TRUE(digitize(marks, {"--stations", "1"},
                       {"--marks", "-o", r.dir + "/before.txt"}, 4, "before"));
  std::vector<std::string> after_sim = {"--stations", "1"};
  after_sim.insert(after_sim.end(), moved.begin(), moved.end());
  ASSERT_TRUE(digitize(marks, after_sim,
                       {"--marks", "-o", r.dir + "/after.txt"}, 4, "after"));
  std::vector<std::string> part2 = after_sim;
  part2.insert(part2.end(), {"--first-press", "14"});
  ASSERT_TRUE(digitize(
      Script(), part2,
      {"--resume", "--relocate", r.dir + "/before.txt," + r.dir + "/after.txt"},
      static_cast<int>(script.size()) - 14, "part2"));
  DigitizerRecording rec;
  ASSERT_TRUE(ReadDigitizerText(r.session, &rec).ok());
  ASSERT_EQ(rec.points.size(), script.size());
  std::vector<Eigen::Vector3d> got;
  for (const auto& p : rec.points) got.push_back(p.position);
  const ErrorStats e = CompareToScript(got, script);
  std::printf("[relocation] error vs script: RMS %.2f mm, max %.2f mm\n",
              e.rms_m * 1e3, e.max_m * 1e3);
  EXPECT_LT(e.rms_m * 1e3, 5.0);
  EXPECT_LT(e.max_m * 1e3, 10.0);
  // The move matters: the same marks read decimetres apart in the two
  // transmitter placements.
  DigitizerRecording before, after;
  ASSERT_TRUE(ReadDigitizerText(r.dir + "/before.txt", &before).ok());
  ASSERT_TRUE(ReadDigitizerText(r.dir + "/after.txt", &after).ok());
  ASSERT_EQ(before.points.size(), 4u);
  ASSERT_EQ(after.points.size(), 4u);
  EXPECT_GT((before.points[3].position - after.points[3].position).norm(), 0.1);
}

TEST(AcquireCliTest, BadDeviceAndExistingSession) {
  const std::string dir = testing::TempDir("acquire_cli");
  auto res = testing::RunCommand(testing::PlantkitExecutable() +
                                 " acquire --device bogus -o " + dir +
                                 "/s.txt </dev/null");
  EXPECT_EQ(res.exit_code, 2) << res.output;
  EXPECT_NE(res.output.find("bogus"), std::string::npos);
  res = testing::RunCommand(testing::PlantkitExecutable() +
                            " acquire --device serial:" + dir + "/missing -o " +
                            dir + "/s2.txt </dev/null");
  EXPECT_EQ(res.exit_code, 2) << res.output;
  EXPECT_NE(res.output.find("missing"), std::string::npos);
  std::ofstream(dir + "/exists.txt") << "# units: m\n0 0 0\n";
  res = testing::RunCommand(testing::PlantkitExecutable() +
                            " acquire --device serial:" + dir + "/missing -o " +
                            dir + "/exists.txt </dev/null");
  EXPECT_EQ(res.exit_code, 2) << res.output;
  EXPECT_NE(res.output.find("--resume"), std::string::npos);
}

}  // namespace
}  // namespace plantkit
