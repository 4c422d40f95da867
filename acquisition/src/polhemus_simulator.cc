#include "plantkit/acquisition/polhemus_simulator.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "plantkit/data_formats/enum_names.h"

namespace plantkit {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kBiasModes = 12;

// Transmitter frame (+Z down, +Y right) <-> the same frame turned Z up.
Eigen::Matrix3d ZFlip() { return Eigen::Vector3d(1, -1, -1).asDiagonal(); }

std::string Trim(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && (s[a] == ' ' || s[a] == '\n')) ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\n')) --b;
  return s.substr(a, b - a);
}

std::vector<std::string> SplitCommas(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(Trim(item));
  return out;
}

}  // namespace

const char* ToString(PressFate fate) {
  static constexpr EnumName<PressFate> kNames[] = {
      {PressFate::kDelivered, "delivered"},
      {PressFate::kDropped, "dropped"},
      {PressFate::kTruncated, "truncated"}};
  return NameOf(kNames, fate);
}

bool PolhemusSimulatorOptions::IsValid(std::string* error) const {
  auto bad = [&](const std::string& field, double value, const char* why) {
    std::ostringstream s;
    s << field << ": " << value << " " << why;
    *error = s.str();
    return false;
  };
  if (!(bias_rms_m >= 0)) return bad("bias_rms_m", bias_rms_m, "must be >= 0");
  if (!(bias_wavelength_m > 0))
    return bad("bias_wavelength_m", bias_wavelength_m, "must be > 0");
  if (!(spec_range_m > 0))
    return bad("spec_range_m", spec_range_m, "must be > 0");
  if (!(jitter_per_m >= 0))
    return bad("jitter_per_m", jitter_per_m, "must be >= 0");
  if (!(orientation_bias_rms_deg >= 0))
    return bad("orientation_bias_rms_deg", orientation_bias_rms_deg,
               "must be >= 0");
  if (stations < 1 || stations > 2)
    return bad("stations", stations, "must be 1 or 2");
  if (first_press < 0) return bad("first_press", first_press, "must be >= 0");
  if (!(press_interval_s > 0))
    return bad("press_interval_s", press_interval_s, "must be > 0");
  if (!(start_delay_s >= 0))
    return bad("start_delay_s", start_delay_s, "must be >= 0");
  if (!(marker_hold_s > 0))
    return bad("marker_hold_s", marker_hold_s, "must be > 0");
  if (!(rate_hz > 0 && rate_hz <= 1000))
    return bad("rate_hz", rate_hz, "not in (0, 1000]");
  for (auto [name, p] : {std::pair<const char*, double>{"garbage_probability",
                                                        garbage_probability},
                         {"drop_probability", drop_probability},
                         {"truncate_probability", truncate_probability}}) {
    if (!(p >= 0 && p <= 1)) return bad(name, p, "not in [0, 1]");
  }
  if (hangup_after_presses < 0)
    return bad("hangup_after_presses", hangup_after_presses, "must be >= 0");
  if (!(linger_s >= 0)) return bad("linger_s", linger_s, "must be >= 0");
  if (!(timeout_s > 0)) return bad("timeout_s", timeout_s, "must be > 0");
  if (!plant_origin_m.allFinite()) {
    *error = "plant_origin_m: not finite";
    return false;
  }
  for (size_t i = 0; i < presses.size(); ++i) {
    if (!presses[i].allFinite()) {
      *error = "presses: point " + std::to_string(i + 1) + " is not finite";
      return false;
    }
  }
  if (!(switch_click_gap_s > 0))
    return bad("switch_click_gap_s", switch_click_gap_s, "must be > 0");
  if (!(same_spot_interval_s >= 0))
    return bad("same_spot_interval_s", same_spot_interval_s, "must be >= 0");
  if (!press_roles.empty() && press_roles.size() != presses.size()) {
    return bad("press_roles", static_cast<double>(press_roles.size()),
               "entries; expected one per press or none");
  }
  if (!press_angles_deg.empty()) {
    if (press_angles_deg.size() != presses.size()) {
      return bad("press_angles_deg",
                 static_cast<double>(press_angles_deg.size()),
                 "entries; expected one per press or none");
    }
    for (size_t i = 0; i < press_angles_deg.size(); ++i) {
      if (!press_angles_deg[i].allFinite()) {
        *error = "press_angles_deg: press " + std::to_string(i + 1) +
                 " is not finite";
        return false;
      }
    }
  }
  if (!press_roles.empty()) {
    std::vector<LeafModeStep> steps;
    std::string why;
    if (!PlanLeafModeSteps(press_roles, first_press, &steps, &why)) {
      *error = "press_roles: " + why;
      return false;
    }
  }
  return true;
}

