// plantkit acquire: digitize a plant with a Polhemus stylus, one press per
// node, following the measurement regulation, and in leaf mode the leaves of
// the node pressed last; every accepted point is on disk before it is
// confirmed.
#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_util.h"
#include "commands.h"
#include "plantkit/acquisition/byte_transport.h"
#include "plantkit/acquisition/digitizing_session.h"
#include "plantkit/data_formats/digitizer_text.h"
#include "plantkit/geometry/rigid_transform.h"
#include "plantkit/reconstruct/measurement_regulation.h"

namespace plantkit {
namespace cli {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void OnSignal(int) { g_stop.store(true); }

// The measurement regulation behind the session's PressSink interface (the
// acquisition module itself does not depend on reconstruct).
class RegulationSink : public PressSink {
 public:
  explicit RegulationSink(const MeasurementRegulationOptions& options)
      : regulation_(options) {}
  Status Accept(const Eigen::Vector3d& p,
                int press_number,
                std::string* description) override {
    PressOutcome outcome;
    Status s = regulation_.AddPoint(p, press_number, &outcome);
    if (s.ok()) {
      *description = std::string(plantkit::ToString(outcome.kind)) + ": " +
                     outcome.ToString();
    }
    return s;
  }
  Status AcceptLeaf(PressRole role,
                    const Eigen::Vector3d& p,
                    const Eigen::Vector3d* angles_deg,
                    int press_number,
                    std::string* description) override {
    const PressKind kind = role == PressRole::kLeafBase ? PressKind::kLeafBase
                           : role == PressRole::kLeafTip
                               ? PressKind::kLeafTip
                               : PressKind::kLeafWidth;
    PressOutcome outcome;
    Status s = regulation_.AddLeafPoint(kind, p, angles_deg, press_number, "",
                                        &outcome);
    if (s.ok()) {
      *description = std::string(plantkit::ToString(outcome.kind)) + ": " +
                     outcome.ToString();
    }
    return s;
  }
  Status Undo() override { return regulation_.Undo(); }
  const MeasurementRegulation& regulation() const { return regulation_; }

 private:
  MeasurementRegulation regulation_;
};

// Reference marks for a transmitter relocation: every press is kept.
class MarksSink : public PressSink {
 public:
  Status Accept(const Eigen::Vector3d&,
                int press_number,
                std::string* description) override {
    *description = "reference mark " + std::to_string(press_number);
    ++count_;
    return Status::Ok();
  }
  Status Undo() override {
    --count_;
    return Status::Ok();
  }

