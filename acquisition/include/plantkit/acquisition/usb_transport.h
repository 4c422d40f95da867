#ifndef PLANTKIT_ACQUISITION_USB_TRANSPORT_H_
#define PLANTKIT_ACQUISITION_USB_TRANSPORT_H_

// Polhemus trackers over USB. libusb stays behind UsbBackend (implemented in
// src/ with libusb-1.0); tests implement the interface with a double.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "plantkit/acquisition/byte_transport.h"
#include "plantkit/data_formats/status.h"

namespace plantkit {

constexpr uint16_t kPolhemusVendorId = 0x0F44;

/// One row of the Polhemus USB table (vendor 0x0F44).
struct PolhemusUsbIdentity {
  uint16_t product_id = 0;
  const char* name = "";
  /// True for the EZ-USB loader IDs seen before the firmware is loaded.
  bool firmware_loader = false;
  uint8_t endpoint_out = 0;  ///< bulk OUT (host to device)
  uint8_t endpoint_in = 0;   ///< bulk IN (device to host)
  /// FASTRAK: continuous data arrive on this interrupt IN endpoint; 0 if none.
  uint8_t endpoint_interrupt_in = 0;
  const char* firmware_file = "";  ///< for the fxload hint
};

/// The identity of vendor/product, or nullptr if it is not a Polhemus tracker
/// we know.
const PolhemusUsbIdentity* FindPolhemusUsbIdentity(uint16_t vendor_id,
                                                   uint16_t product_id);

struct UsbDeviceInfo {
  uint16_t vendor_id = 0;
  uint16_t product_id = 0;
  int bus = 0;
  int address = 0;
  std::string serial_number;  ///< empty when unreadable
};

/// The libusb calls a Polhemus transport needs.
class UsbBackend {
 public:
  virtual ~UsbBackend() = default;
  virtual Status Enumerate(std::vector<UsbDeviceInfo>* devices) = 0;
  /// Opens the device (detaching a kernel driver, setting configuration 1 if
  /// none is active); one device per backend.
  virtual Status Open(const UsbDeviceInfo& device) = 0;
  virtual Status ClaimInterface(int interface_number) = 0;
  /// wMaxPacketSize of an endpoint.
  virtual int MaxPacketSize(uint8_t endpoint) = 0;
  /// `data` may be empty: a zero-length packet.
  virtual Status BulkWrite(uint8_t endpoint,
                           const std::string& data,
                           int timeout_ms) = 0;
  /// A timeout is Ok with nothing appended.
  virtual Status BulkRead(uint8_t endpoint,
                          size_t max_bytes,
                          int timeout_ms,
                          std::string* data) = 0;
  virtual Status InterruptRead(uint8_t endpoint,
                               size_t max_bytes,
                               int timeout_ms,
                               std::string* data) = 0;
  virtual void Close() = 0;
};

/// Picks the tracker to open: the first running Polhemus device (or the one
/// whose serial number is `serial`, if not empty). If only devices waiting for
/// their firmware are present, returns Unavailable with a message that says
/// the firmware is not loaded and how to load it (fxload); NotFound if no
/// Polhemus device is present.
Status SelectPolhemusDevice(const std::vector<UsbDeviceInfo>& devices,
                            const std::string& serial,
                            UsbDeviceInfo* chosen,
                            const PolhemusUsbIdentity** identity);

struct UsbTransportOptions {
  int write_timeout_ms = 100;
  /// Per bulk read; a timeout means "no data".
  int read_timeout_ms = 50;
  size_t read_size = 512;

  bool IsValid(std::string* error) const;
};

/// Selects, opens and claims interface 0 of a Polhemus tracker through
/// `backend`, which the transport then owns.
Status OpenUsbTransport(std::unique_ptr<UsbBackend> backend,
                        const std::string& serial,
                        const UsbTransportOptions& options,
                        std::unique_ptr<ByteTransport>* transport);

/// The libusb-1.0 backend (a real host controller is needed to use it).
std::unique_ptr<UsbBackend> MakeLibusbBackend();

}  // namespace plantkit

#endif  // PLANTKIT_ACQUISITION_USB_TRANSPORT_H_