PolhemusSimulator::PolhemusSimulator(const PolhemusSimulatorOptions& options)
    : options_(options), rng_(options.seed) {
  // A smooth, repeatable bias field: a sum of plane waves with random
  // directions; amplitudes scaled so that E|b|^2 = bias_rms^2.
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  double power = 0.0, rot_power = 0.0;
  for (int k = 0; k < kBiasModes; ++k) {
    Eigen::Vector3d a(n01(rng_), n01(rng_), n01(rng_));
    Eigen::Vector3d dir(n01(rng_), n01(rng_), n01(rng_));
    dir.normalize();
    const double wavelength =
        options_.bias_wavelength_m * (0.6 + 0.8 * u01(rng_));
    bias_amplitude_.push_back(a);
    bias_wave_.push_back(dir * 2.0 * kPi / wavelength);
    bias_phase_.push_back(2.0 * kPi * u01(rng_));
    power += a.squaredNorm() / 2.0;
    Eigen::Vector3d ra(n01(rng_), n01(rng_), n01(rng_));
    rot_amplitude_.push_back(ra);
    rot_power += ra.squaredNorm() / 2.0;
  }
  for (auto& a : bias_amplitude_) a *= options_.bias_rms_m / std::sqrt(power);
  for (auto& a : rot_amplitude_)
    a *= options_.orientation_bias_rms_deg * kPi / 180.0 / std::sqrt(rot_power);
  next_press_ = options_.first_press;
  std::vector<LeafModeStep> plan;
  std::string why;
  if (options_.press_roles.empty()) {
    for (int i = options_.first_press;
         i < static_cast<int>(options_.presses.size()); ++i)
      plan.push_back({false, i});
  } else {
    PlanLeafModeSteps(options_.press_roles, options_.first_press, &plan, &why);
  }
  for (const LeafModeStep& st : plan) {
    if (st.is_switch) {
      steps_.push_back({true, false, -1});
      steps_.push_back({true, true, -1});
    } else {
      steps_.push_back({false, false, st.press});
    }
  }
  ResetDefaults();
}

void PolhemusSimulator::ResetDefaults() {
  stream_ = PolhemusStreamOptions();
  stream_.items = {2, 4, 1};  // factory O*,2,4,1
  units_ = PolhemusUnits::kInches;
  stylus_mode_ = StylusMode::kMarker;
  hemisphere_ = Eigen::Vector3d(1, 0, 0);
  continuous_ = false;
}

bool PolhemusSimulator::script_done() const {
  return next_step_ >= steps_.size() && now_s_ >= marker_until_s_;
}

Eigen::Vector3d PolhemusSimulator::Bias(const Eigen::Vector3d& s) const {
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (int k = 0; k < kBiasModes; ++k) {
    b += bias_amplitude_[k] * std::sin(bias_wave_[k].dot(s) + bias_phase_[k]);
  }
  const double r = s.norm() / options_.spec_range_m;
  if (r > 1.0) b *= r * r * r;
  return b;
}

Eigen::Vector3d PolhemusSimulator::TrueSourcePosition(
    const Eigen::Vector3d& plant_m) const {
  const Eigen::Matrix3d yaw =
      Eigen::AngleAxisd(options_.plant_yaw_deg * kPi / 180.0,
                        Eigen::Vector3d::UnitZ())
          .toRotationMatrix();
  Eigen::Vector3d zup = yaw * plant_m + options_.plant_origin_m;
  if (bumped_) {
    const Eigen::Matrix3d r =
        Eigen::AngleAxisd(4.0 * kPi / 180.0, Eigen::Vector3d::UnitZ())
            .toRotationMatrix();
    zup = yaw * r * plant_m + options_.plant_origin_m +
          Eigen::Vector3d(0.01, -0.02, 0.0);
  }
  return ZFlip() * zup;
}

