// Byte layouts are written out by hand from the LIBERTY manual tables (2-2,
// 2-19, 2-46) and driver observations, not produced by the encoder.
#include "plantkit/acquisition/polhemus_codec.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <string>
#include <vector>

namespace plantkit {
namespace {

std::string F32(float f) {
  unsigned char b[4];
  std::memcpy(b, &f, 4);  // the test host is little-endian (x86-64, ARM)
  return std::string(reinterpret_cast<char*>(b), 4);
}
std::string U32(uint32_t v) {
  std::string s;
  for (int i = 0; i < 4; ++i)
    s.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
  return s;
}
std::string Header(const char* tag, int station, char cmd, int size) {
  std::string h;
  h += tag[0];
  h += tag[1];
  h += static_cast<char>(station);
  h += cmd;
  h += '\0';  // error
  h += '\0';  // reserved
  h += static_cast<char>(size & 0xFF);
  h += static_cast<char>(size >> 8);
  return h;
}

std::vector<PolhemusFrame> ParseAll(const PolhemusStreamOptions& o,
                                    const std::string& bytes,
                                    size_t chunk = 0) {
  PolhemusStreamParser parser(o);
  std::vector<PolhemusFrame> out;
  PolhemusFrame f;
  if (chunk == 0) chunk = bytes.size();
  for (size_t i = 0; i < bytes.size(); i += chunk) {
    parser.Append(bytes.substr(i, chunk));
    while (parser.Next(&f)) out.push_back(f);
  }
  return out;
}

TEST(PolhemusCommandTest, BytesMatchTheManual) {
  EXPECT_EQ(polhemus_command::Handshake(), "\r");
  EXPECT_EQ(polhemus_command::SingleRecord(), "P");
  EXPECT_EQ(polhemus_command::Continuous(), "C\r");
  EXPECT_EQ(polhemus_command::Format(PolhemusFormat::kAscii), "F0\r");
  EXPECT_EQ(polhemus_command::Format(PolhemusFormat::kBinary), "F1\r");
  EXPECT_EQ(polhemus_command::Units(PolhemusUnits::kInches), "U0\r");
  EXPECT_EQ(polhemus_command::Units(PolhemusUnits::kCentimetres), "U1\r");
  EXPECT_EQ(polhemus_command::OutputList(0, {2, 7, 10, 1}), "O*,2,7,10,1\r");
  EXPECT_EQ(polhemus_command::OutputList(2, {2, 4, 1}), "O2,2,4,1\r");
  EXPECT_EQ(polhemus_command::Hemisphere(0, Eigen::Vector3d(1, 0, 0)),
            "H*,1,0,0\r");
  EXPECT_EQ(polhemus_command::StylusFunction(1, StylusMode::kPoint), "L1,1\r");
  EXPECT_EQ(polhemus_command::StylusFunction(1, StylusMode::kMarker), "L1,0\r");
  EXPECT_EQ(polhemus_command::WhoAmI(), std::string("\x16\r"));
  EXPECT_EQ(polhemus_command::ActiveStations(), std::string("\x15"
                                                            "0\r"));
}

TEST(PolhemusCodecTest, DefaultPatriotAsciiRecordIs60Bytes) {
  // Sample line observed on a PATRIOT (ReTiSAR docstring), default O*,2,4,1.
  const std::string line =
      "01     8.938  -41.308    1.130  -95.834    8.138  116.702 \r\n";
  ASSERT_EQ(line.size(), 60u);
  PolhemusStreamOptions o;  // defaults: LIBERTY dialect, ASCII, {2,4,1}
  PolhemusRecord r;
  ASSERT_TRUE(DecodeAsciiRecord(o, line, &r).ok());
  EXPECT_EQ(r.station, 1);
  EXPECT_EQ(r.error, ' ');
  ASSERT_TRUE(r.position && r.euler_deg);
  EXPECT_DOUBLE_EQ(r.position->x(), 8.938);
  EXPECT_DOUBLE_EQ(r.position->y(), -41.308);
  EXPECT_DOUBLE_EQ(r.position->z(), 1.130);
  EXPECT_DOUBLE_EQ(r.euler_deg->x(), -95.834);
  EXPECT_DOUBLE_EQ(r.euler_deg->y(), 8.138);
  EXPECT_DOUBLE_EQ(r.euler_deg->z(), 116.702);
}

TEST(PolhemusCodecTest, AsciiEveryItemType) {
  PolhemusStreamOptions o;
  o.items = {2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 0, 1};
  std::string s = "02u ";                                // station 2, 'u'
  s += "   1.000   -2.500  100.125 ";                    // 2: 3(Sxxx.xxxB)
  s += " 1.234567E+001 -9.876543E-002  0.000000E+000 ";  // 3: extended
  s += "  10.000  -20.000  180.000 ";                    // 4
  s += "-1.500000E+002  4.500000E+001  1.000000E+000 ";  // 5
  s += " 1.00000  0.00000  0.00000 \r\n";                // 6: DCM rows
  s += " 0.00000  1.00000  0.00000 \r\n";
  s += " 0.00000  0.00000  1.00000 \r\n";
  s += " 0.70711  0.00000  0.70711  0.00000 ";  // 7: quaternion
  s += "123456 ";                               // 8 timestamp
  s += "4294967295 ";                           // 9 frame count
  s += "1";                                     // 10 stylus
  s += "2";                                     // 11 distortion
  s += "0";                                     // 12 sync
  s += " ";                                     // 0 space
  s += "\r\n";                                  // 1
  PolhemusRecord r;
  Status st = DecodeAsciiRecord(o, s, &r);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(r.station, 2);
  EXPECT_EQ(r.error, 'u');
  EXPECT_DOUBLE_EQ(r.position->x(), 12.34567);  // item 3 overwrote item 2
  EXPECT_DOUBLE_EQ(r.position->y(), -0.09876543);
  EXPECT_DOUBLE_EQ(r.euler_deg->x(), -150.0);
  EXPECT_DOUBLE_EQ((*r.direction_cosines)(2, 2), 1.0);
  EXPECT_DOUBLE_EQ((*r.direction_cosines)(0, 1), 0.0);
  EXPECT_DOUBLE_EQ((*r.quaternion)[0], 0.70711);
  EXPECT_EQ(*r.timestamp_ms, 123456u);
  EXPECT_EQ(*r.frame_count, 4294967295u);
  EXPECT_EQ(*r.stylus, 1);
  EXPECT_EQ(*r.distortion, 2);
  EXPECT_EQ(*r.external_sync, 0);
  // The stream parser frames this 4-line record too.
  auto frames = ParseAll(o, s + s, 7);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(*frames[1].record.frame_count, 4294967295u);
}

TEST(PolhemusCodecTest, FastrakFieldsMayTouch) {
  // 47-byte FASTRAK record (manual Rev C p.176), sample from ReTiSAR.
  const std::string line = "01   20.40 -61.06  30.01-150.70 -42.08 156.93\r\n";
  ASSERT_EQ(line.size(), 47u);
  PolhemusStreamOptions o;
  o.dialect = PolhemusDialect::kFastrak;
  PolhemusRecord r;
  ASSERT_TRUE(DecodeAsciiRecord(o, line, &r).ok());
  EXPECT_EQ(r.station, 1);
  EXPECT_DOUBLE_EQ(r.position->z(), 30.01);
  EXPECT_DOUBLE_EQ(r.euler_deg->x(), -150.70);
  EXPECT_DOUBLE_EQ(r.euler_deg->z(), 156.93);
  // Stylus item 16 and quaternion 11 in the FASTRAK numbering.
  o.items = {2, 11, 16, 1};
  const std::string s2 =
      "02 "
      "   1.00   2.00  -3.00"         // 2: 3 x Sxxx.xx
      " 0.7071 0.0000 0.7071 0.0000"  // 11: 4 x 7 characters
      "1\r\n";
  ASSERT_TRUE(DecodeAsciiRecord(o, s2, &r).ok());
  EXPECT_EQ(r.station, 2);
  EXPECT_EQ(*r.stylus, 1);
  EXPECT_DOUBLE_EQ((*r.quaternion)[2], 0.7071);
}

std::string BinaryEveryItemBody() {
  std::string b;
  b += " ";                                  // 0
  b += "\r\n";                               // 1
  b += F32(1.5f) + F32(-2.25f) + F32(3.0f);  // 2
  b += F32(4.0f) + F32(5.0f) + F32(6.0f);    // 3
  b += F32(10.f) + F32(20.f) + F32(-30.f);   // 4
  b += F32(11.f) + F32(21.f) + F32(-31.f);   // 5
  for (int i = 0; i < 9; ++i)
    b += F32(i == 0 || i == 4 || i == 8 ? 1.f : 0.f);  // 6
  b += F32(1.f) + F32(0.f) + F32(0.f) + F32(0.f);      // 7
  b += U32(987654321u);                                // 8
  b += U32(42u);                                       // 9
  b += U32(1u);                                        // 10
  b += U32(2u);                                        // 11
  b += U32(0u);                                        // 12
  return b;
}

TEST(PolhemusCodecTest, BinaryEveryItemType) {
  PolhemusStreamOptions o;
  o.format = PolhemusFormat::kBinary;
  o.items = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  const std::string body = BinaryEveryItemBody();
  ASSERT_EQ(static_cast<int>(body.size()), BinaryBodySize(o.items));
  ASSERT_EQ(body.size(), 1u + 2 + 12 * 4 + 36 + 16 + 4 * 5);
  const std::string frame =
      Header("PA", 1, 'P', static_cast<int>(body.size())) + body;
  auto frames = ParseAll(o, frame);
  ASSERT_EQ(frames.size(), 1u);
  const PolhemusRecord& r = frames[0].record;
  EXPECT_EQ(r.preamble, "PA");
  EXPECT_EQ(r.station, 1);
  EXPECT_EQ(r.command, 'P');
  EXPECT_DOUBLE_EQ(r.position->x(), 4.0);  // item 3 after item 2
  EXPECT_DOUBLE_EQ(r.euler_deg->z(), -31.0);
  EXPECT_DOUBLE_EQ((*r.direction_cosines)(1, 1), 1.0);
  EXPECT_DOUBLE_EQ((*r.quaternion)[0], 1.0);
  EXPECT_EQ(*r.timestamp_ms, 987654321u);
  EXPECT_EQ(*r.frame_count, 42u);
  EXPECT_EQ(*r.stylus, 1);
  EXPECT_EQ(*r.distortion, 2);
  EXPECT_EQ(*r.external_sync, 0);
}

TEST(PolhemusCodecTest, BinaryDefaultListIs34BytesLibertyTag) {
  PolhemusStreamOptions o;
  o.format = PolhemusFormat::kBinary;  // O*,2,4,1: 26-byte body, 34-byte frame
  const std::string body =
      F32(1) + F32(2) + F32(3) + F32(4) + F32(5) + F32(6) + "\r\n";
  const std::string frame = Header("LY", 3, 'C', 26) + body;
  ASSERT_EQ(frame.size(), 34u);
  auto frames = ParseAll(o, frame);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].record.preamble, "LY");
  EXPECT_EQ(frames[0].record.station, 3);
  EXPECT_EQ(frames[0].record.command, 'C');
  EXPECT_DOUBLE_EQ(frames[0].record.euler_deg->y(), 5.0);
}

