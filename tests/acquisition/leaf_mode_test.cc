// Leaf mode of a digitizing session: the mode rules, the simulator's plan of
// switches, the stylus angles, and leaf presses journaled, undone and resumed
// like nodes.
#include "plantkit/acquisition/leaf_mode.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <thread>

#include "common/test_util.h"
#include "plantkit/acquisition/digitizing_session.h"
#include "plantkit/acquisition/polhemus_simulator.h"
#include "plantkit/data_formats/digitizer_text.h"

namespace plantkit {
namespace {

using R = PressRole;

TEST(LeafModeTest, PartsFollowInOrderAndUndoStepsBack) {
  LeafModeTracker t;
  EXPECT_EQ(t.next(), R::kNode);
  t.Accepted(R::kNode);
  EXPECT_EQ(t.next(), R::kNode);
  t.Toggle();
  EXPECT_EQ(t.next(), R::kLeafBase);
  t.Accepted(R::kLeafBase);
  EXPECT_EQ(t.next(), R::kLeafTip);
  t.Accepted(R::kLeafTip);
  EXPECT_EQ(t.next(), R::kLeafWidth);
  t.Undone(R::kLeafTip);
  EXPECT_EQ(t.next(), R::kLeafTip);
  t.Accepted(R::kLeafTip);
  t.Accepted(R::kLeafWidth);
  EXPECT_EQ(t.next(), R::kLeafBase);  // the next leaf of the same node
  t.Accepted(R::kLeafBase);
  t.Toggle();  // ends the leaf early
  EXPECT_EQ(t.next(), R::kNode);
  t.Toggle();
  EXPECT_EQ(t.next(), R::kLeafBase);
  t.Undone(R::kNode);
  EXPECT_FALSE(t.leaf_mode());
  t.RestoreAfter(R::kLeafBase);
  EXPECT_EQ(t.next(), R::kLeafTip);
  t.RestoreAfter(R::kNode);
  EXPECT_EQ(t.next(), R::kNode);
  t.RestoreAfter(std::nullopt);
  EXPECT_EQ(t.next(), R::kNode);
  for (R r : {R::kNode, R::kLeafBase, R::kLeafTip, R::kLeafWidth}) {
    R back;
    ASSERT_TRUE(FromString(ToString(r), &back));
    EXPECT_EQ(back, r);
  }
  R x;
  EXPECT_FALSE(FromString("petiole", &x));
}

std::string Describe(const std::vector<LeafModeStep>& steps) {
  std::string s;
  for (const LeafModeStep& st : steps)
    s += st.is_switch ? "S " : std::to_string(st.press) + " ";
  return s;
}

TEST(LeafModeTest, PlanSwitchesWhereTheSessionMust) {
  // node, leaf (base tip width), leaf (base tip), node, leaf (base), node
  const std::vector<R> roles = {
      R::kNode,    R::kLeafBase, R::kLeafTip,  R::kLeafWidth, R::kLeafBase,
      R::kLeafTip, R::kNode,     R::kLeafBase, R::kLeafBase,  R::kNode};
  std::vector<LeafModeStep> steps;
  std::string error;
  ASSERT_TRUE(PlanLeafModeSteps(roles, 0, &steps, &error)) << error;
  EXPECT_EQ(Describe(steps), "0 S 1 2 3 4 5 S 6 S 7 S S 8 S 9 ");
  // Resumed after the first tip: the session is in leaf mode, width next.
  ASSERT_TRUE(PlanLeafModeSteps(roles, 3, &steps, &error)) << error;
  EXPECT_EQ(Describe(steps), "3 4 5 S 6 S 7 S S 8 S 9 ");
  ASSERT_TRUE(PlanLeafModeSteps(roles, 7, &steps, &error)) << error;
  EXPECT_EQ(Describe(steps), "S 7 S S 8 S 9 ");
  EXPECT_FALSE(PlanLeafModeSteps({R::kNode, R::kLeafTip}, 0, &steps, &error));
  EXPECT_EQ(error, "press 2: leaf_tip without the base of its leaf before it");
  EXPECT_FALSE(PlanLeafModeSteps({R::kNode, R::kLeafBase, R::kLeafWidth}, 0,
                                 &steps, &error));
  EXPECT_EQ(error,
            "press 3: leaf_width without a leaf_tip: a session records base, "
            "tip, width in this order");
  // The simulator refuses such a script, naming the press.
  PolhemusSimulatorOptions o;
  o.presses = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, 0.1)};
  o.press_roles = {R::kNode, R::kLeafTip};
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error,
            "press_roles: press 2: leaf_tip without the base of its leaf "
            "before it");
}