 private:
  int count_ = 0;
};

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

// With an interactive terminal on stdin, a line "u" undoes the last point and
// a line "l" switches node/leaf mode. Never required: without a terminal
// nothing is read.
char KeyPressed() {
  if (!isatty(STDIN_FILENO)) return 0;
  pollfd p{STDIN_FILENO, POLLIN, 0};
  if (poll(&p, 1, 0) <= 0 || !(p.revents & POLLIN)) return 0;
  char buf[64];
  const ssize_t n = read(STDIN_FILENO, buf, sizeof(buf));
  return n > 0 ? buf[0] : 0;
}

}  // namespace

int RunAcquire(int argc, char** argv) {
  CLI::App app{
      "Digitize a plant with a Polhemus PATRIOT/LIBERTY stylus: press the tip "
      "on each node, branch by branch, base to tip; press the tip twice to "
      "end a branch; the first press of the next branch is its insertion "
      "point on a digitized axis. Each accepted point is appended to the "
      "session file (digitizer text, metres, Z up) and synced to disk before "
      "it is confirmed. Leaf mode (key l + Enter, or a double click of the "
      "stylus button) records the leaves of the node pressed last: base, "
      "blade tip, margin at the widest, next leaf; switch back for the next "
      "node. Ctrl-C ends the session; --resume continues it.",
      "acquire"};
  std::string device, output, format = "binary", units = "cm", mode = "point",
                              origin = "0,0,0", relocate;
  bool resume = false, reference = false, marks = false, json = false;
  double end_tol_mm = 5.0, insertion_tol_mm = 30.0, click_ms = 300.0;
  app.add_option("--device", device,
                 "serial:/dev/ttyUSB0, usb, usb:SERIAL or replay:FILE")
      ->required();
  app.add_option("-o,--output", output, "session file (digitizer text)")
      ->required();
  app.add_flag("--resume", resume, "continue an existing session file");
  app.add_option("--format", format, "tracker records: binary or ascii");
  app.add_option("--units", units, "tracker units: cm or in");
  app.add_option("--mode", mode,
                 "stylus: point (one record per press) or marker (60 Hz, "
                 "button flag)");
  app.add_flag("--reference", reference,
               "a second sensor on station 2 is fixed to the pot: compensate "
               "its motion");
  app.add_option("--origin", origin,
                 "[m] x,y,z of the plant origin in the transmitter frame "
                 "(x forward, y left, z up)");
  app.add_flag("--marks", marks,
               "record reference marks for a transmitter relocation (no "
               "regulation)");
  app.add_option("--relocate", relocate,
                 "BEFORE,AFTER mark files: the transmitter moved; map new "
                 "presses into the session frame (with --resume)");
  app.add_option("--end-tolerance-mm", end_tol_mm,
                 "[mm] a press this close to the previous one ends the branch");
  app.add_option("--insertion-tolerance-mm", insertion_tol_mm,
                 "[mm] an insertion point must lie this close to an axis");
  app.add_option("--click-ms", click_ms,
                 "[ms] two stylus presses this close in time (and within 1 "
                 "cm) are a double click that switches node/leaf mode; 0 = "
                 "key only");
  app.add_flag("--json", json, "print a JSON summary on stdout at the end");
  int exit_code = 0;
  if (!ParseArgs(app, argc, argv, &exit_code)) return exit_code;

  DigitizingSessionOptions options;
  std::string error;
  if (!FromString(format, &options.format)) {
    return Fail("acquire", Status::InvalidInput("--format '" + format +
                                                "': expected binary or ascii"));
  }
  if (!FromString(units, &options.units)) {
    return Fail("acquire", Status::InvalidInput("--units '" + units +
                                                "': expected cm or in"));
  }
  if (!FromString(mode, &options.stylus_mode)) {
    return Fail("acquire", Status::InvalidInput("--mode '" + mode +
                                                "': expected point or marker"));
  }
  if (!ParseVector(origin, &options.origin_m)) {
    return Fail("acquire", Status::InvalidInput("--origin '" + origin +
                                                "': expected x,y,z"));
  }
  options.use_reference = reference;
  if (!(click_ms >= 0 && click_ms <= 2000)) {
    std::ostringstream v;
    v << click_ms;
    return Fail("acquire", Status::InvalidInput(
                               "--click-ms " + v.str() +
                               ": expected 0 (no stylus pattern) to 2000 ms"));
  }
  // Reference marks are points only: no leaf mode, no switch pattern.
  options.switch_click_s = marks ? 0.0 : click_ms / 1000.0;
  MeasurementRegulationOptions reg;
  reg.end_of_branch_tolerance = end_tol_mm / 1000.0;
  reg.insertion_tolerance = insertion_tol_mm / 1000.0;
  if (!reg.IsValid(&error)) return Fail("acquire", Status::InvalidInput(error));
  if (!relocate.empty() && !resume) {
    return Fail("acquire", Status::InvalidInput(
                               "--relocate continues a session: add --resume"));
  }

  std::unique_ptr<PressSink> sink;
  if (marks) {
    sink = std::make_unique<MarksSink>();
  } else {
    sink = std::make_unique<RegulationSink>(reg);
  }
  // Fail before creating the session file: bad input leaves no output.
  if (!resume && access(output.c_str(), F_OK) == 0) {
    return Fail(
        "acquire",
        Status::InvalidInput(output + ": session file exists; use --resume to "
                                      "continue it or choose another -o"));
  }
  std::unique_ptr<ByteTransport> transport;
  Status s = OpenTransport(device, &transport);
  if (!s.ok()) return Fail("acquire", s);
  SessionJournal journal;
  JournalContents contents;
  s = journal.Open(output, resume, &contents);
  if (!s.ok()) return Fail("acquire", s);
  for (const std::string& w : contents.warnings) {
    std::cerr << "plantkit acquire: warning: " << w << "\n";
  }
  if (!relocate.empty()) {
    const size_t comma = relocate.find(',');
    DigitizerRecording before, after;
    if (comma == std::string::npos) {
      return Fail("acquire", Status::InvalidInput("--relocate '" + relocate +
                                                  "': expected BEFORE,AFTER"));
    }
    s = ReadDigitizerText(relocate.substr(0, comma), &before);
    if (s.ok()) s = ReadDigitizerText(relocate.substr(comma + 1), &after);
    if (!s.ok()) return Fail("acquire", s);
    std::vector<Eigen::Vector3d> from, to;
    for (const auto& p : after.points) from.push_back(p.position);
    for (const auto& p : before.points) to.push_back(p.position);
    Eigen::Isometry3d move;
    RigidFitSummary fit;
    s = FitRigidTransform(from, to, &move, &fit);
    if (!s.ok()) {
      return Fail("acquire",
                  Status::InvalidInput("relocation marks '" + relocate +
                                       "': " + s.message()));
    }
    contents.transform = contents.transform * move;
    s = journal.AppendTransform(contents.transform);
    if (!s.ok()) return Fail("acquire", s);
    std::cerr << "plantkit acquire: transmitter relocation from "
              << fit.num_points << " marks, residual RMS " << fit.rms_m * 1000.0
              << " mm (max " << fit.max_m * 1000.0 << " mm)\n";
  }

  auto on_event = [](const SessionEvent& e) {
    char xyz[96];
    std::snprintf(xyz, sizeof(xyz), "%.6f %.6f %.6f", e.point_m.x(),
                  e.point_m.y(), e.point_m.z());
    switch (e.kind) {
      case SessionEvent::Kind::kAccepted:
        std::cout << "accepted " << e.press_number << " at " << xyz << " m";
        if (e.distance_m >= 0) {
          char d[32];
          std::snprintf(d, sizeof(d), "%.1f", e.distance_m * 1000.0);
          std::cout << ", " << d << " mm from previous";
        }
        std::cout << "; " << e.message << std::endl;
        break;
      case SessionEvent::Kind::kUndone:
        std::cout << "undone " << e.press_number << " at " << xyz << " m"
                  << std::endl;
        break;
      case SessionEvent::Kind::kRejected:
        std::cerr << "plantkit acquire: press rejected: " << e.message
                  << std::endl;
        break;
      case SessionEvent::Kind::kWarning:
        std::cerr << "plantkit acquire: warning: " << e.message << std::endl;
        break;
      case SessionEvent::Kind::kInfo:
        std::cerr << "plantkit acquire: " << e.message << std::endl;
        break;
      case SessionEvent::Kind::kMode:
        std::cout << "mode " << e.message << std::endl;
        break;
    }
  };
  DigitizingSession session(options, transport.get(), sink.get(), &journal,
                            on_event);
  s = session.Resume(contents);
  if (!s.ok()) return Fail("acquire", s);
  if (resume) {
    std::cerr << "plantkit acquire: resumed " << contents.points.size()
              << " points and "
              << contents.records.size() - contents.points.size()
              << " leaf records from " << output << " ("
              << (session.leaf_mode().leaf_mode() ? "leaf" : "node")
              << " mode, next press: "
              << plantkit::ToString(session.leaf_mode().next()) << ")\n";
  }
  struct sigaction sa {};
  sa.sa_handler = OnSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
  s = session.Initialize();
  if (s.ok()) s = session.RunWithKeys(&g_stop, KeyPressed);
  const DigitizingSessionSummary& sum = session.summary();
  std::cerr << "plantkit acquire: " << journal.num_points() << " points and "
            << journal.num_leaf_records() << " leaf records in " << output
            << " (" << sum.accepted << " accepted this run, " << sum.rejected
            << " rejected, " << sum.undone << " undone; "
            << sum.stream.bytes_discarded << " unreadable bytes skipped)\n";
  if (json) {
    nlohmann::json j;
    j["output"] = output;
    j["points"] = journal.num_points();
    j["accepted"] = sum.accepted;
    j["rejected"] = sum.rejected;
    j["undone"] = sum.undone;
    j["resumed"] = sum.resumed;
    j["leaf_records"] = journal.num_leaf_records();
    j["mode_switches"] = sum.mode_switches;
    j["bytes_discarded"] = sum.stream.bytes_discarded;
    j["device"] = sum.device;
    j["ok"] = s.ok();
    if (!s.ok()) j["error"] = s.message();
    std::cout << j.dump() << std::endl;
  }
  if (!s.ok() && !resume && journal.num_points() == 0) {
    // Nothing was measured: remove the header-only session this run created
    // (O_EXCL above), so a failed start leaves no output.
    ::unlink(output.c_str());
    std::cerr << "plantkit acquire: " << s.message() << "\n"
              << "plantkit acquire: no point was recorded; " << output
              << " not created\n";
    return s.code() == StatusCode::kInvalidInput ? kExitBadInput : kExitFailure;
  }
  if (!s.ok()) {
    std::cerr << "plantkit acquire: " << s.message() << "\n"
              << "plantkit acquire: every confirmed point is saved in "
              << output << "; reconnect and run again with --resume\n";
    return s.code() == StatusCode::kInvalidInput ? kExitBadInput : kExitFailure;
  }
  return kExitOk;
}

}  // namespace cli
}  // namespace plantkit
