#include "plantkit/acquisition/digitizing_session.h"

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

#include "common/test_util.h"
#include "plantkit/acquisition/polhemus_simulator.h"
#include "plantkit/data_formats/digitizer_text.h"

namespace plantkit {
namespace {

// The simulator as a transport, on a virtual clock advanced by each read.
class SimTransport : public ByteTransport {
 public:
  explicit SimTransport(const PolhemusSimulatorOptions& o) : sim_(o) {}
  Status Write(const std::string& bytes) override {
    t_ =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_)
            .count();
    outbox_ += sim_.HandleInput(bytes, t_);
    return Status::Ok();
  }
  Status Read(int timeout_ms, size_t max_bytes, std::string* bytes) override {
    // Real time, like the device: presses made before the session is ready
    // are lost, as they would be on the bench.
    std::this_thread::sleep_for(
        std::chrono::milliseconds(std::min(timeout_ms, 5)));
    t_ =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_)
            .count();
    outbox_ += sim_.Tick(t_);
    const size_t n = std::min(max_bytes, outbox_.size());
    bytes->append(outbox_, 0, n);
    outbox_.erase(0, n);
    return Status::Ok();
  }
  std::string Describe() const override { return "sim"; }
  PolhemusSimulator& sim() { return sim_; }

 private:
  PolhemusSimulator sim_;
  std::string outbox_;
  std::chrono::steady_clock::time_point start_ =
      std::chrono::steady_clock::now();
  double t_ = 0;
};

class AcceptAll : public PressSink {
 public:
  Status Accept(const Eigen::Vector3d& p, int, std::string* d) override {
    points.push_back(p);
    *d = "ok";
    return Status::Ok();
  }
  Status Undo() override {
    points.pop_back();
    return Status::Ok();
  }
  std::vector<Eigen::Vector3d> points;
};

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<Eigen::Vector3d> Square() {
  return {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.1, 0, 0.05),
          Eigen::Vector3d(0.1, 0.1, 0.1), Eigen::Vector3d(0, 0.1, 0.2)};
}

TEST(DigitizingSessionTest, InProcessSimulatorEveryPressJournaled) {
  for (PolhemusFormat fmt : {PolhemusFormat::kAscii, PolhemusFormat::kBinary}) {
    const std::string dir = testing::TempDir("session_inproc");
    PolhemusSimulatorOptions so;
    so.stations = 1;
    so.presses = Square();
    SimTransport t(so);
    AcceptAll sink;
    SessionJournal journal;
    JournalContents contents;
    ASSERT_TRUE(journal.Open(dir + "/s.txt", false, &contents).ok());
    DigitizingSessionOptions o;
    o.format = fmt;
    o.origin_m = so.plant_origin_m;
    std::vector<SessionEvent> events;
    DigitizingSession session(
        o, &t, &sink, &journal,
        [&](const SessionEvent& e) { events.push_back(e); });
    ASSERT_TRUE(session.Initialize().ok());
    // The undo poll runs once per loop: it stops the run once every press
    // arrived (bounded by the virtual clock).
    std::atomic<bool> stop{false};
    int loops = 0;
    ASSERT_TRUE(session
                    .Run(&stop,
                         [&] {
                           if (sink.points.size() >= 4 || ++loops > 2000)
                             stop = true;
                           return false;
                         })
                    .ok());
    ASSERT_EQ(sink.points.size(), 4u);
    DigitizerRecording rec;
    ASSERT_TRUE(ReadDigitizerText(dir + "/s.txt", &rec).ok());
    ASSERT_EQ(rec.points.size(), 4u);
    for (int i = 0; i < 4; ++i) {
      EXPECT_LT((rec.points[i].position - Square()[i]).norm(), 0.006);
      EXPECT_LT((rec.points[i].position - sink.points[i]).norm(), 1e-6);
    }
    int accepted = 0;
    for (auto& e : events) accepted += e.kind == SessionEvent::Kind::kAccepted;
    EXPECT_EQ(accepted, 4);
    EXPECT_EQ(session.summary().device.find("PATRIOT"), 0u);
    // The session configured the device as documented.
    EXPECT_EQ(t.sim().units(), PolhemusUnits::kCentimetres);
    EXPECT_EQ(t.sim().format(), fmt);
    EXPECT_EQ(t.sim().stylus_mode(), StylusMode::kPoint);
    EXPECT_EQ(t.sim().output_list(), (std::vector<int>{2, 7, 10, 1}));
  }
}

TEST(DigitizingSessionTest, NoReplyIsUnavailable) {
  ReplayTransport t("", 1);
  AcceptAll sink;
  DigitizingSessionOptions o;
  o.reply_timeout_ms = 50;
  DigitizingSession session(o, &t, &sink, nullptr, nullptr);
  EXPECT_EQ(session.Initialize().code(), StatusCode::kUnavailable);
}