TEST(LeafModeTest, PolhemusAnglesRoundTrip) {
  for (const Eigen::Vector3d a :
       {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(-62, -18.5, 12),
        Eigen::Vector3d(150, 40, -170), Eigen::Vector3d(-179, 89, 5)}) {
    const Eigen::Matrix3d r = PolhemusRotation(a);
    EXPECT_LT((PolhemusEulerDeg(r) - a).norm(), 1e-9) << a.transpose();
    // Azimuth about Z first: the sensor x axis points at the azimuth,
    // tilted by the elevation (toward -Z for positive elevation: Z down in
    // the source frame, so upward).
    const Eigen::Vector3d x = r.col(0);
    const double pi = 3.14159265358979323846;
    EXPECT_NEAR(std::atan2(x.y(), x.x()) * 180 / pi, a[0], 1e-9);
    EXPECT_NEAR(-std::asin(x.z()) * 180 / pi, a[1], 1e-9);
  }
}

// Accepts everything, remembering what each press recorded.
class RecordingSink : public PressSink {
 public:
  Status Accept(const Eigen::Vector3d& p, int, std::string* d) override {
    log.push_back({R::kNode, p, false, Eigen::Vector3d::Zero(), 0});
    *d = "node";
    return Status::Ok();
  }
  Status AcceptLeaf(R role,
                    const Eigen::Vector3d& p,
                    const Eigen::Vector3d* a,
                    int,
                    std::string* d) override {
    if (role != R::kLeafBase && (log.empty() || log.back().role == R::kNode))
      return Status::InvalidInput("tip without a leaf");
    log.push_back({role, p, a != nullptr, a ? *a : Eigen::Vector3d::Zero(), 0});
    *d = ToString(role);
    return Status::Ok();
  }
  Status Undo() override {
    log.pop_back();
    return Status::Ok();
  }
  std::vector<JournalRecord> log;
};

PolhemusRecord StylusAt(const Eigen::Vector3d& plant_m,
                        const Eigen::Vector3d& angles_deg) {
  PolhemusRecord r;
  r.station = 1;
  // Source frame (+Z down) in cm; the session has origin 0.
  r.position = Eigen::Vector3d(plant_m.x(), -plant_m.y(), -plant_m.z()) * 100;
  const Eigen::Quaterniond q(PolhemusRotation(angles_deg));
  r.quaternion = Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
  return r;
}

