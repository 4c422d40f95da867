#ifndef PLANTKIT_ACQUISITION_DIGITIZING_SESSION_H_
#define PLANTKIT_ACQUISITION_DIGITIZING_SESSION_H_

// A live digitizing session: configures the tracker, turns each stylus press
// into a point [m] (Z up) in the plant frame, lets a PressSink (the
// measurement regulation, wired in by the app so that acquisition does not
// depend on reconstruct) accept or reject it, and journals every accepted
// point to disk (write, fflush, fsync) before reporting it. The journal is a
// digitizer text file (plantkit/data_formats/digitizer_text.h). In leaf mode
// (plantkit/acquisition/leaf_mode.h) the presses are leaf records (`leaf`,
// `leaf_tip`, `leaf_width`), journaled and confirmed the same way.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <atomic>
#include <cstdio>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "plantkit/acquisition/byte_transport.h"
#include "plantkit/acquisition/leaf_mode.h"
#include "plantkit/acquisition/polhemus_codec.h"
#include "plantkit/data_formats/status.h"

namespace plantkit {

/// Decides on each press. Implemented by the app on top of
/// MeasurementRegulation; tests use simple sinks.
class PressSink {
 public:
  virtual ~PressSink() = default;
  /// Ok: accepted, `*description` says what it was ("node 3 of axis 2,
  /// internode 4.1 cm"). InvalidInput: rejected, nothing changed, the message
  /// says why. `press_number` is 1-based over accepted presses (during
  /// DigitizingSession::Resume, the journal line of the replayed record).
  virtual Status Accept(const Eigen::Vector3d& point_m,
                        int press_number,
                        std::string* description) = 0;
  /// A leaf press (role kLeafBase, kLeafTip or kLeafWidth) at point_m [m];
  /// `angles_deg` (azimuth, elevation, roll of the stylus [deg], may be null)
  /// only with a base. Same contract as Accept. The default refuses leaves.
  virtual Status AcceptLeaf(PressRole role,
                            const Eigen::Vector3d& point_m,
                            const Eigen::Vector3d* angles_deg,
                            int press_number,
                            std::string* description);
  /// Cancels the last accepted press (node or leaf).
  virtual Status Undo() = 0;
};

/// A pose of the reference sensor [m] in the transmitter frame (+Z down).
struct ReferencePose {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

/// One record of a journal in effect: a node point or a leaf record.
struct JournalRecord {
  PressRole role = PressRole::kNode;
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero();  ///< [m] plant frame
  bool has_angles = false;  ///< a leaf base with the stylus orientation
  Eigen::Vector3d angles_deg = Eigen::Vector3d::Zero();  ///< [deg] az el roll
  int line = 0;  ///< 1-based journal line
};

/// What a journal file holds, read back for --resume.
struct JournalContents {
  /// Accepted points in press order, `# undo` lines applied. [m] plant frame.
  std::vector<Eigen::Vector3d> points;
  std::vector<int> lines;  ///< 1-based journal line of each point
  /// Every record in effect (points and leaf records) in press order: what a
  /// resumed session replays.
  std::vector<JournalRecord> records;
  /// Reference pose of the first press (motion compensation), if recorded.
  std::optional<ReferencePose> reference;
  /// Latest plant-frame transform after transmitter relocations.
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  /// Problems found and repaired ("torn last line dropped ...").
  std::vector<std::string> warnings;
};

/// An append-only journal: each Append* writes one line, flushes it and
/// fsyncs the file before returning.
class SessionJournal {
 public:
  SessionJournal() = default;
  ~SessionJournal();
  SessionJournal(const SessionJournal&) = delete;
  SessionJournal& operator=(const SessionJournal&) = delete;

