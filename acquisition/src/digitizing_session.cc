#include "plantkit/acquisition/digitizing_session.h"

#include <errno.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <sstream>
#include <thread>
#include <utility>

#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/data_formats/digitizer_text.h"

namespace plantkit {
namespace {

// Transmitter frame (+Z down, +Y right) to the same frame turned Z up.
const Eigen::Matrix3d& ZFlip() {
  static const Eigen::Matrix3d m = Eigen::Vector3d(1, -1, -1).asDiagonal();
  return m;
}

std::string Errno() { return std::strerror(errno); }

std::string FormatNumbers(const double* v, int n) {
  std::ostringstream s;
  s.precision(9);
  for (int i = 0; i < n; ++i) s << (i ? " " : "") << v[i];
  return s.str();
}

bool ParseNumbers(const std::string& text, int n, double* v) {
  std::istringstream s(text);
  s.imbue(std::locale::classic());
  for (int i = 0; i < n; ++i) {
    if (!(s >> v[i])) return false;
  }
  std::string rest;
  return !(s >> rest);
}

double Seconds() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

// Reads the journal text, cutting a torn last line; parses the points and our
// comment lines.
Status ParseJournal(const std::string& path,
                    std::string* text,
                    JournalContents* contents,
                    size_t* keep_bytes) {
  *contents = JournalContents();
  Status s = ReadFileToString(path, text);
  if (!s.ok()) return s;
  *keep_bytes = text->size();
  if (!text->empty() && text->back() != '\n') {
    const size_t cut = text->rfind('\n');
    *keep_bytes = cut == std::string::npos ? 0 : cut + 1;
    const int line = static_cast<int>(std::count(
                         text->begin(), text->begin() + *keep_bytes, '\n')) +
                     1;
    contents->warnings.push_back(FileLineMessage(
        path, line,
        "torn last line '" + text->substr(*keep_bytes) +
            "' dropped (it was never confirmed; the write was interrupted)"));
    text->resize(*keep_bytes);
  }
  DigitizerRecording rec;
  s = ParseDigitizerText(*text, path, &rec);
  if (!s.ok()) return s;
  // Press order: each point, then the leaf records that follow it.
  size_t next_leaf = 0;
  for (size_t i = 0; i < rec.points.size(); ++i) {
    const DigitizerPoint& p = rec.points[i];
    contents->points.push_back(p.position);
    contents->lines.push_back(p.line);
    JournalRecord node;
    node.point_m = p.position;
    node.line = p.line;
    contents->records.push_back(node);
    for (; next_leaf < rec.leaves.size() &&
           rec.leaves[next_leaf].after_points == static_cast<int>(i + 1);
         ++next_leaf) {
      const DigitizerLeaf& leaf = rec.leaves[next_leaf];
      JournalRecord r;
      r.role = PressRole::kLeafBase;
      r.point_m = leaf.base;
      r.has_angles = leaf.has_angles;
      r.angles_deg = leaf.angles_deg;
      r.line = leaf.line;
      contents->records.push_back(r);
      if (leaf.has_tip) {
        contents->records.push_back({PressRole::kLeafTip, leaf.tip, false,
                                     Eigen::Vector3d::Zero(), leaf.tip_line});
      }
      if (leaf.has_width_point) {
        contents->records.push_back({PressRole::kLeafWidth, leaf.width_point,
                                     false, Eigen::Vector3d::Zero(),
                                     leaf.width_line});
      }
    }
  }
  std::istringstream lines(*text);
  std::string line;
  int number = 0;
  while (std::getline(lines, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    double v[12];
    if (line.rfind("# reference:", 0) == 0) {
      if (!ParseNumbers(line.substr(12), 7, v)) {
        return Status::InvalidInput(
            FileLineMessage(path, number, "bad reference pose"));
      }
      ReferencePose pose;
      pose.position_m = Eigen::Vector3d(v[0], v[1], v[2]);
      pose.orientation =
          Eigen::Quaterniond(v[3], v[4], v[5], v[6]).normalized();
      contents->reference = pose;
    } else if (line.rfind("# transform:", 0) == 0) {
      if (!ParseNumbers(line.substr(12), 12, v)) {
        return Status::InvalidInput(
            FileLineMessage(path, number, "bad transform"));
      }
      Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) t.linear()(r, c) = v[r * 3 + c];
        t.translation()[r] = v[9 + r];
      }
      contents->transform = t;
    }
  }
  return Status::Ok();
}

}  // namespace