std::string PolhemusSimulator::Record(int station,
                                      bool stylus_down,
                                      char command) {
  std::normal_distribution<double> n01(0.0, 1.0);
  Eigen::Vector3d plant_point;
  Eigen::Matrix3d orientation = Eigen::Matrix3d::Identity();  // source frame
  if (station == 1) {
    plant_point = stylus_down ? marker_point_ : stylus_plant_;
    // The stylus turns with the plant frame (yaw, a bumped pot).
    Eigen::Matrix3d frame =
        Eigen::AngleAxisd(options_.plant_yaw_deg * kPi / 180.0,
                          Eigen::Vector3d::UnitZ())
            .toRotationMatrix();
    if (bumped_) {
      frame =
          frame * Eigen::AngleAxisd(4.0 * kPi / 180.0, Eigen::Vector3d::UnitZ())
                      .toRotationMatrix();
    }
    orientation = ZFlip() * frame * ZFlip() * stylus_orientation_;
  } else {
    plant_point = options_.reference_position_m;
    if (bumped_) {
      const Eigen::Matrix3d rm =
          Eigen::AngleAxisd(4.0 * kPi / 180.0, Eigen::Vector3d::UnitZ())
              .toRotationMatrix();
      orientation = ZFlip() * rm * ZFlip();
    }
    const Eigen::Matrix3d yaw =
        Eigen::AngleAxisd(options_.plant_yaw_deg * kPi / 180.0,
                          Eigen::Vector3d::UnitZ())
            .toRotationMatrix();
    orientation = ZFlip() * yaw * ZFlip() * orientation;
  }
  Eigen::Vector3d s = TrueSourcePosition(plant_point);
  // Repeatable orientation bias at this location, plus a little jitter.
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  for (int k = 0; k < kBiasModes; ++k) {
    w += rot_amplitude_[k] *
         std::sin(bias_wave_[k].dot(s) + bias_phase_[k] + 1.0);
  }
  w += Eigen::Vector3d(n01(rng_), n01(rng_), n01(rng_)) * (0.01 * kPi / 180.0);
  if (w.norm() > 0)
    orientation = Eigen::AngleAxisd(w.norm(), w.normalized()) * orientation;
  const double sigma = options_.jitter_per_m * s.norm();
  Eigen::Vector3d measured =
      s + Bias(s) + Eigen::Vector3d(n01(rng_), n01(rng_), n01(rng_)) * sigma;
  // The field is symmetric: only the selected hemisphere is reported.
  if (hemisphere_.squaredNorm() > 0 && measured.dot(hemisphere_) < 0) {
    measured = -measured;
  }
  PolhemusRecord r;
  r.station = station;
  r.command = command;
  r.preamble = "PA";
  r.position = measured / MetresPerUnit(units_);
  r.euler_deg = PolhemusEulerDeg(orientation);
  const Eigen::Quaterniond q(orientation);
  r.quaternion = Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
  r.timestamp_ms =
      static_cast<uint32_t>(std::llround((now_s_ - start_s_) * 1000.0));
  r.frame_count = frame_count_;
  r.stylus = (station == 1 && stylus_down) ? 1 : 0;
  r.distortion = 0;
  r.external_sync = 0;
  ++summary_.records_sent;
  return EncodeRecord(stream_, r);
}

std::string PolhemusSimulator::ApplyPressFaults(std::string bytes,
                                                int script_index) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  PressFate fate = PressFate::kDelivered;
  if (u01(rng_) < options_.drop_probability) {
    fate = PressFate::kDropped;
    bytes.clear();
  } else if (u01(rng_) < options_.truncate_probability) {
    fate = PressFate::kTruncated;
    std::uniform_int_distribution<size_t> cut(1, bytes.size() - 1);
    bytes.resize(bytes.size() - cut(rng_));
  }
  if (u01(rng_) < options_.garbage_probability) {
    std::uniform_int_distribution<int> len(1, 40), byte(0, 255);
    std::string g;
    for (int i = len(rng_); i > 0; --i) g += static_cast<char>(byte(rng_));
    bytes = g + bytes;
    ++summary_.garbage_bursts;
  }
  summary_.fates.emplace_back(script_index, fate);
  return bytes;
}

std::string PolhemusSimulator::Reply(char letter,
                                     int station,
                                     const std::string& body) {
  if (stream_.format == PolhemusFormat::kBinary) {
    return EncodeBinaryFrame("PA", station, letter, 0, body);
  }
  char header[8];
  std::snprintf(header, sizeof(header), "%02d%c  ", station, letter);
  return header + body + "\r\n";
}

