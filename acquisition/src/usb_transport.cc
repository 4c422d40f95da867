#include "plantkit/acquisition/usb_transport.h"

#include <cstdio>
#include <utility>

namespace plantkit {
namespace {

// Vendor 0x0F44. Endpoints from Polhemus' PiTerm and the open-source drivers
// (see docs/acquisition.md); loader IDs are the EZ-USB boot PIDs.
const PolhemusUsbIdentity kIdentities[] = {
    {0xEF12, "PATRIOT", false, 0x02, 0x82, 0, "PatriotUSB.hex"},
    {0xEF20, "PATRIOT HS", false, 0x04, 0x88, 0, "PatriotUSB2.hex"},
    {0xFF12, "LIBERTY", false, 0x02, 0x82, 0, "LbtyUsb.hex"},
    {0xFF20, "LIBERTY HS", false, 0x04, 0x88, 0, "LbtyUsbHS.hex"},
    {0x0002, "FASTRAK", false, 0x02, 0x82, 0x84, "FastrakUSB.hex"},
    {0x0003, "FASTRAK 3", false, 0x02, 0x84, 0, ""},
    {0xEF11, "PATRIOT", true, 0, 0, 0, "PatriotUSB.hex (fxload -t fx)"},
    {0xEF21, "PATRIOT HS", true, 0, 0, 0, "PatriotUSB2.hex (fxload -t fx2)"},
    {0xFF11, "LIBERTY", true, 0, 0, 0, "LbtyUsb.hex (fxload -t fx)"},
    {0xFF21, "LIBERTY HS", true, 0, 0, 0, "LbtyUsbHS.hex (fxload -t fx2)"},
    {0x0001, "FASTRAK", true, 0, 0, 0, "FastrakUSB.hex (fxload -t fx)"},
};

std::string Hex4(uint16_t v) {
  char buf[8];
  std::snprintf(buf, sizeof(buf), "%04x", v);
  return buf;
}

class UsbTransport : public ByteTransport {
 public:
  UsbTransport(std::unique_ptr<UsbBackend> backend,
               const PolhemusUsbIdentity* identity,
               UsbTransportOptions options)
      : backend_(std::move(backend)), identity_(identity), options_(options) {}
  ~UsbTransport() override { backend_->Close(); }

  Status Write(const std::string& bytes) override {
    Status s = backend_->BulkWrite(identity_->endpoint_out, bytes,
                                   options_.write_timeout_ms);
    if (!s.ok()) return s;
    // A write that ends on a packet boundary needs a zero-length packet so the
    // device sees the end of the transfer.
    const int packet = backend_->MaxPacketSize(identity_->endpoint_out);
    if (!bytes.empty() && packet > 0 && bytes.size() % packet == 0) {
      return backend_->BulkWrite(identity_->endpoint_out, std::string(),
                                 options_.write_timeout_ms);
    }
    return Status::Ok();
  }

  Status Read(int timeout_ms, size_t max_bytes, std::string* bytes) override {
    const int t = timeout_ms < options_.read_timeout_ms
                      ? timeout_ms
                      : options_.read_timeout_ms;
    const size_t n =
        max_bytes < options_.read_size ? max_bytes : options_.read_size;
    const size_t before = bytes->size();
    Status s = backend_->BulkRead(identity_->endpoint_in, n, t, bytes);
    if (!s.ok()) return s;
    if (bytes->size() == before && identity_->endpoint_interrupt_in != 0) {
      return backend_->InterruptRead(identity_->endpoint_interrupt_in, n, t,
                                     bytes);
    }
    return Status::Ok();
  }

  std::string Describe() const override {
    return std::string("usb:") + identity_->name +
           " (0f44:" + Hex4(identity_->product_id) + ")";
  }

 private:
  std::unique_ptr<UsbBackend> backend_;
  const PolhemusUsbIdentity* identity_;
  UsbTransportOptions options_;
};

}  // namespace

const PolhemusUsbIdentity* FindPolhemusUsbIdentity(uint16_t vendor_id,
                                                   uint16_t product_id) {
  if (vendor_id != kPolhemusVendorId) return nullptr;
  for (const PolhemusUsbIdentity& id : kIdentities) {
    if (id.product_id == product_id) return &id;
  }
  return nullptr;
}

Status SelectPolhemusDevice(const std::vector<UsbDeviceInfo>& devices,
                            const std::string& serial,
                            UsbDeviceInfo* chosen,
                            const PolhemusUsbIdentity** identity) {
  const UsbDeviceInfo* loader = nullptr;
  const PolhemusUsbIdentity* loader_id = nullptr;
  bool serial_mismatch = false;
  for (const UsbDeviceInfo& d : devices) {
    const PolhemusUsbIdentity* id =
        FindPolhemusUsbIdentity(d.vendor_id, d.product_id);
    if (id == nullptr) continue;
    if (id->firmware_loader) {
      if (loader == nullptr) {
        loader = &d;
        loader_id = id;
      }
      continue;
    }
    if (!serial.empty() && d.serial_number != serial) {
      serial_mismatch = true;
      continue;
    }
    *chosen = d;
    *identity = id;
    return Status::Ok();
  }
  if (loader != nullptr) {
    return Status::Unavailable(
        std::string("usb: ") + loader_id->name + " found (0f44:" +
        Hex4(loader->product_id) + " on bus " + std::to_string(loader->bus) +
        " address " + std::to_string(loader->address) +
        ") but its firmware is not loaded: install the Polhemus udev rules or "
        "run fxload with " +
        loader_id->firmware_file + ", then replug");
  }
  if (serial_mismatch) {
    return Status::NotFound("usb: no Polhemus tracker with serial number '" +
                            serial + "'");
  }
  return Status::NotFound(
      "usb: no Polhemus tracker found (vendor 0f44); check the cable and "
      "power, or use --device serial:PATH");
}

bool UsbTransportOptions::IsValid(std::string* error) const {
  if (write_timeout_ms <= 0) {
    *error = "write_timeout_ms: must be positive, got " +
             std::to_string(write_timeout_ms);
    return false;
  }
  if (read_timeout_ms <= 0) {
    *error = "read_timeout_ms: must be positive, got " +
             std::to_string(read_timeout_ms);
    return false;
  }
  if (read_size == 0) {
    *error = "read_size: must be positive";
    return false;
  }
  return true;
}

Status OpenUsbTransport(std::unique_ptr<UsbBackend> backend,
                        const std::string& serial,
                        const UsbTransportOptions& options,
                        std::unique_ptr<ByteTransport>* transport) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidInput(error);
  std::vector<UsbDeviceInfo> devices;
  Status s = backend->Enumerate(&devices);
  if (!s.ok()) return s;
  UsbDeviceInfo chosen;
  const PolhemusUsbIdentity* identity = nullptr;
  s = SelectPolhemusDevice(devices, serial, &chosen, &identity);
  if (!s.ok()) return s;
  s = backend->Open(chosen);
  if (!s.ok()) return s;
  s = backend->ClaimInterface(0);
  if (!s.ok()) {
    backend->Close();
    return s;
  }
  transport->reset(new UsbTransport(std::move(backend), identity, options));
  return Status::Ok();
}

}  // namespace plantkit