// Two stylus records (VRPN list O n,2,7,8,10,0: 37-byte body) and a reply.
std::string TwoBinaryStylusRecords() {
  std::string s;
  for (int st = 1; st <= 2; ++st) {
    std::string body = F32(0.5f * st) + F32(-1.f) + F32(2.f) + F32(1) + F32(0) +
                       F32(0) + F32(0) + U32(1000u * st) + U32(st == 1) + " ";
    s += Header("PA", st, 'P', 37) + body;
  }
  return s;
}

TEST(PolhemusCodecTest, BinarySplitAtEveryByteOffset) {
  PolhemusStreamOptions o;
  o.format = PolhemusFormat::kBinary;
  o.items = {2, 7, 8, 10, 0};
  const std::string bytes = TwoBinaryStylusRecords();
  ASSERT_EQ(bytes.size(), 2u * 45);
  for (size_t cut = 1; cut < bytes.size(); ++cut) {
    PolhemusStreamParser parser(o);
    std::vector<PolhemusFrame> frames;
    PolhemusFrame f;
    parser.Append(bytes.substr(0, cut));
    while (parser.Next(&f)) frames.push_back(f);
    parser.Append(bytes.substr(cut));
    while (parser.Next(&f)) frames.push_back(f);
    ASSERT_EQ(frames.size(), 2u) << "cut at " << cut;
    EXPECT_EQ(frames[0].record.station, 1);
    EXPECT_EQ(*frames[0].record.stylus, 1);
    EXPECT_EQ(frames[1].record.station, 2);
    EXPECT_EQ(*frames[1].record.timestamp_ms, 2000u);
    EXPECT_EQ(parser.stats().bytes_discarded, 0);
  }
}