TEST(LeafModeTest, LeafPressesAreJournaledUndoneAndResumed) {
  const std::string dir = testing::TempDir("leaf_mode_session");
  const std::string path = dir + "/s.txt";
  const Eigen::Vector3d base(0.1, 0.02, 0.3), tip(0.16, 0.05, 0.33),
      margin(0.13, 0.06, 0.31), angles(-62, -18.5, 12);
  {
    RecordingSink sink;
    SessionJournal journal;
    JournalContents contents;
    ASSERT_TRUE(journal.Open(path, false, &contents).ok());
    std::vector<SessionEvent> events;
    DigitizingSession session(
        DigitizingSessionOptions(), nullptr, &sink, &journal,
        [&](const SessionEvent& e) { events.push_back(e); });
    const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
    ASSERT_TRUE(session.HandlePress(StylusAt({0, 0, 0}, zero), nullptr).ok());
    ASSERT_TRUE(
        session.HandlePress(StylusAt({0.1, 0, 0.3}, zero), nullptr).ok());
    session.SwitchMode("test");
    ASSERT_EQ(events.back().kind, SessionEvent::Kind::kMode);
    EXPECT_EQ(events.back().role, R::kLeafBase);
    ASSERT_TRUE(session.HandlePress(StylusAt(base, angles), nullptr).ok());
    ASSERT_TRUE(session.HandlePress(StylusAt(tip, zero), nullptr).ok());
    ASSERT_TRUE(session.UndoLast().ok());  // the tip was off: press it again
    EXPECT_EQ(session.leaf_mode().next(), R::kLeafTip);
    ASSERT_TRUE(session.HandlePress(StylusAt(tip, zero), nullptr).ok());
    ASSERT_TRUE(session.HandlePress(StylusAt(margin, zero), nullptr).ok());
    EXPECT_EQ(session.leaf_mode().next(), R::kLeafBase);
    ASSERT_EQ(sink.log.size(), 5u);
    EXPECT_TRUE(sink.log[2].has_angles);
    EXPECT_LT((sink.log[2].angles_deg - angles).norm(), 1e-4);
    EXPECT_FALSE(sink.log[3].has_angles);
    EXPECT_EQ(journal.num_points(), 2);
    EXPECT_EQ(journal.num_leaf_records(), 3);
    EXPECT_EQ(session.summary().leaf_records, 4);
    EXPECT_EQ(session.summary().undone, 1);
  }
  // The journal is what the digitizer text reader reads: one leaf on node 1.
  DigitizerRecording rec;
  Status s = ReadDigitizerText(path, &rec);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(rec.points.size(), 2u);
  ASSERT_EQ(rec.leaves.size(), 1u);
  const DigitizerLeaf& leaf = rec.leaves[0];
  EXPECT_EQ(leaf.after_points, 2);
  EXPECT_LT((leaf.base - base).norm(), 1e-6);
  ASSERT_TRUE(leaf.has_angles && leaf.has_tip && leaf.has_width_point);
  EXPECT_LT((leaf.angles_deg - angles).norm(), 1e-3);
  EXPECT_LT((leaf.tip - tip).norm(), 1e-6);
  EXPECT_LT((leaf.width_point - margin).norm(), 1e-6);
  {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_NE(text.str().find("\nleaf 0.100000 0.020000 0.300000 -62.000 "
                              "-18.500 12.000\nleaf_tip 0.160000 0.050000 "
                              "0.330000\n# undo\nleaf_tip"),
              std::string::npos)
        << text.str();
  }
  // Resume: every record replayed in press order, the mode restored (the
  // leaf is complete, so the next press is another leaf's base).
  {
    RecordingSink sink;
    SessionJournal journal;
    JournalContents contents;
    ASSERT_TRUE(journal.Open(path, true, &contents).ok());
    ASSERT_EQ(contents.records.size(), 5u);
    EXPECT_EQ(contents.points.size(), 2u);
    DigitizingSession session(DigitizingSessionOptions(), nullptr, &sink,
                              &journal, nullptr);
    ASSERT_TRUE(session.Resume(contents).ok());
    ASSERT_EQ(sink.log.size(), 5u);
    const R want[] = {R::kNode, R::kNode, R::kLeafBase, R::kLeafTip,
                      R::kLeafWidth};
    for (int i = 0; i < 5; ++i) EXPECT_EQ(sink.log[i].role, want[i]) << i;
    EXPECT_LT((sink.log[2].angles_deg - angles).norm(), 1e-3);
    EXPECT_EQ(session.leaf_mode().next(), R::kLeafBase);
    EXPECT_EQ(journal.num_leaf_records(), 3);
    // Undo after resume cancels the width; the mode steps back with it.
    ASSERT_TRUE(session.UndoLast().ok());
    EXPECT_EQ(session.leaf_mode().next(), R::kLeafWidth);
    EXPECT_EQ(journal.num_leaf_records(), 2);
  }
  ASSERT_TRUE(ReadDigitizerText(path, &rec).ok());
  ASSERT_EQ(rec.leaves.size(), 1u);
  EXPECT_FALSE(rec.leaves[0].has_width_point);
}

// Serves groups of stylus records (ASCII, the session's output list), one
// group when the test releases it.
class GroupTransport : public ByteTransport {
 public:
  Status Write(const std::string&) override { return Status::Ok(); }
  Status Read(int, size_t, std::string* bytes) override {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    *bytes += pending_;
    pending_.clear();
    return Status::Ok();
  }
  std::string Describe() const override { return "groups"; }
  void Release(const std::vector<Eigen::Vector3d>& points) {
    PolhemusStreamOptions o;
    o.items = {polhemus_item::kPosition, polhemus_item::kQuaternion,
               polhemus_item::kStylus, polhemus_item::kCrLf};
    for (const Eigen::Vector3d& p : points) {
      PolhemusRecord r = StylusAt(p, Eigen::Vector3d(30, -20, 10));
      r.stylus = 1;
      pending_ += EncodeRecord(o, r);
    }
  }

 private:
  std::string pending_;
};

