#ifndef PLANTKIT_ACQUISITION_POLHEMUS_SIMULATOR_H_
#define PLANTKIT_ACQUISITION_POLHEMUS_SIMULATOR_H_

// A PATRIOT in software: the command grammar, ASCII and binary output, point
// and marker stylus modes, 60 Hz continuous output, two stations, an error
// model, scripted stylus presses and fault injection. PolhemusSimulator is the
// device model (no I/O, driven by a clock); RunPolhemusSimulatorOnPty serves
// it on a pseudo-terminal so that `plantkit acquire` can talk to it.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "plantkit/acquisition/leaf_mode.h"
#include "plantkit/acquisition/polhemus_codec.h"
#include "plantkit/data_formats/status.h"

namespace plantkit {

struct PolhemusSimulatorOptions {
  uint64_t seed = 1;

  // Error model (static accuracy 0.06 in = 1.5 mm RMS for PATRIOT).
  /// [m] RMS magnitude of the repeatable spatial bias inside spec_range_m.
  double bias_rms_m = 0.0015;
  /// [m] length over which the bias changes (wavelength of its modes).
  double bias_wavelength_m = 0.4;
  /// [m] source-sensor distance of the specified accuracy; beyond it the
  /// bias grows as (r / spec_range_m)^3.
  double spec_range_m = 1.5;
  /// [m per m of range] standard deviation per axis of the white jitter.
  double jitter_per_m = 0.0003;
  /// [deg] RMS orientation bias of the sensors (0.40 for PATRIOT).
  double orientation_bias_rms_deg = 0.4;

  /// [m] where the plant frame origin lies in the transmitter frame turned Z
  /// up (x forward, y left, z up). The script's points are in the plant frame.
  Eigen::Vector3d plant_origin_m = Eigen::Vector3d(0.4, 0.0, -0.6);
  /// [deg] rotation of the plant about the vertical in that frame (a moved
  /// transmitter sees the plant turned).
  double plant_yaw_deg = 0.0;
  /// Number of sensors (1: stylus only, 2: stylus + reference on station 2).
  int stations = 2;
  /// [m] plant frame position of the reference sensor fixed to the pot.
  Eigen::Vector3d reference_position_m = Eigen::Vector3d(0.05, 0.05, 0.0);
  /// 1-based press index after which the pot is bumped (rotated 4 degrees
  /// about Z and shifted 2 cm); 0 = never.
  int bump_after_press = 0;

  /// The stylus presses [m] in the plant frame, in order (a digitizer file).
  std::vector<Eigen::Vector3d> presses;
  /// What each press records (empty: every press is a node). The simulator
  /// double-clicks the button where the session must switch node/leaf mode
  /// (PlanLeafModeSteps).
  std::vector<PressRole> press_roles;
  /// [deg] stylus azimuth, elevation, roll of each press in the plant's
  /// source frame (as the Polhemus reports it with the plant at the origin);
  /// empty: all 0.
  std::vector<Eigen::Vector3d> press_angles_deg;
  /// 0-based index of the first press to make (to resume after a hang-up);
  /// the mode is the one a session resumed after press first_press - 1 is in.
  int first_press = 0;
  /// [s] between presses, and before the first one after the last command.
  double press_interval_s = 0.05;
  double start_delay_s = 0.3;
  /// [s] a marker-mode press holds the button this long.
  double marker_hold_s = 0.25;
  /// [s] between the two clicks of a mode switch (double click, in the air
  /// above the last press; a marker-mode click holds the button 0.05 s).
  double switch_click_gap_s = 0.12;
  /// [s] at least this long between two presses within 1 cm of each other
  /// (an end of branch, a leaf base on its node): slower than a double click.
  double same_spot_interval_s = 0.5;
  /// [Hz] continuous output rate (PATRIOT: 60).
  double rate_hz = 60.0;

  // Faults, each drawn per press from the seed.
  double garbage_probability = 0.0;   ///< random bytes before a record
  double drop_probability = 0.0;      ///< the stylus record is not sent
  double truncate_probability = 0.0;  ///< the stylus record is cut short
  /// Hang up (close the line) this many presses after first_press; 0 = never.
  int hangup_after_presses = 0;

  // Serving on a pseudo-terminal.
  /// [s] keep serving after the last press; then exit.
  double linger_s = 1.0;
  /// [s] hard limit on the whole run.
  double timeout_s = 60.0;

