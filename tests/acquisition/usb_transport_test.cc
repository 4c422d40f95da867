#include "plantkit/acquisition/usb_transport.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

namespace plantkit {
namespace {

// Records every call; serves canned IN data.
struct FakeUsbLog {
  std::vector<UsbDeviceInfo> devices;
  std::vector<std::string> calls;
  std::vector<std::pair<int, std::string>> writes;  // endpoint, bytes
  std::vector<std::string> in_chunks;
  int max_packet = 64;
  bool unplugged = false;
};

class FakeUsbBackend : public UsbBackend {
 public:
  explicit FakeUsbBackend(FakeUsbLog* log) : log_(log) {}
  Status Enumerate(std::vector<UsbDeviceInfo>* devices) override {
    log_->calls.push_back("enumerate");
    *devices = log_->devices;
    return Status::Ok();
  }
  Status Open(const UsbDeviceInfo& d) override {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "open %04x", d.product_id);
    log_->calls.push_back(buf);
    return Status::Ok();
  }
  Status ClaimInterface(int i) override {
    log_->calls.push_back("claim " + std::to_string(i));
    return Status::Ok();
  }
  int MaxPacketSize(uint8_t) override { return log_->max_packet; }
  Status BulkWrite(uint8_t ep, const std::string& data, int) override {
    log_->writes.emplace_back(ep, data);
    return Status::Ok();
  }
  Status BulkRead(uint8_t ep,
                  size_t max_bytes,
                  int,
                  std::string* data) override {
    log_->calls.push_back("bulk_in " + std::to_string(ep));
    if (log_->unplugged) return Status::Unavailable("usb: device unplugged");
    if (log_->in_chunks.empty()) return Status::Ok();  // timeout: no data
    std::string chunk = log_->in_chunks.front();
    log_->in_chunks.erase(log_->in_chunks.begin());
    data->append(chunk.substr(0, max_bytes));
    return Status::Ok();
  }
  Status InterruptRead(uint8_t ep, size_t, int, std::string*) override {
    log_->calls.push_back("interrupt_in " + std::to_string(ep));
    return Status::Ok();
  }
  void Close() override { log_->calls.push_back("close"); }