// The run loop: the key `l` switches (here with the stylus pattern off), and
// a double click (two records within switch_click_s and 1 cm) switches
// without recording a point.
TEST(LeafModeTest, KeyAndDoubleClickSwitchInTheRunLoop) {
  struct Group {
    std::vector<Eigen::Vector3d> records;
    bool key_after;        // press `l` once the group is handled
    size_t records_after;  // sink records once it is handled
  };
  const Eigen::Vector3d n1(0, 0, 0), n2(0, 0, 0.1), base(0.003, 0, 0.102),
      tip(0.06, 0.01, 0.13), width(0.03, 0.02, 0.11), n3(0, 0, 0.2),
      air(0.05, 0.05, 0.25);
  for (const bool pattern : {false, true}) {
    SCOPED_TRACE(pattern ? "double click" : "key");
    const std::vector<Group> groups =
        pattern
            ? std::vector<Group>{{{n1}, false, 1},       {{n2}, false, 2},
                                 {{air, air}, false, 2}, {{base}, false, 3},
                                 {{tip}, false, 4},      {{width}, false, 5},
                                 {{air, air}, false, 5}, {{n3}, false, 6}}
            : std::vector<Group>{{{n1}, false, 1},   {{n2}, true, 2},
                                 {{base}, false, 3}, {{tip}, false, 4},
                                 {{width}, true, 5}, {{n3}, false, 6}};
    const std::string dir = testing::TempDir("leaf_mode_run");
    RecordingSink sink;
    SessionJournal journal;
    JournalContents contents;
    ASSERT_TRUE(journal.Open(dir + "/s.txt", false, &contents).ok());
    GroupTransport transport;
    DigitizingSessionOptions o;
    o.format = PolhemusFormat::kAscii;
    o.switch_click_s = pattern ? 0.3 : 0.0;
    int switches = 0;
    DigitizingSession session(o, &transport, &sink, &journal,
                              [&](const SessionEvent& e) {
                                switches += e.kind == SessionEvent::Kind::kMode;
                              });
    std::atomic<bool> stop{false};
    size_t next = 0;  // groups released
    size_t want_records = 0;
    int want_switches = 0;
    bool key_due = false;
    int loops = 0;
    const Status s = session.RunWithKeys(&stop, [&]() -> char {
      if (++loops > 4000) stop = true;  // 20 s
      // The next group goes out once the previous one is handled.
      if (sink.log.size() != want_records || switches != want_switches)
        return 0;
      if (key_due) {
        key_due = false;
        ++want_switches;
        return 'l';
      }
      if (next == groups.size()) {
        stop = true;
        return 0;
      }
      transport.Release(groups[next].records);
      key_due = groups[next].key_after;
      want_records = groups[next].records_after;
      want_switches += groups[next].records.size() == 2;  // a double click
      ++next;
      return 0;
    });
    ASSERT_TRUE(s.ok()) << s.message();
    ASSERT_EQ(next, groups.size());
    EXPECT_EQ(switches, 2);
    const R want[] = {R::kNode,    R::kNode,      R::kLeafBase,
                      R::kLeafTip, R::kLeafWidth, R::kNode};
    ASSERT_EQ(sink.log.size(), 6u);
    for (int i = 0; i < 6; ++i) EXPECT_EQ(sink.log[i].role, want[i]) << i;
    EXPECT_TRUE(sink.log[2].has_angles);
    EXPECT_LT((sink.log[2].angles_deg - Eigen::Vector3d(30, -20, 10)).norm(),
              0.01);
    DigitizerRecording rec;
    ASSERT_TRUE(ReadDigitizerText(dir + "/s.txt", &rec).ok());
    EXPECT_EQ(rec.points.size(), 3u);  // no click is a point
    ASSERT_EQ(rec.leaves.size(), 1u);
    EXPECT_EQ(rec.leaves[0].after_points, 2);
    EXPECT_TRUE(rec.leaves[0].has_tip && rec.leaves[0].has_width_point);
  }
}

TEST(LeafModeTest, ASinkWithoutLeavesRejectsLeafPresses) {
  // Reference marks (and any sink without AcceptLeaf) refuse leaf presses:
  // nothing is journaled.
  struct MarksOnly : PressSink {
    Status Accept(const Eigen::Vector3d&, int, std::string* d) override {
      *d = "mark";
      return Status::Ok();
    }
    Status Undo() override { return Status::Ok(); }
  } sink;
  const std::string dir = testing::TempDir("leaf_mode_marks");
  SessionJournal journal;
  JournalContents contents;
  ASSERT_TRUE(journal.Open(dir + "/m.txt", false, &contents).ok());
  int rejected = 0;
  DigitizingSession session(DigitizingSessionOptions(), nullptr, &sink,
                            &journal, [&](const SessionEvent& e) {
                              rejected +=
                                  e.kind == SessionEvent::Kind::kRejected;
                            });
  session.SwitchMode("test");
  ASSERT_TRUE(
      session
          .HandlePress(StylusAt({0, 0, 0.1}, Eigen::Vector3d::Zero()), nullptr)
          .ok());
  EXPECT_EQ(rejected, 1);
  EXPECT_EQ(journal.num_leaf_records(), 0);
}

}  // namespace
}  // namespace plantkit