  bool IsValid(std::string* error) const;
};

/// What happened to each press, for tests and the fault log.
enum class PressFate { kDelivered, kDropped, kTruncated };
const char* ToString(PressFate fate);

struct PolhemusSimulatorSummary {
  int presses_made = 0;
  int switches_made = 0;  ///< node/leaf mode switches (double clicks)
  int records_sent = 0;
  int garbage_bursts = 0;
  bool hung_up = false;
  bool peer_closed = false;
  /// 0-based script index and fate of every press made.
  std::vector<std::pair<int, PressFate>> fates;
};

/// The device model. Time is given by the caller in seconds.
class PolhemusSimulator {
 public:
  explicit PolhemusSimulator(const PolhemusSimulatorOptions& options);

  /// Feeds bytes received from the host; returns the bytes to send back
  /// (query replies, records polled with P).
  std::string HandleInput(const std::string& bytes, double now_s);
  /// Advances the clock: continuous frames and scripted presses due by now_s.
  std::string Tick(double now_s);

  /// True once every scripted press was made.
  bool script_done() const;
  /// True when the hang-up fault fired; the server then closes the line.
  bool hangup_requested() const { return hangup_; }
  const PolhemusSimulatorSummary& summary() const { return summary_; }

  // Device state, for tests.
  PolhemusFormat format() const { return stream_.format; }
  PolhemusUnits units() const { return units_; }
  StylusMode stylus_mode() const { return stylus_mode_; }
  bool continuous() const { return continuous_; }
  const std::vector<int>& output_list() const { return stream_.items; }

  /// The noise-free source-frame position [m] (+Z down) of a plant-frame
  /// point at the current pot pose, before hemisphere folding.
  Eigen::Vector3d TrueSourcePosition(const Eigen::Vector3d& plant_m) const;
  /// The repeatable bias [m] at a source-frame position.
  Eigen::Vector3d Bias(const Eigen::Vector3d& source_m) const;

 private:
  void Execute(const std::string& command, std::string* out);
  std::string Record(int station, bool stylus_down, char command);
  std::string ApplyPressFaults(std::string bytes, int script_index);
  std::string Reply(char letter, int station, const std::string& body);
  void ResetDefaults();

  PolhemusSimulatorOptions options_;
  std::mt19937_64 rng_;
  // Bias modes: amplitude vectors, wave vectors, phases.
  std::vector<Eigen::Vector3d> bias_amplitude_, bias_wave_;
  std::vector<double> bias_phase_;
  std::vector<Eigen::Vector3d> rot_amplitude_;

  PolhemusStreamOptions stream_;
  PolhemusUnits units_ = PolhemusUnits::kInches;
  StylusMode stylus_mode_ = StylusMode::kMarker;
  Eigen::Vector3d hemisphere_ = Eigen::Vector3d(1, 0, 0);
  bool continuous_ = false;
  std::string pending_;  // command bytes without their CR yet
  double last_command_s_ = -1.0;
  double next_frame_s_ = 0.0;
  double next_press_s_ = -1.0;
  int next_press_ = 0;  // script index
  // The stylus actions (presses and switches, each switch as two clicks).
  struct Step {
    bool click = false;
    bool second_click = false;
    int press = -1;
  };
  std::vector<Step> steps_;
  size_t next_step_ = 0;
  Eigen::Matrix3d stylus_orientation_ = Eigen::Matrix3d::Identity();  // plant
  int presses_made_ = 0;
  double marker_until_s_ = -1.0;
  Eigen::Vector3d marker_point_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d stylus_plant_ = Eigen::Vector3d(0.1, 0.1, 0.3);
  bool bumped_ = false;
  uint32_t frame_count_ = 0;
  double now_s_ = 0.0;
  double start_s_ = 0.0;
  bool hangup_ = false;
  PolhemusSimulatorSummary summary_;
};

/// Serves the simulator on a new pseudo-terminal (raw mode) until the script
/// is done and linger_s has passed, the peer closed the line, the hang-up
/// fault fired, or timeout_s expired. `on_ready` receives the slave path as
/// soon as it can be opened; `log` receives one line per event (presses and
/// their fates). Never waits on standard input.
Status RunPolhemusSimulatorOnPty(
    const PolhemusSimulatorOptions& options,
    const std::function<void(const std::string& slave_path)>& on_ready,
    const std::function<void(const std::string& line)>& log,
    PolhemusSimulatorSummary* summary);

}  // namespace plantkit

#endif  // PLANTKIT_ACQUISITION_POLHEMUS_SIMULATOR_H_