// ----------------------------------------------------------------- journal --

SessionJournal::~SessionJournal() {
  if (file_ != nullptr) std::fclose(file_);
}

Status ReadJournal(const std::string& path, JournalContents* contents) {
  std::string text;
  size_t keep = 0;
  return ParseJournal(path, &text, contents, &keep);
}

Status SessionJournal::Open(const std::string& path,
                            bool resume,
                            JournalContents* contents) {
  path_ = path;
  *contents = JournalContents();
  if (resume) {
    std::string text;
    size_t keep = 0;
    Status s = ParseJournal(path, &text, contents, &keep);
    if (!s.ok()) return s;
    struct stat st;
    if (stat(path.c_str(), &st) == 0 &&
        static_cast<size_t>(st.st_size) != keep) {
      if (truncate(path.c_str(), static_cast<off_t>(keep)) != 0) {
        return Status::IoError(path +
                               ": cannot cut the torn last line: " + Errno());
      }
    }
    const int fd = open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    if (fd < 0)
      return Status::IoError(path + ": cannot open for appending: " + Errno());
    file_ = fdopen(fd, "a");
    num_points_ = static_cast<int>(contents->points.size());
    roles_.clear();
    for (const JournalRecord& r : contents->records) roles_.push_back(r.role);
    return file_ ? Status::Ok()
                 : Status::IoError(path + ": fdopen: " + Errno());
  }
  const int fd =
      open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    if (errno == EEXIST) {
      return Status::InvalidInput(
          path +
          ": session file exists; use --resume to continue it "
          "or choose another -o");
    }
    return Status::IoError(path + ": cannot create: " + Errno());
  }
  file_ = fdopen(fd, "a");
  if (file_ == nullptr) return Status::IoError(path + ": fdopen: " + Errno());
  Status s = AppendLine(DigitizerTextHeader());
  if (!s.ok()) return s;
  // Make the new directory entry durable too.
  std::string dir = path.substr(0, path.find_last_of('/') + 1);
  if (dir.empty()) dir = ".";
  const int dfd = open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    fsync(dfd);
    close(dfd);
  }
  return Status::Ok();
}

Status SessionJournal::AppendLine(const std::string& line) {
  if (file_ == nullptr) return Status::Internal("journal not open");
  // One fputs per line so that a crash leaves at most one torn line.
  if (std::fputs(line.c_str(), file_) < 0 || std::fflush(file_) != 0 ||
      fsync(fileno(file_)) != 0) {
    return Status::IoError(path_ + ": cannot write the journal: " + Errno());
  }
  return Status::Ok();
}

Status SessionJournal::AppendPoint(const Eigen::Vector3d& point_m) {
  DigitizerPoint p;
  p.position = point_m;
  Status s = AppendLine(FormatDigitizerLine(p));
  if (s.ok()) {
    ++num_points_;
    roles_.push_back(PressRole::kNode);
  }
  return s;
}

Status SessionJournal::AppendLeaf(PressRole role,
                                  const Eigen::Vector3d& point_m,
                                  const Eigen::Vector3d* angles_deg) {
  if (role == PressRole::kNode) return AppendPoint(point_m);
  // The same line FormatDigitizerLeafLines writes for this part.
  DigitizerPoint p;
  p.position = point_m;
  if (role == PressRole::kLeafBase && angles_deg != nullptr) {
    p.has_angles = true;
    p.angles_deg = *angles_deg;
  }
  Status s =
      AppendLine(std::string(ToString(role)) + " " + FormatDigitizerLine(p));
  if (s.ok()) roles_.push_back(role);
  return s;
}

Status SessionJournal::AppendUndo() {
  Status s = AppendLine("# undo\n");
  if (s.ok() && !roles_.empty()) {
    if (roles_.back() == PressRole::kNode) --num_points_;
    roles_.pop_back();
  }
  return s;
}