TEST(PolhemusCodecTest, AsciiSplitAtEveryByteOffset) {
  PolhemusStreamOptions o;
  o.items = {2, 7, 10, 1};
  const std::string a =
      "01     1.000    2.000   -3.000  1.00000  0.00000  0.00000  0.00000 "
      "1\r\n";
  const std::string b =
      "02    10.000   20.000  -30.000  0.00000  1.00000  0.00000  0.00000 "
      "0\r\n";
  const std::string bytes = a + b;
  for (size_t cut = 1; cut < bytes.size(); ++cut) {
    PolhemusStreamParser parser(o);
    std::vector<PolhemusFrame> frames;
    PolhemusFrame f;
    parser.Append(bytes.substr(0, cut));
    while (parser.Next(&f)) frames.push_back(f);
    parser.Append(bytes.substr(cut));
    while (parser.Next(&f)) frames.push_back(f);
    ASSERT_EQ(frames.size(), 2u) << "cut at " << cut;
    EXPECT_DOUBLE_EQ(frames[1].record.position->y(), 20.0);
    EXPECT_EQ(*frames[0].record.stylus, 1);
  }
}

TEST(PolhemusCodecTest, AsciiGarbageBetweenAndBeforeRecords) {
  PolhemusStreamOptions o;
  const std::string a =
      "01     8.938  -41.308    1.130  -95.834    8.138  116.702 \r\n";
  const std::string b =
      "02     1.000    2.000    3.000    0.000    0.000    0.000 \r\n";
  // Garbage with and without newlines, glued to the front of a record, and a
  // truncated record.
  const std::string bytes = "\x01\xff junk\r\n" + a + "zz#%" + b +
                            a.substr(0, 30) + "\r\n" + "01 x" + b;
  auto frames = ParseAll(o, bytes, 5);
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[0].record.station, 1);
  EXPECT_EQ(frames[1].record.station, 2);
  EXPECT_EQ(frames[2].record.station, 2);
  EXPECT_DOUBLE_EQ(frames[2].record.position->z(), 3.0);
}