 private:
  FakeUsbLog* log_;
};

UsbDeviceInfo Dev(uint16_t vid, uint16_t pid, const std::string& serial = "") {
  UsbDeviceInfo d;
  d.vendor_id = vid;
  d.product_id = pid;
  d.bus = 1;
  d.address = 7;
  d.serial_number = serial;
  return d;
}

TEST(UsbTransportTest, IdentityTable) {
  struct Row {
    uint16_t pid;
    bool loader;
    int out, in;
  };
  const Row rows[] = {{0xEF12, false, 0x02, 0x82}, {0xEF20, false, 0x04, 0x88},
                      {0xFF12, false, 0x02, 0x82}, {0xFF20, false, 0x04, 0x88},
                      {0x0002, false, 0x02, 0x82}, {0x0003, false, 0x02, 0x84},
                      {0xEF11, true, 0, 0},        {0xEF21, true, 0, 0},
                      {0xFF11, true, 0, 0},        {0xFF21, true, 0, 0},
                      {0x0001, true, 0, 0}};
  for (const Row& r : rows) {
    const PolhemusUsbIdentity* id = FindPolhemusUsbIdentity(0x0F44, r.pid);
    ASSERT_NE(id, nullptr) << std::hex << r.pid;
    EXPECT_EQ(id->firmware_loader, r.loader);
    if (!r.loader) {
      EXPECT_EQ(id->endpoint_out, r.out);
      EXPECT_EQ(id->endpoint_in, r.in);
    }
  }
  EXPECT_EQ(FindPolhemusUsbIdentity(0x0F44, 0x0002)->endpoint_interrupt_in,
            0x84);
  EXPECT_EQ(FindPolhemusUsbIdentity(0x1234, 0xEF12), nullptr);
  EXPECT_EQ(FindPolhemusUsbIdentity(0x0F44, 0xBEEF), nullptr);
}

TEST(UsbTransportTest, FirmwareNotLoadedMessage) {
  for (uint16_t pid : {0xEF11, 0xEF21, 0xFF11, 0xFF21, 0x0001}) {
    auto log = std::make_unique<FakeUsbLog>();
    log->devices = {Dev(0x046d, 0xc52b), Dev(0x0F44, pid)};
    std::unique_ptr<ByteTransport> t;
    Status s = OpenUsbTransport(std::make_unique<FakeUsbBackend>(log.get()), "",
                                UsbTransportOptions(), &t);
    EXPECT_EQ(s.code(), StatusCode::kUnavailable);
    EXPECT_NE(s.message().find("firmware is not loaded"), std::string::npos)
        << s.message();
    EXPECT_NE(s.message().find("fxload"), std::string::npos);
    EXPECT_EQ(t, nullptr);
    // Never opened: no endpoints are looked for on a loader device.
    for (const auto& c : log->calls)
      EXPECT_EQ(c.rfind("open", 0), std::string::npos);
  }
}

TEST(UsbTransportTest, NoDeviceAndSerialSelection) {
  FakeUsbLog log;
  log.devices = {Dev(0x046d, 0xc52b)};
  std::unique_ptr<ByteTransport> t;
  Status s = OpenUsbTransport(std::make_unique<FakeUsbBackend>(&log), "",
                              UsbTransportOptions(), &t);
  EXPECT_EQ(s.code(), StatusCode::kNotFound);

  UsbDeviceInfo chosen;
  const PolhemusUsbIdentity* id = nullptr;
  const std::vector<UsbDeviceInfo> two = {Dev(0x0F44, 0xEF11),
                                          Dev(0x0F44, 0xEF12, "A1"),
                                          Dev(0x0F44, 0xFF20, "B2")};
  ASSERT_TRUE(SelectPolhemusDevice(two, "B2", &chosen, &id).ok());
  EXPECT_EQ(chosen.product_id, 0xFF20);
  ASSERT_TRUE(SelectPolhemusDevice(two, "", &chosen, &id).ok());
  EXPECT_EQ(chosen.product_id, 0xEF12);  // a running device wins over a loader
  // The unknown serial may be the device still waiting for its firmware.
  EXPECT_EQ(SelectPolhemusDevice(two, "C3", &chosen, &id).code(),
            StatusCode::kUnavailable);
  const std::vector<UsbDeviceInfo> running(two.begin() + 1, two.end());
  Status s3 = SelectPolhemusDevice(running, "C3", &chosen, &id);
  EXPECT_EQ(s3.code(), StatusCode::kNotFound);
  EXPECT_NE(s3.message().find("C3"), std::string::npos);
}

TEST(UsbTransportTest, OpensClaimsInterfaceZeroAndUsesEndpoints) {
  FakeUsbLog log;
  log.devices = {Dev(0x0F44, 0xEF20)};  // PATRIOT HS: OUT 0x04, IN 0x88
  log.in_chunks = {"01 ", "", "abc"};
  std::unique_ptr<ByteTransport> t;
  ASSERT_TRUE(OpenUsbTransport(std::make_unique<FakeUsbBackend>(&log), "",
                               UsbTransportOptions(), &t)
                  .ok());
  EXPECT_EQ(log.calls[0], "enumerate");
  EXPECT_EQ(log.calls[1], "open ef20");
  EXPECT_EQ(log.calls[2], "claim 0");
  ASSERT_TRUE(t->Write("F1\r").ok());
  ASSERT_EQ(log.writes.size(), 1u);
  EXPECT_EQ(log.writes[0].first, 0x04);
  // A write of exactly one packet is followed by a zero-length packet.
  ASSERT_TRUE(t->Write(std::string(64, 'x')).ok());
  ASSERT_EQ(log.writes.size(), 3u);
  EXPECT_EQ(log.writes[2].second, "");
  std::string in;
  ASSERT_TRUE(t->Read(50, 512, &in).ok());
  ASSERT_TRUE(t->Read(50, 512, &in).ok());  // timeout: no data, not an error
  ASSERT_TRUE(t->Read(50, 512, &in).ok());
  EXPECT_EQ(in, "01 abc");
  EXPECT_NE(log.calls[3].find("bulk_in 136"), std::string::npos);  // 0x88
  log.unplugged = true;
  EXPECT_EQ(t->Read(50, 512, &in).code(), StatusCode::kUnavailable);
  t.reset();
  EXPECT_EQ(log.calls.back(), "close");
}

TEST(UsbTransportTest, FastrakReadsInterruptEndpointWhenBulkIsEmpty) {
  FakeUsbLog log;
  log.devices = {Dev(0x0F44, 0x0002)};
  std::unique_ptr<ByteTransport> t;
  ASSERT_TRUE(OpenUsbTransport(std::make_unique<FakeUsbBackend>(&log), "",
                               UsbTransportOptions(), &t)
                  .ok());
  std::string in;
  ASSERT_TRUE(t->Read(50, 512, &in).ok());
  EXPECT_EQ(log.calls.back(), "interrupt_in 132");  // 0x84
}

}  // namespace
}  // namespace plantkit