  /// Creates `path` with the digitizer text header (fails if it exists and
  /// resume is false: a session is never overwritten). With resume, reads it
  /// into *contents; a torn last line (no final newline, e.g. a power cut) is
  /// cut off and reported in contents->warnings.
  Status Open(const std::string& path, bool resume, JournalContents* contents);
  Status AppendPoint(const Eigen::Vector3d& point_m);
  /// A leaf record line (`leaf x y z [az el roll]`, `leaf_tip x y z`,
  /// `leaf_width x y z`); angles_deg only with kLeafBase (may be null).
  Status AppendLeaf(PressRole role,
                    const Eigen::Vector3d& point_m,
                    const Eigen::Vector3d* angles_deg);
  /// `# undo`: cancels the latest record in effect (point or leaf record).
  Status AppendUndo();
  Status AppendReference(const ReferencePose& pose);
  Status AppendTransform(const Eigen::Isometry3d& transform);
  Status AppendComment(const std::string& text);
  const std::string& path() const { return path_; }
  /// Points currently in effect (appended minus undone, including resumed).
  int num_points() const { return num_points_; }
  /// Leaf records (leaf, leaf_tip, leaf_width lines) currently in effect.
  int num_leaf_records() const {
    return static_cast<int>(roles_.size()) - num_points_;
  }

 private:
  Status AppendLine(const std::string& line);
  std::FILE* file_ = nullptr;
  std::string path_;
  int num_points_ = 0;
  std::vector<PressRole> roles_;  // of the records in effect, for undo
};

/// Reads a journal without opening it for writing (same repair rules, but the
/// file is not modified).
Status ReadJournal(const std::string& path, JournalContents* contents);

struct DigitizingSessionOptions {
  PolhemusFormat format = PolhemusFormat::kBinary;
  /// Centimetres give 10x finer ASCII resolution than inches.
  PolhemusUnits units = PolhemusUnits::kCentimetres;
  StylusMode stylus_mode = StylusMode::kPoint;
  /// Station 2 is a reference sensor fixed to the pot: presses are expressed
  /// relative to its pose at the first press (motion compensation).
  bool use_reference = false;
  /// [m] plant frame origin in the transmitter frame turned Z up.
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();
  /// Hemisphere zenith sent with H (source frame).
  Eigen::Vector3d hemisphere = Eigen::Vector3d(1, 0, 0);
  /// [ms] wait for a reply to ^V during initialisation, per attempt.
  int reply_timeout_ms = 1000;
  int handshake_attempts = 3;
  /// [ms] in point mode, how long to wait for the reference record after the
  /// stylus record.
  int reference_timeout_ms = 300;
  /// [ms] read timeout of the run loop (checks `stop` this often).
  int poll_interval_ms = 50;
  /// [s] the stylus pattern that switches node/leaf mode: two presses at
  /// most this far apart in time and switch_click_radius_m in space (a
  /// double click) are a switch, not points. 0 disables the pattern (the key
  /// still switches). An end-of-branch double press must be slower than this.
  double switch_click_s = 0.3;
  /// [m] see switch_click_s.
  double switch_click_radius_m = 0.01;

  bool IsValid(std::string* error) const;
};

/// Something to tell the operator. The library never prints; the CLI does.
struct SessionEvent {
  /// kMode: node/leaf mode switched (message says which and how).
  enum class Kind { kInfo, kAccepted, kRejected, kUndone, kWarning, kMode };
  Kind kind = Kind::kInfo;
  int press_number = 0;  ///< kAccepted/kUndone: 1-based accepted press
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero();  ///< kAccepted/kRejected
  /// [m] kAccepted: distance from the previous accepted point, -1 for the
  /// first.
  double distance_m = -1.0;
  std::string message;
  /// kAccepted/kUndone: what the press recorded; kMode: what the next press
  /// records.
  PressRole role = PressRole::kNode;
};

struct DigitizingSessionSummary {
  int accepted = 0;  ///< presses accepted in this run (not counting resumed)
  int rejected = 0;
  int undone = 0;
  int resumed = 0;        ///< records (points and leaf records) replayed
  int leaf_records = 0;   ///< leaf presses accepted in this run
  int mode_switches = 0;  ///< node/leaf switches in this run
  PolhemusStreamStats stream;
  std::string device;  ///< WhoAmI text
};

class DigitizingSession {
 public:
  DigitizingSession(const DigitizingSessionOptions& options,
                    ByteTransport* transport,
                    PressSink* sink,
                    SessionJournal* journal,
                    std::function<void(const SessionEvent&)> on_event);