TEST(PolhemusCodecTest, BinaryGarbageAndTruncationResync) {
  PolhemusStreamOptions o;
  o.format = PolhemusFormat::kBinary;
  o.items = {2, 7, 10, 1};
  auto rec = [](int st, float x) {
    std::string body = F32(x) + F32(0) + F32(0) + F32(1) + F32(0) + F32(0) +
                       F32(0) + U32(0) + "\r\n";
    return Header("PA", st, 'P', 34) + body;
  };
  std::mt19937 rng(7);
  std::string garbage;
  for (int i = 0; i < 300; ++i) garbage += static_cast<char>(rng() & 0xFF);
  const std::string bytes = garbage + rec(1, 1.f) + "PA" + rec(2, 2.f) +
                            rec(1, 3.f).substr(0, 20) + rec(1, 4.f) +
                            "PA\x01P\x00\x00\xE8\x03" + rec(2, 5.f);
  for (size_t chunk : {1u, 3u, 17u, 1000u}) {
    auto frames = ParseAll(o, bytes, chunk);
    std::vector<float> xs;
    for (auto& f : frames)
      if (f.kind == PolhemusFrame::Kind::kRecord)
        xs.push_back(f.record.position->x());
    ASSERT_EQ(xs, (std::vector<float>{1.f, 2.f, 4.f, 5.f}))
        << "chunk " << chunk;
  }
}

TEST(PolhemusCodecTest, RepliesAreNotRecords) {
  PolhemusStreamOptions o;
  // ^U0 ASCII reply: "00u" + err + blank + 4 hex detected + 4 hex active.
  const std::string u = "00u  00030003\r\n";
  auto frames = ParseAll(o, u);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].kind, PolhemusFrame::Kind::kReply);
  EXPECT_EQ(frames[0].reply.command, 'u');
  EXPECT_EQ(frames[0].reply.body, "00030003");
  // Binary ^U0 reply: header with command 21, 4-byte body.
  o.format = PolhemusFormat::kBinary;
  frames = ParseAll(o, Header("PA", 0, 0x15, 4) + U32(0x00030003));
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].kind, PolhemusFrame::Kind::kReply);
  EXPECT_EQ(frames[0].reply.command, 0x15);
  EXPECT_EQ(frames[0].reply.body, U32(0x00030003));
}

TEST(PolhemusCodecTest, EncoderRoundTripsThroughParser) {
  for (PolhemusFormat fmt : {PolhemusFormat::kAscii, PolhemusFormat::kBinary}) {
    PolhemusStreamOptions o;
    o.format = fmt;
    o.items = {2, 7, 8, 10, 1};
    PolhemusRecord r;
    r.station = 2;
    r.position = Eigen::Vector3d(12.345, -0.5, 33.25);
    r.quaternion = Eigen::Vector4d(0.5, 0.5, 0.5, 0.5);
    r.timestamp_ms = 77;
    r.stylus = 1;
    auto frames = ParseAll(o, EncodeRecord(o, r) + EncodeRecord(o, r), 9);
    ASSERT_EQ(frames.size(), 2u);
    EXPECT_NEAR(frames[0].record.position->x(), 12.345, 1e-5);
    EXPECT_EQ(*frames[1].record.stylus, 1);
    EXPECT_EQ(*frames[1].record.timestamp_ms, 77u);
  }
}

TEST(PolhemusCodecTest, OptionsValidation) {
  PolhemusStreamOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error));
  o.items = {2, 4};
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("items"), std::string::npos);
  o.items = {2, 99, 1};
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("99"), std::string::npos);
}

}  // namespace
}  // namespace plantkit