Status SessionJournal::AppendReference(const ReferencePose& pose) {
  const double v[7] = {pose.position_m.x(),  pose.position_m.y(),
                       pose.position_m.z(),  pose.orientation.w(),
                       pose.orientation.x(), pose.orientation.y(),
                       pose.orientation.z()};
  return AppendLine("# reference: " + FormatNumbers(v, 7) + "\n");
}

Status SessionJournal::AppendTransform(const Eigen::Isometry3d& t) {
  double v[12];
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) v[r * 3 + c] = t.linear()(r, c);
    v[9 + r] = t.translation()[r];
  }
  return AppendLine("# transform: " + FormatNumbers(v, 12) + "\n");
}

Status SessionJournal::AppendComment(const std::string& text) {
  return AppendLine("# " + text + "\n");
}

// ----------------------------------------------------------------- session --

Status PressSink::AcceptLeaf(PressRole role,
                             const Eigen::Vector3d&,
                             const Eigen::Vector3d*,
                             int,
                             std::string*) {
  return Status::InvalidInput(std::string("this session takes no leaf "
                                          "presses (") +
                              ToString(role) + ")");
}

bool DigitizingSessionOptions::IsValid(std::string* error) const {
  if (!origin_m.allFinite()) {
    *error = "origin_m: not finite";
    return false;
  }
  if (!hemisphere.allFinite()) {
    *error = "hemisphere: not finite";
    return false;
  }
  if (reply_timeout_ms <= 0) {
    *error = "reply_timeout_ms: " + std::to_string(reply_timeout_ms) +
             " must be > 0";
    return false;
  }
  if (handshake_attempts < 1) {
    *error = "handshake_attempts: " + std::to_string(handshake_attempts) +
             " must be >= 1";
    return false;
  }
  if (reference_timeout_ms <= 0) {
    *error = "reference_timeout_ms: " + std::to_string(reference_timeout_ms) +
             " must be > 0";
    return false;
  }
  if (!(switch_click_s >= 0 && switch_click_s <= 2)) {
    *error =
        "switch_click_s: " + std::to_string(switch_click_s) + " not in [0, 2]";
    return false;
  }
  if (!(switch_click_radius_m > 0 && switch_click_radius_m <= 1)) {
    *error = "switch_click_radius_m: " + std::to_string(switch_click_radius_m) +
             " not in (0, 1]";
    return false;
  }
  if (poll_interval_ms <= 0 || poll_interval_ms > 1000) {
    *error = "poll_interval_ms: " + std::to_string(poll_interval_ms) +
             " not in [1, 1000]";
    return false;
  }
  return true;
}

namespace {
PolhemusStreamOptions StreamOptions(PolhemusFormat format) {
  PolhemusStreamOptions o;
  o.format = format;
  o.items = {polhemus_item::kPosition, polhemus_item::kQuaternion,
             polhemus_item::kStylus, polhemus_item::kCrLf};
  o.max_station = 2;
  return o;
}
}  // namespace

DigitizingSession::DigitizingSession(
    const DigitizingSessionOptions& options,
    ByteTransport* transport,
    PressSink* sink,
    SessionJournal* journal,
    std::function<void(const SessionEvent&)> on_event)
    : options_(options),
      transport_(transport),
      sink_(sink),
      journal_(journal),
      on_event_(std::move(on_event)),
      parser_(StreamOptions(PolhemusFormat::kAscii)) {}

void DigitizingSession::Emit(SessionEvent event) {
  if (on_event_) on_event_(event);
}

Status DigitizingSession::Resume(const JournalContents& contents) {
  reference0_ = contents.reference;
  transform_ = contents.transform;
  for (size_t i = 0; i < contents.records.size(); ++i) {
    const JournalRecord& r = contents.records[i];
    std::string description;
    // Replayed presses are numbered by their journal line, so that the
    // sink's messages name the line the operator can look at.
    const int number = r.line > 0 ? r.line : static_cast<int>(i + 1);
    Status s = r.role == PressRole::kNode
                   ? sink_->Accept(r.point_m, number, &description)
                   : sink_->AcceptLeaf(r.role, r.point_m,
                                       r.has_angles ? &r.angles_deg : nullptr,
                                       number, &description);
    if (!s.ok()) {
      return Status::InvalidInput(
          FileLineMessage(journal_ ? journal_->path() : "journal", r.line,
                          "cannot replay the journal: " + s.message()));
    }
    accepted_.push_back({r.role, r.point_m});
  }
  summary_.resumed = static_cast<int>(contents.records.size());
  leaf_mode_.RestoreAfter(
      accepted_.empty() ? std::nullopt
                        : std::optional<PressRole>(accepted_.back().role));
  return Status::Ok();
}