  /// Replays resumed journal contents into the sink (in order) and restores
  /// the mode (LeafModeTracker::RestoreAfter).
  Status Resume(const JournalContents& contents);
  /// Handshake and configuration (P, F0, ^V, U, O, H, L, ^U0, F, C).
  Status Initialize();
  /// Reads presses until *stop becomes true (returns Ok) or the device fails
  /// (Unavailable; the journal already holds every accepted point).
  /// `undo_requested` is polled each loop (may be empty). A stylus double
  /// click (switch_click_s) switches node/leaf mode.
  Status Run(const std::atomic<bool>* stop,
             const std::function<bool()>& undo_requested);
  /// Same; `key` is polled each loop and returns 0 or a key: 'u' undo, 'l'
  /// switch node/leaf mode.
  Status RunWithKeys(const std::atomic<bool>* stop,
                     const std::function<char()>& key);

  /// One press from decoded records (stylus on station 1, reference on 2);
  /// exposed for tests. `reference` is required when use_reference. It
  /// records what the mode says (leaf_mode().next()).
  Status HandlePress(const PolhemusRecord& stylus,
                     const PolhemusRecord* reference);
  Status UndoLast();
  /// Switches node <-> leaf mode (`how` is told to the operator).
  void SwitchMode(const std::string& how);
  const LeafModeTracker& leaf_mode() const { return leaf_mode_; }

  /// [m] the plant-frame point of a stylus record (and reference record).
  Eigen::Vector3d ToPlantFrame(const PolhemusRecord& stylus,
                               const PolhemusRecord* reference);

  const DigitizingSessionSummary& summary() const { return summary_; }

 private:
  Status Send(const std::string& command);
  Status WaitForReply(char command, int timeout_ms, PolhemusReply* reply);
  void Drain(int ms);
  void Emit(SessionEvent event);
  ReferencePose PoseOf(const PolhemusRecord& r) const;
  // The stylus orientation as the Polhemus reports it, in the session frame
  // (reference compensation and relocation applied) [deg]; false without a
  // quaternion.
  bool StylusAngles(const PolhemusRecord& stylus,
                    const PolhemusRecord* reference,
                    Eigen::Vector3d* angles_deg) const;
  // Presses from Run go through here: a press waits switch_click_s for a
  // second one that would make it a double click.
  Status OfferPress(const PolhemusRecord& stylus,
                    const PolhemusRecord* reference);
  Status FlushPendingPress();
  struct PendingPress {
    PolhemusRecord stylus;
    std::optional<PolhemusRecord> reference;
    double time_s = 0.0;
    Eigen::Vector3d point_m = Eigen::Vector3d::Zero();
  };
  struct Accepted {
    PressRole role;
    Eigen::Vector3d point_m;
  };

  DigitizingSessionOptions options_;
  ByteTransport* transport_;
  PressSink* sink_;
  SessionJournal* journal_;
  std::function<void(const SessionEvent&)> on_event_;
  PolhemusStreamParser parser_;
  std::optional<ReferencePose> reference0_;
  Eigen::Isometry3d transform_ = Eigen::Isometry3d::Identity();
  std::vector<Accepted> accepted_;
  LeafModeTracker leaf_mode_;
  std::optional<PendingPress> pending_click_;
  DigitizingSessionSummary summary_;
};

}  // namespace plantkit

#endif  // PLANTKIT_ACQUISITION_DIGITIZING_SESSION_H_
