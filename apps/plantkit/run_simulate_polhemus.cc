// plantkit simulate-polhemus: a PATRIOT on a pseudo-terminal, pressing the
// stylus at the points of a digitizer text file.
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_util.h"
#include "commands.h"
#include "plantkit/acquisition/polhemus_simulator.h"
#include "plantkit/data_formats/digitizer_text.h"

namespace plantkit {
namespace cli {
namespace {

bool ParseVector(const std::string& text, Eigen::Vector3d* v) {
  std::istringstream s(text);
  s.imbue(std::locale::classic());
  char c1 = 0, c2 = 0;
  double x, y, z;
  if (!(s >> x >> c1 >> y >> c2 >> z) || c1 != ',' || c2 != ',') return false;
  std::string rest;
  if (s >> rest) return false;
  *v = Eigen::Vector3d(x, y, z);
  return true;
}

// The target of the symlink at `path`, or "" when `path` is not a symlink.
std::string ReadLink(const std::string& path) {
  char buffer[4096];
  const ssize_t n = ::readlink(path.c_str(), buffer, sizeof buffer - 1);
  return n > 0 ? std::string(buffer, static_cast<size_t>(n)) : std::string();
}

Status CheckLinkPath(const std::string& link) {
  struct stat st;
  if (::lstat(link.c_str(), &st) != 0) return Status::Ok();  // nothing there
  if (S_ISLNK(st.st_mode) && ReadLink(link).rfind("/dev/pts/", 0) == 0)
    return Status::Ok();  // a stale link of an earlier simulator
  return Status::InvalidInput(
      link +
      ": --link path exists and is not a simulator's terminal link; "
      "refusing to remove it");
}

}  // namespace

int RunSimulatePolhemus(int argc, char** argv) {
  CLI::App app{
      "Simulate a Polhemus PATRIOT on a pseudo-terminal: it answers the "
      "command set and presses the stylus at each point of SCRIPT (a digitizer "
      "text file, plant frame); before leaf records it double-clicks the "
      "button to switch the session to leaf mode, and back before the next "
      "node. Prints the terminal path on stdout, one event per line on "
      "stderr, and exits by itself.",
      "simulate-polhemus"};
  std::string script, link, origin = "0.4,0,-0.6", json_out;
  PolhemusSimulatorOptions o;
  double bias_mm = o.bias_rms_m * 1000.0;
  app.add_option("script", script, "digitizer text file with the presses")
      ->required();
  app.add_option("--link", link,
                 "also create this symlink to the terminal (removed at exit)");
  app.add_option("--seed", o.seed, "random seed of the error model and faults");
  app.add_option("--stations", o.stations,
                 "1 = stylus, 2 = stylus + reference");
  app.add_option(
      "--origin", origin,
      "[m] x,y,z of the plant origin in the transmitter frame, Z up");
  app.add_option(
      "--yaw-deg", o.plant_yaw_deg,
      "[deg] plant rotation about the vertical (a moved transmitter)");
  app.add_option("--bias-rms-mm", bias_mm, "[mm] RMS of the repeatable bias");
  app.add_option("--jitter-per-m", o.jitter_per_m,
                 "[m/m] jitter standard deviation per metre of range");
  app.add_option("--bump-after", o.bump_after_press,
                 "move the pot after this press (tests motion compensation)");
  app.add_option("--first-press", o.first_press,
                 "0-based index of the first press, leaf records counted (to "
                 "resume)");
  app.add_option("--click-gap", o.switch_click_gap_s,
                 "[s] between the two clicks of a node/leaf mode switch");
  app.add_option("--press-interval", o.press_interval_s, "[s] between presses");
  app.add_option("--start-delay", o.start_delay_s,
                 "[s] of host silence before the first press");
  app.add_option("--linger", o.linger_s,
                 "[s] to keep serving after the script");
  app.add_option("--timeout", o.timeout_s, "[s] hard limit");
  app.add_option("--garbage", o.garbage_probability,
                 "probability of random bytes before a press record");
  app.add_option("--drop", o.drop_probability,
                 "probability of a dropped press");
  app.add_option("--truncate", o.truncate_probability,
                 "probability of a truncated press record");
  app.add_option("--hangup-after", o.hangup_after_presses,
                 "hang up after this many presses");
  app.add_option("--summary-json", json_out,
                 "write the fate of every press to this JSON file at exit");
  int exit_code = 0;
  if (!ParseArgs(app, argc, argv, &exit_code)) return exit_code;
  if (!ParseVector(origin, &o.plant_origin_m)) {
    return Fail(
        "simulate-polhemus",
        Status::InvalidInput("--origin '" + origin + "': expected x,y,z"));
  }
  o.bias_rms_m = bias_mm / 1000.0;
  DigitizerRecording rec;
  Status s = ReadDigitizerText(script, &rec);
  if (!s.ok()) return Fail("simulate-polhemus", s);
  // Press order: each point, then the leaf records that follow it (the
  // simulator switches the session to leaf mode and back as needed).
  size_t next_leaf = 0;
  bool any_leaf = !rec.leaves.empty();
  auto press = [&](const Eigen::Vector3d& p, PressRole role,
                   const Eigen::Vector3d& angles) {
    o.presses.push_back(p);
    if (any_leaf) {
      o.press_roles.push_back(role);
      o.press_angles_deg.push_back(angles);
    }
  };
  for (size_t i = 0; i < rec.points.size(); ++i) {
    const DigitizerPoint& p = rec.points[i];
    press(p.position, PressRole::kNode,
          p.has_angles ? p.angles_deg : Eigen::Vector3d::Zero());
    for (; next_leaf < rec.leaves.size() &&
           rec.leaves[next_leaf].after_points == static_cast<int>(i + 1);
         ++next_leaf) {
      const DigitizerLeaf& leaf = rec.leaves[next_leaf];
      if (leaf.has_width_point && !leaf.has_tip) {
        return Fail("simulate-polhemus",
                    Status::InvalidInput(FileLineMessage(
                        script, leaf.width_line,
                        "leaf_width without a leaf_tip: a session records "
                        "base, tip, width in this order")));
      }
      const Eigen::Vector3d angles =
          leaf.has_angles ? leaf.angles_deg : Eigen::Vector3d::Zero();
      press(leaf.base, PressRole::kLeafBase, angles);
      if (leaf.has_tip) press(leaf.tip, PressRole::kLeafTip, angles);
      if (leaf.has_width_point)
        press(leaf.width_point, PressRole::kLeafWidth, angles);
    }
  }
  std::string error;
  if (!o.IsValid(&error)) {
    return Fail("simulate-polhemus", Status::InvalidInput(error));
  }
  // The simulator never removes a file it did not create: an existing --link
  // path is refused unless it is a stale link of an earlier simulator (a
  // symlink into /dev/pts/).
  if (!link.empty()) {
    Status link_ok = CheckLinkPath(link);
    if (!link_ok.ok()) return Fail("simulate-polhemus", link_ok);
  }
  std::string created_link_target;
  std::signal(SIGPIPE, SIG_IGN);
  PolhemusSimulatorSummary summary;
  s = RunPolhemusSimulatorOnPty(
      o,
      [&](const std::string& path) {
        if (!link.empty() && CheckLinkPath(link).ok()) {
          if (!ReadLink(link).empty()) unlink(link.c_str());
          if (symlink(path.c_str(), link.c_str()) != 0) {
            std::cerr << "plantkit simulate-polhemus: cannot create " << link
                      << "\n";
          } else {
            created_link_target = path;
          }
        }
        std::cout << path << std::endl;
      },
      [](const std::string& line) {
        std::cerr << "simulate-polhemus: " << line << std::endl;
      },
      &summary);
  // Only the link this run made, and only if it still points where we set it.
  if (!created_link_target.empty() && ReadLink(link) == created_link_target)
    unlink(link.c_str());
  if (!json_out.empty()) {
    nlohmann::json j;
    j["presses_made"] = summary.presses_made;
    j["switches_made"] = summary.switches_made;
    j["records_sent"] = summary.records_sent;
    j["garbage_bursts"] = summary.garbage_bursts;
    j["hung_up"] = summary.hung_up;
    j["peer_closed"] = summary.peer_closed;
    nlohmann::json fates = nlohmann::json::array();
    for (const auto& [index, fate] : summary.fates) {
      fates.push_back({{"press", index}, {"fate", ToString(fate)}});
    }
    j["fates"] = fates;
    std::ofstream out(json_out);
    out << j.dump(1) << "\n";
  }
  return Fail("simulate-polhemus", s);
}

}  // namespace cli
}  // namespace plantkit