Status DigitizingSession::Send(const std::string& command) {
  return transport_->Write(command);
}

void DigitizingSession::Drain(int ms) {
  const double end = Seconds() + ms / 1000.0;
  while (Seconds() < end) {
    std::string bytes;
    if (!transport_->Read(10, 4096, &bytes).ok()) return;
  }
  parser_ = PolhemusStreamParser(parser_.options());
}

Status DigitizingSession::WaitForReply(char command,
                                       int timeout_ms,
                                       PolhemusReply* reply) {
  const double end = Seconds() + timeout_ms / 1000.0;
  while (Seconds() < end) {
    std::string bytes;
    Status s = transport_->Read(20, 4096, &bytes);
    if (!s.ok()) return s;
    parser_.Append(bytes);
    PolhemusFrame f;
    while (parser_.Next(&f)) {
      if (f.kind == PolhemusFrame::Kind::kReply && f.reply.command == command) {
        *reply = f.reply;
        return Status::Ok();
      }
    }
  }
  return Status::Unavailable(
      transport_->Describe() +
      ": no reply from the tracker (check power, cable and "
      "baud rate 115200)");
}

Status DigitizingSession::Initialize() {
  std::string error;
  if (!options_.IsValid(&error)) return Status::InvalidInput(error);
  Status s;
  // Stop continuous output, switch to ASCII for the identification.
  s = Send(polhemus_command::SingleRecord());
  if (!s.ok()) return s;
  Drain(100);
  s = Send(polhemus_command::Handshake() +
           polhemus_command::Format(PolhemusFormat::kAscii));
  if (!s.ok()) return s;
  Drain(100);
  parser_.Reconfigure(StreamOptions(PolhemusFormat::kAscii));
  PolhemusReply who;
  for (int attempt = 0; attempt < options_.handshake_attempts; ++attempt) {
    s = Send(polhemus_command::WhoAmI());
    if (!s.ok()) return s;
    s = WaitForReply('v', options_.reply_timeout_ms, &who);
    if (s.ok() || s.code() != StatusCode::kUnavailable ||
        s.message().find("no reply") == std::string::npos)
      break;
    Send(polhemus_command::Handshake());
  }
  if (!s.ok()) return s;
  summary_.device = who.body;
  Emit({SessionEvent::Kind::kInfo, 0, Eigen::Vector3d::Zero(), -1.0,
        "connected to " + transport_->Describe() + ": " + who.body});
  const PolhemusStreamOptions stream = StreamOptions(options_.format);
  std::string config =
      polhemus_command::Units(options_.units) +
      polhemus_command::OutputList(0, stream.items) +
      polhemus_command::Hemisphere(0, options_.hemisphere) +
      polhemus_command::StylusFunction(1, options_.stylus_mode);
  s = Send(config);
  if (!s.ok()) return s;
  if (options_.use_reference) {
    s = Send(polhemus_command::ActiveStations());
    if (!s.ok()) return s;
    PolhemusReply active;
    s = WaitForReply('u', options_.reply_timeout_ms, &active);
    if (!s.ok()) return s;
    const unsigned long mask = std::strtoul(active.body.c_str(), nullptr, 16);
    if ((mask & 0x2) == 0) {
      return Status::Unavailable(
          transport_->Describe() +
          ": --reference needs a second sensor on station 2, "
          "none is active (^U0 = " +
          active.body + ")");
    }
  }
  s = Send(polhemus_command::Format(options_.format));
  if (!s.ok()) return s;
  if (options_.stylus_mode == StylusMode::kMarker) {
    s = Send(polhemus_command::Continuous());
    if (!s.ok()) return s;
  }
  parser_.Reconfigure(stream);
  Emit({SessionEvent::Kind::kInfo, 0, Eigen::Vector3d::Zero(), -1.0,
        std::string("ready: ") + ToString(options_.stylus_mode) + " mode, " +
            ToString(options_.format) + " records" +
            (options_.use_reference ? ", reference sensor on station 2" : "") +
            "; press the stylus on each node"});
  return Status::Ok();
}