namespace {
std::string Int32(int v) {
  std::string s;
  const uint32_t u = static_cast<uint32_t>(v);
  for (int i = 0; i < 4; ++i)
    s.push_back(static_cast<char>((u >> (8 * i)) & 0xFF));
  return s;
}
}  // namespace

void PolhemusSimulator::Execute(const std::string& raw, std::string* out) {
  if (raw.empty()) return;  // bare CR: the handshake, no reply
  last_command_s_ = now_s_;
  const bool binary = stream_.format == PolhemusFormat::kBinary;
  const char c = raw[0];
  const std::string arg = raw.substr(1);
  auto int_reply = [&](char letter, int station, int value) {
    *out +=
        Reply(letter, station, binary ? Int32(value) : std::to_string(value));
  };
  switch (c) {
    case 0x16: {  // ^V WhoAmI
      const std::string text =
          "PATRIOT (plantkit simulator) 2 sensors, firmware SIM-1.0";
      if (binary) {
        std::string body;
        body += static_cast<char>(options_.stations);
        body += static_cast<char>(1);  // tracker type PATRIOT
        body += std::string(6, '\0') + text;
        *out += EncodeBinaryFrame("PA", 0, 0x16, 0, body);
      } else {
        *out += Reply('v', 0, text);
      }
      return;
    }
    case 0x15: {  // ^U0: detected (upper 16 bits) and active (lower) sensors
      const uint32_t mask = options_.stations == 2 ? 0x3u : 0x1u;
      if (binary) {
        *out += EncodeBinaryFrame("PA", 0, 0x15, 0,
                                  Int32(static_cast<int>((mask << 16) | mask)));
      } else {
        char body[16];
        std::snprintf(body, sizeof(body), "%04X%04X", mask, mask);
        *out += Reply('u', 0, body);
      }
      return;
    }
    case 0x19:  // ^Y re-initialise
      ResetDefaults();
      return;
    default:
      break;
  }
  const char upper =
      static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  const std::vector<std::string> fields = SplitCommas(arg);
  auto station_of = [&](const std::string& f) {
    return f == "*" ? 0 : std::atoi(f.c_str());
  };
  switch (upper) {
    case 'F':
      if (Trim(arg).empty()) return int_reply('F', 0, binary ? 1 : 0);
      stream_.format =
          Trim(arg) == "1" ? PolhemusFormat::kBinary : PolhemusFormat::kAscii;
      return;
    case 'U':
      if (Trim(arg).empty())
        return int_reply('U', 0, units_ == PolhemusUnits::kInches ? 0 : 1);
      units_ = Trim(arg) == "1" ? PolhemusUnits::kCentimetres
                                : PolhemusUnits::kInches;
      return;
    case 'O': {
      if (fields.size() <= 1) {  // query
        std::string body;
        for (int item : stream_.items) {
          body += binary ? Int32(item) : std::to_string(item) + ",";
        }
        if (binary) body += Int32(-1);
        *out += Reply(
            'O', fields.empty() ? 1 : std::max(1, station_of(fields[0])), body);
        return;
      }
      std::vector<int> items;
      for (size_t i = 1; i < fields.size(); ++i) {
        const int item = std::atoi(fields[i].c_str());
        if (!IsSupportedItem(PolhemusDialect::kLiberty, item)) {
          *out += "Invalid Parameter\r\n";
          return;
        }
        items.push_back(item);
      }
      stream_.items = items;
      return;
    }
    case 'H':
      if (fields.size() == 4) {
        hemisphere_ = Eigen::Vector3d(std::atof(fields[1].c_str()),
                                      std::atof(fields[2].c_str()),
                                      std::atof(fields[3].c_str()));
      }
      return;
    case 'L':
      if (fields.size() >= 2) {
        stylus_mode_ = std::atoi(fields[1].c_str()) == 1 ? StylusMode::kPoint
                                                         : StylusMode::kMarker;
      } else {
        int_reply('L', fields.empty() ? 1 : std::max(1, station_of(fields[0])),
                  static_cast<int>(stylus_mode_));
      }
      return;
    case 'C':
      continuous_ = true;
      next_frame_s_ = now_s_;
      return;
    case 'Q':
      frame_count_ = 0;
      start_s_ = now_s_;
      return;
    case 'R':
    case 'X':
    case 'Y':
    case 'N':
    case 'B':
    case 'G':
    case 'D':
    case 'Z':
    case '@':
      return;  // accepted, no effect in the simulator
    default:
      *out += "Invalid Command\r\n";
      return;
  }
}