TEST(DigitizingSessionTest, TrackerErrorCharRejectsThePress) {
  const std::string dir = testing::TempDir("session_err");
  AcceptAll sink;
  SessionJournal journal;
  JournalContents c;
  ASSERT_TRUE(journal.Open(dir + "/s.txt", false, &c).ok());
  std::vector<SessionEvent> events;
  DigitizingSession session(
      DigitizingSessionOptions(), nullptr, &sink, &journal,
      [&](const SessionEvent& e) { events.push_back(e); });
  PolhemusRecord r;
  r.station = 1;
  r.position = Eigen::Vector3d(10, 0, -20);  // cm, source frame
  r.error = 'u';
  ASSERT_TRUE(session.HandlePress(r, nullptr).ok());
  EXPECT_TRUE(sink.points.empty());
  ASSERT_EQ(events.back().kind, SessionEvent::Kind::kRejected);
  r.error = ' ';
  ASSERT_TRUE(session.HandlePress(r, nullptr).ok());
  ASSERT_EQ(sink.points.size(), 1u);
  // cm, Z down -> m, Z up.
  EXPECT_LT((sink.points[0] - Eigen::Vector3d(0.1, 0, 0.2)).norm(), 1e-12);
  // Undo appends "# undo": the file then holds no point in effect.
  ASSERT_TRUE(session.UndoLast().ok());
  DigitizerRecording rec;
  ASSERT_TRUE(ReadDigitizerText(dir + "/s.txt", &rec).ok());
  EXPECT_EQ(rec.points.size(), 0u);
  EXPECT_EQ(rec.undone_points, 1);
}

TEST(DigitizingSessionTest, ReferenceSensorCancelsPotMotion) {
  AcceptAll sink;
  const std::string dir = testing::TempDir("session_ref");
  SessionJournal journal;
  JournalContents c;
  ASSERT_TRUE(journal.Open(dir + "/s.txt", false, &c).ok());
  DigitizingSessionOptions o;
  o.use_reference = true;
  DigitizingSession session(o, nullptr, &sink, &journal, nullptr);
  // Source frame, cm. The pot (reference) turns 30 deg about source Z and
  // moves; the stylus touches the same point of the plant.
  const Eigen::Vector3d ref0(50, 0, 10), tip0(60, 5, -20);
  PolhemusRecord ref, tip;
  ref.station = 2;
  ref.position = ref0;
  ref.quaternion = Eigen::Vector4d(1, 0, 0, 0);
  tip.station = 1;
  tip.position = tip0;
  ASSERT_TRUE(session.HandlePress(tip, &ref).ok());
  const Eigen::Quaterniond q(
      Eigen::AngleAxisd(0.5236, Eigen::Vector3d::UnitZ()));
  const Eigen::Vector3d ref1 = ref0 + Eigen::Vector3d(3, -2, 1);
  ref.position = ref1;
  ref.quaternion = Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
  tip.position = ref1 + q * (tip0 - ref0);
  ASSERT_TRUE(session.HandlePress(tip, &ref).ok());
  ASSERT_EQ(sink.points.size(), 2u);
  EXPECT_LT((sink.points[0] - sink.points[1]).norm(), 1e-9);
  // The reference pose is journaled for --resume.
  JournalContents back;
  ASSERT_TRUE(ReadJournal(dir + "/s.txt", &back).ok());
  ASSERT_TRUE(back.reference.has_value());
  EXPECT_LT((back.reference->position_m - ref0 * 0.01).norm(), 1e-9);
  EXPECT_EQ(back.points.size(), 2u);
}

TEST(SessionJournalTest, TornLastLineIsDroppedWithAWarning) {
  const std::string dir = testing::TempDir("journal_torn");
  const std::string path = dir + "/s.txt";
  std::ofstream(path) << DigitizerTextHeader() << "0.100000 0.200000 0.300000\n"
                      << "0.400000 0.500000 0.60";  // power cut mid-line
  SessionJournal j;
  JournalContents c;
  ASSERT_TRUE(j.Open(path, true, &c).ok());
  ASSERT_EQ(c.points.size(), 1u);
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_NE(c.warnings[0].find("torn last line"), std::string::npos);
  EXPECT_NE(c.warnings[0].find("s.txt:4"), std::string::npos);
  ASSERT_TRUE(j.AppendPoint(Eigen::Vector3d(1, 2, 3)).ok());
  EXPECT_EQ(ReadAll(path),
            DigitizerTextHeader() +
                "0.100000 0.200000 0.300000\n1.000000 2.000000 3.000000\n");
}

TEST(SessionJournalTest, NeverOverwritesASession) {
  const std::string dir = testing::TempDir("journal_exists");
  const std::string path = dir + "/s.txt";
  {
    SessionJournal j;
    JournalContents c;
    ASSERT_TRUE(j.Open(path, false, &c).ok());
    ASSERT_TRUE(j.AppendPoint(Eigen::Vector3d(0, 0, 0)).ok());
    ASSERT_TRUE(
        j.AppendTransform(Eigen::Isometry3d(Eigen::Translation3d(1, 2, 3)))
            .ok());
  }
  SessionJournal j2;
  JournalContents c2;
  EXPECT_EQ(j2.Open(path, false, &c2).code(), StatusCode::kInvalidInput);
  SessionJournal j3;
  ASSERT_TRUE(j3.Open(path, true, &c2).ok());
  EXPECT_EQ(c2.points.size(), 1u);
  EXPECT_LT((c2.transform.translation() - Eigen::Vector3d(1, 2, 3)).norm(),
            1e-9);
}

}  // namespace
}  // namespace plantkit