ReferencePose DigitizingSession::PoseOf(const PolhemusRecord& r) const {
  ReferencePose pose;
  pose.position_m = r.position.value_or(Eigen::Vector3d::Zero()) *
                    MetresPerUnit(options_.units);
  if (r.quaternion) {
    const Eigen::Vector4d& q = *r.quaternion;
    pose.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
  }
  return pose;
}

Eigen::Vector3d DigitizingSession::ToPlantFrame(
    const PolhemusRecord& stylus, const PolhemusRecord* reference) {
  Eigen::Vector3d s = stylus.position.value_or(Eigen::Vector3d::Zero()) *
                      MetresPerUnit(options_.units);
  if (options_.use_reference && reference != nullptr && reference0_) {
    // Express the press relative to the reference sensor, then put it back
    // where the reference was at the first press: pot motion cancels.
    const ReferencePose now = PoseOf(*reference);
    s = reference0_->orientation *
            (now.orientation.conjugate() * (s - now.position_m)) +
        reference0_->position_m;
  }
  return transform_ * (ZFlip() * s - options_.origin_m);
}

Status DigitizingSession::HandlePress(const PolhemusRecord& stylus,
                                      const PolhemusRecord* reference) {
  SessionEvent rejected;
  rejected.kind = SessionEvent::Kind::kRejected;
  if (!stylus.position) {
    rejected.message = "stylus record without a position";
    Emit(rejected);
    ++summary_.rejected;
    return Status::Ok();
  }
  if (stylus.error != ' ' || (reference && reference->error != ' ')) {
    rejected.message =
        std::string("tracker status '") +
        (stylus.error != ' ' ? stylus.error : reference->error) +
        "' (source fault or outside the mapped area): press again";
    Emit(rejected);
    ++summary_.rejected;
    return Status::Ok();
  }
  if (options_.use_reference) {
    if (reference == nullptr || !reference->position) {
      rejected.message =
          "no reference-sensor record with this press: press again";
      Emit(rejected);
      ++summary_.rejected;
      return Status::Ok();
    }
    if (!reference0_) {
      reference0_ = PoseOf(*reference);
      Status s = journal_->AppendReference(*reference0_);
      if (!s.ok()) return s;
    }
  }
  const Eigen::Vector3d p = ToPlantFrame(stylus, reference);
  const int number = static_cast<int>(accepted_.size()) + 1;
  const PressRole role = leaf_mode_.next();
  Eigen::Vector3d angles = Eigen::Vector3d::Zero();
  const bool has_angles =
      role == PressRole::kLeafBase && StylusAngles(stylus, reference, &angles);
  std::string description;
  Status s = role == PressRole::kNode
                 ? sink_->Accept(p, number, &description)
                 : sink_->AcceptLeaf(role, p, has_angles ? &angles : nullptr,
                                     number, &description);
  if (!s.ok()) {
    if (s.code() != StatusCode::kInvalidInput) return s;
    rejected.point_m = p;
    rejected.message = s.message();
    Emit(rejected);
    ++summary_.rejected;
    return Status::Ok();
  }
  // Nothing measured is lost: on disk before it is confirmed.
  s = role == PressRole::kNode
          ? journal_->AppendPoint(p)
          : journal_->AppendLeaf(role, p, has_angles ? &angles : nullptr);
  if (!s.ok()) {
    sink_->Undo();
    return s;
  }
  SessionEvent accepted;
  accepted.kind = SessionEvent::Kind::kAccepted;
  accepted.press_number = number;
  accepted.role = role;
  accepted.point_m = p;
  accepted.distance_m =
      accepted_.empty() ? -1.0 : (p - accepted_.back().point_m).norm();
  accepted.message = description;
  accepted_.push_back({role, p});
  leaf_mode_.Accepted(role);
  ++summary_.accepted;
  if (role != PressRole::kNode) ++summary_.leaf_records;
  Emit(accepted);
  return Status::Ok();
}