std::string PolhemusSimulator::HandleInput(const std::string& bytes,
                                           double now_s) {
  now_s_ = now_s;
  std::string out;
  for (char ch : bytes) {
    if (pending_.empty() && (ch == 'P' || ch == 'p')) {
      // P takes no CR: one record per active station, and stops C mode.
      continuous_ = false;
      last_command_s_ = now_s_;
      for (int st = 1; st <= options_.stations; ++st) {
        out += Record(st, now_s_ < marker_until_s_, 'P');
      }
      ++frame_count_;
      continue;
    }
    if (ch == '\r') {
      Execute(pending_, &out);
      pending_.clear();
      continue;
    }
    if (ch == '\n') continue;
    if (pending_.size() < 256) pending_ += ch;
  }
  return out;
}

std::string PolhemusSimulator::Tick(double now_s) {
  now_s_ = now_s;
  std::string out;
  if (hangup_) return out;
  // Continuous output at the frame rate.
  if (continuous_) {
    const double period = 1.0 / options_.rate_hz;
    int guard = 0;
    while (next_frame_s_ <= now_s_ && guard++ < 100) {
      const bool down = next_frame_s_ < marker_until_s_;
      for (int st = 1; st <= options_.stations; ++st)
        out += Record(st, down, 'C');
      ++frame_count_;
      next_frame_s_ += period;
    }
    if (next_frame_s_ < now_s_) next_frame_s_ = now_s_ + period;
  }
  // Scripted presses start once the host has been quiet for start_delay_s.
  if (next_press_s_ < 0) {
    if (last_command_s_ >= 0 &&
        now_s_ - last_command_s_ >= options_.start_delay_s) {
      next_press_s_ = now_s_;
    } else {
      return out;
    }
  }
  if (now_s_ < next_press_s_ || next_step_ >= steps_.size()) return out;
  const Step step = steps_[next_step_];
  if (step.click) {
    // A click of a mode switch, in the air where the stylus hovers.
    ++next_step_;
    const double after = step.second_click ? options_.press_interval_s
                                           : options_.switch_click_gap_s;
    marker_point_ = stylus_plant_;
    if (stylus_mode_ == StylusMode::kPoint) {
      marker_until_s_ = now_s_ + 1e-3;
      for (int st = 1; st <= options_.stations; ++st)
        out += Record(st, st == 1, 'P');
      ++frame_count_;
      marker_until_s_ = -1.0;
      next_press_s_ = now_s_ + after;
    } else {
      marker_until_s_ = now_s_ + 0.05;
      next_press_s_ = marker_until_s_ + after;
    }
    if (step.second_click) ++summary_.switches_made;
    return out;
  }
  if (options_.hangup_after_presses > 0 &&
      presses_made_ >= options_.hangup_after_presses) {
    hangup_ = true;
    summary_.hung_up = true;
    return out;
  }
  ++next_step_;
  const int index = step.press;
  next_press_ = index + 1;
  stylus_orientation_ =
      options_.press_angles_deg.empty()
          ? Eigen::Matrix3d::Identity()
          : PolhemusRotation(options_.press_angles_deg[index]);
  // Re-pressing the same spot takes an operator longer than a double click.
  double interval = options_.press_interval_s;
  if (next_step_ < steps_.size() && !steps_[next_step_].click &&
      (options_.presses[steps_[next_step_].press] - options_.presses[index])
              .norm() < 0.01) {
    interval = std::max(interval, options_.same_spot_interval_s);
  }
  ++presses_made_;
  summary_.presses_made = presses_made_;
  marker_point_ = options_.presses[index];
  if (stylus_mode_ == StylusMode::kPoint) {
    marker_until_s_ = now_s_ + 1e-3;  // the press instant
    std::string rec = Record(1, true, 'P');
    out += ApplyPressFaults(rec, index);
    for (int st = 2; st <= options_.stations; ++st)
      out += Record(st, false, 'P');
    ++frame_count_;
    marker_until_s_ = -1.0;
    next_press_s_ = now_s_ + interval;
  } else {
    marker_until_s_ = now_s_ + options_.marker_hold_s;
    summary_.fates.emplace_back(index, PressFate::kDelivered);
    next_press_s_ = marker_until_s_ + interval;
  }
  // Between presses the stylus hovers above the last point.
  stylus_plant_ = options_.presses[index] + Eigen::Vector3d(0.0, 0.0, 0.05);
  if (options_.bump_after_press > 0 &&
      presses_made_ + options_.first_press == options_.bump_after_press) {
    bumped_ = true;
  }
  return out;
}

