#ifndef PLANTKIT_ACQUISITION_BYTE_TRANSPORT_H_
#define PLANTKIT_ACQUISITION_BYTE_TRANSPORT_H_

// A byte stream to and from a tracker: RS-232 (termios), USB (libusb, see
// usb_transport.h) or the replay of a recorded stream. The USB link carries the
// same byte stream as RS-232, so the codec sits on top of any of them.

#include <memory>
#include <string>
#include <vector>

#include "plantkit/data_formats/status.h"

namespace plantkit {

class ByteTransport {
 public:
  virtual ~ByteTransport() = default;
  /// Sends all bytes. Unavailable when the device is gone.
  virtual Status Write(const std::string& bytes) = 0;
  /// Waits at most `timeout_ms` for data and appends up to `max_bytes` to
  /// `*bytes`. A timeout is not an error: Ok with nothing appended means "no
  /// data". Unavailable when the device was unplugged or hung up.
  virtual Status Read(int timeout_ms, size_t max_bytes, std::string* bytes) = 0;
  /// "serial:/dev/ttyUSB0", "usb:PATRIOT (0f44:ef12)", ... for messages.
  virtual std::string Describe() const = 0;
};

/// Serial line settings. PATRIOT/LIBERTY: 8 data bits, 1 stop bit, no parity,
/// hardware handshake always off.
struct SerialOptions {
  int baud = 115200;  ///< one of 9600 19200 38400 57600 115200 230400

  bool IsValid(std::string* error) const;
};

/// Opens a serial device (or a pseudo-terminal slave) in raw 8N1 mode without
/// flow control.
Status OpenSerialTransport(const std::string& path,
                           const SerialOptions& options,
                           std::unique_ptr<ByteTransport>* transport);

/// Plays back a recorded byte stream in chunks of `chunk_size` bytes (to
/// exercise reassembly); writes are kept in written(). At the end of the
/// recording Read returns Unavailable ("end of recording").
class ReplayTransport : public ByteTransport {
 public:
  explicit ReplayTransport(std::string recording,
                           size_t chunk_size = 64,
                           std::string name = "replay");
  Status Write(const std::string& bytes) override;
  Status Read(int timeout_ms, size_t max_bytes, std::string* bytes) override;
  std::string Describe() const override { return name_; }
  const std::string& written() const { return written_; }

 private:
  std::string recording_;
  size_t chunk_size_;
  size_t offset_ = 0;
  std::string name_;
  std::string written_;
};

/// Opens "serial:PATH", "replay:FILE", "usb" or "usb:SERIAL" (the latter two
/// through libusb). Bad specs are InvalidInput naming the spec.
Status OpenTransport(const std::string& spec,
                     std::unique_ptr<ByteTransport>* transport);

}  // namespace plantkit

#endif  // PLANTKIT_ACQUISITION_BYTE_TRANSPORT_H_