bool DigitizingSession::StylusAngles(const PolhemusRecord& stylus,
                                     const PolhemusRecord* reference,
                                     Eigen::Vector3d* angles_deg) const {
  if (!stylus.quaternion) return false;
  const Eigen::Vector4d& q = *stylus.quaternion;
  Eigen::Matrix3d r = Eigen::Quaterniond(q[0], q[1], q[2], q[3])
                          .normalized()
                          .toRotationMatrix();
  if (options_.use_reference && reference != nullptr && reference0_) {
    // As the position: relative to the reference sensor, put back at its
    // first pose.
    const ReferencePose now = PoseOf(*reference);
    r = reference0_->orientation.toRotationMatrix() *
        now.orientation.conjugate().toRotationMatrix() * r;
  }
  // The relocation rotates the Z-up frame; express it in the source frame.
  r = ZFlip() * transform_.linear() * ZFlip() * r;
  *angles_deg = PolhemusEulerDeg(r);
  return angles_deg->allFinite();
}

void DigitizingSession::SwitchMode(const std::string& how) {
  leaf_mode_.Toggle();
  ++summary_.mode_switches;
  SessionEvent e;
  e.kind = SessionEvent::Kind::kMode;
  e.role = leaf_mode_.next();
  e.message = leaf_mode_.leaf_mode()
                  ? "leaf mode (" + how +
                        "): next press is the base of a leaf of the node "
                        "pressed last, then its blade tip, then its margin "
                        "at the widest"
                  : "node mode (" + how + "): next press is a node";
  Emit(e);
}

Status DigitizingSession::OfferPress(const PolhemusRecord& stylus,
                                     const PolhemusRecord* reference) {
  const bool clickable = options_.switch_click_s > 0 && stylus.position &&
                         stylus.error == ' ' &&
                         (!options_.use_reference ||
                          (reference != nullptr && reference->position &&
                           reference->error == ' '));
  if (!clickable) {
    Status s = FlushPendingPress();
    if (!s.ok()) return s;
    return HandlePress(stylus, reference);
  }
  const double now = Seconds();
  const Eigen::Vector3d p = ToPlantFrame(stylus, reference);
  if (pending_click_) {
    if (now - pending_click_->time_s <= options_.switch_click_s &&
        (p - pending_click_->point_m).norm() <=
            options_.switch_click_radius_m) {
      pending_click_.reset();
      SwitchMode("double click");
      return Status::Ok();
    }
    Status s = FlushPendingPress();
    if (!s.ok()) return s;
  }
  PendingPress pending;
  pending.stylus = stylus;
  if (reference != nullptr) pending.reference = *reference;
  pending.time_s = now;
  pending.point_m = p;
  pending_click_ = pending;
  return Status::Ok();
}

Status DigitizingSession::FlushPendingPress() {
  if (!pending_click_) return Status::Ok();
  const PendingPress p = *pending_click_;
  pending_click_.reset();
  return HandlePress(p.stylus, p.reference ? &*p.reference : nullptr);
}

Status DigitizingSession::UndoLast() {
  if (accepted_.empty()) {
    Emit({SessionEvent::Kind::kWarning, 0, Eigen::Vector3d::Zero(), -1.0,
          "nothing to undo"});
    return Status::Ok();
  }
  Status s = sink_->Undo();
  if (!s.ok()) return s;
  s = journal_->AppendUndo();
  if (!s.ok()) return s;
  SessionEvent e;
  e.kind = SessionEvent::Kind::kUndone;
  e.press_number = static_cast<int>(accepted_.size());
  e.role = accepted_.back().role;
  e.point_m = accepted_.back().point_m;
  e.message = e.role == PressRole::kNode
                  ? "last point undone"
                  : std::string("last ") + ToString(e.role) + " undone";
  leaf_mode_.Undone(e.role);
  accepted_.pop_back();
  ++summary_.undone;
  Emit(e);
  return Status::Ok();
}