// ------------------------------------------------------------- PTY server --

namespace {
double NowSeconds() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

bool WriteAll(int fd, const std::string& bytes) {
  size_t done = 0;
  int spins = 0;
  while (done < bytes.size()) {
    const ssize_t n = write(fd, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<size_t>(n);
      continue;
    }
    if (n < 0 && (errno == EINTR || errno == EAGAIN)) {
      pollfd p{fd, POLLOUT, 0};
      poll(&p, 1, 10);
      if (++spins > 200) return false;  // the peer stopped reading
      continue;
    }
    return false;
  }
  return true;
}
}  // namespace

Status RunPolhemusSimulatorOnPty(
    const PolhemusSimulatorOptions& options,
    const std::function<void(const std::string& slave_path)>& on_ready,
    const std::function<void(const std::string& line)>& log,
    PolhemusSimulatorSummary* summary) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidInput(error);
  const int master = posix_openpt(O_RDWR | O_NOCTTY);
  if (master < 0)
    return Status::IoError(std::string("posix_openpt: ") +
                           std::strerror(errno));
  if (grantpt(master) != 0 || unlockpt(master) != 0) {
    close(master);
    return Status::IoError(std::string("grantpt/unlockpt: ") +
                           std::strerror(errno));
  }
  const char* name = ptsname(master);
  if (name == nullptr) {
    close(master);
    return Status::IoError("ptsname failed");
  }
  const std::string slave_path = name;
  // Hold the slave open (raw mode) until the host speaks, so reads on the
  // master do not fail before it connects.
  int slave = open(slave_path.c_str(), O_RDWR | O_NOCTTY);
  if (slave >= 0) {
    termios tio;
    if (tcgetattr(slave, &tio) == 0) {
      cfmakeraw(&tio);
      cfsetispeed(&tio, B115200);
      cfsetospeed(&tio, B115200);
      tcsetattr(slave, TCSANOW, &tio);
    }
  }
  fcntl(master, F_SETFL, fcntl(master, F_GETFL) | O_NONBLOCK);
  if (on_ready) on_ready(slave_path);

  PolhemusSimulator sim(options);
  const double t0 = NowSeconds();
  double done_at = -1.0;
  size_t logged_fates = 0;
  bool got_input = false;
  Status status;
  while (true) {
    const double now = NowSeconds() - t0;
    if (now > options.timeout_s) {
      if (log) log("timeout after " + std::to_string(options.timeout_s) + " s");
      break;
    }
    pollfd p{master, POLLIN, 0};
    poll(&p, 1, 2);
    std::string out;
    char buf[1024];
    const ssize_t n = read(master, buf, sizeof(buf));
    if (n > 0) {
      if (!got_input && slave >= 0) {
        close(slave);
        slave = -1;
      }
      got_input = true;
      out += sim.HandleInput(std::string(buf, static_cast<size_t>(n)), now);
    } else if (n < 0 && errno == EIO) {
      if (got_input) {
        sim.summary();
        if (log) log("host closed the line");
        PolhemusSimulatorSummary s = sim.summary();
        s.peer_closed = true;
        if (summary) *summary = s;
        close(master);
        return Status::Ok();
      }
      usleep(2000);
    }
    out += sim.Tick(NowSeconds() - t0);
    if (!out.empty() && !WriteAll(master, out)) {
      if (log) log("host stopped reading");
      break;
    }
    const auto& fates = sim.summary().fates;
    for (; logged_fates < fates.size(); ++logged_fates) {
      if (log)
        log("press " + std::to_string(fates[logged_fates].first + 1) + " " +
            ToString(fates[logged_fates].second));
    }
    if (sim.hangup_requested()) {
      if (log)
        log("hang-up after " + std::to_string(sim.summary().presses_made) +
            " presses");
      usleep(100000);  // let the last record drain before the line drops
      break;
    }
    if (sim.script_done()) {
      if (done_at < 0) done_at = now;
      if (now - done_at >= options.linger_s) break;
    }
  }
  if (summary) *summary = sim.summary();
  if (slave >= 0) close(slave);
  close(master);
  return status;
}

}  // namespace plantkit