Status DigitizingSession::Run(const std::atomic<bool>* stop,
                              const std::function<bool()>& undo_requested) {
  std::function<char()> key;
  if (undo_requested) key = [&] { return undo_requested() ? 'u' : '\0'; };
  return RunWithKeys(stop, key);
}

Status DigitizingSession::RunWithKeys(const std::atomic<bool>* stop,
                                      const std::function<char()>& key) {
  std::optional<PolhemusRecord> pending_stylus;
  double pending_since = 0.0;
  std::optional<PolhemusRecord> latest_reference;
  bool stylus_was_down = false;
  int64_t last_discarded = 0;
  Status result;
  while (stop == nullptr || !stop->load()) {
    const char k = key ? key() : '\0';
    if (k == 'u' || k == 'U' || k == 'l' || k == 'L') {
      // A waiting press is older than the key: take it first.
      Status s = FlushPendingPress();
      if (s.ok()) s = (k == 'u' || k == 'U') ? UndoLast() : Status::Ok();
      if (!s.ok()) return s;
      if (k == 'l' || k == 'L') SwitchMode("key l");
    }
    std::string bytes;
    Status s = transport_->Read(options_.poll_interval_ms, 4096, &bytes);
    if (!s.ok()) {
      result = s;
      break;
    }
    parser_.Append(bytes);
    PolhemusFrame f;
    while (parser_.Next(&f)) {
      if (f.kind != PolhemusFrame::Kind::kRecord) continue;
      const PolhemusRecord& r = f.record;
      if (options_.stylus_mode == StylusMode::kPoint) {
        if (r.station == 1) {
          if (pending_stylus) {
            // A second stylus record before the reference: the previous
            // press lost its reference record.
            s = OfferPress(*pending_stylus, nullptr);
            if (!s.ok()) return s;
            pending_stylus.reset();
          }
          if (options_.use_reference) {
            pending_stylus = r;
            pending_since = Seconds();
          } else {
            s = OfferPress(r, nullptr);
            if (!s.ok()) return s;
          }
        } else if (r.station == 2 && pending_stylus) {
          s = OfferPress(*pending_stylus, &r);
          if (!s.ok()) return s;
          pending_stylus.reset();
        }
      } else {
        if (r.station == 2) {
          latest_reference = r;
          if (pending_stylus) {
            // The reference record of the same frame follows the stylus one.
            s = OfferPress(*pending_stylus, &r);
            if (!s.ok()) return s;
            pending_stylus.reset();
          }
        } else if (r.station == 1) {
          const bool down = r.stylus.value_or(0) == 1;
          if (down && !stylus_was_down) {
            if (options_.use_reference) {
              pending_stylus = r;
              pending_since = Seconds();
            } else {
              s = OfferPress(r, nullptr);
              if (!s.ok()) return s;
            }
          }
          stylus_was_down = down;
        }
      }
    }
    if (pending_stylus &&
        Seconds() - pending_since > options_.reference_timeout_ms / 1000.0) {
      s = OfferPress(*pending_stylus, nullptr);
      if (!s.ok()) return s;
      pending_stylus.reset();
    }
    if (pending_click_ &&
        Seconds() - pending_click_->time_s > options_.switch_click_s) {
      s = FlushPendingPress();
      if (!s.ok()) return s;
    }
    if (parser_.stats().bytes_discarded != last_discarded) {
      Emit({SessionEvent::Kind::kWarning, 0, Eigen::Vector3d::Zero(), -1.0,
            "skipped " +
                std::to_string(parser_.stats().bytes_discarded -
                               last_discarded) +
                " unreadable bytes from the tracker (noise or a broken "
                "record)"});
      last_discarded = parser_.stats().bytes_discarded;
    }
  }
  // A press still waiting for a possible second click was made: keep it.
  Status flushed = FlushPendingPress();
  if (!flushed.ok() && result.ok()) result = flushed;
  summary_.stream = parser_.stats();
  if (result.ok() && transport_ != nullptr) {
    // Leave the tracker quiet (stop continuous output); ignore failures.
    transport_->Write(polhemus_command::SingleRecord());
  }
  return result;
}

}  // namespace plantkit
