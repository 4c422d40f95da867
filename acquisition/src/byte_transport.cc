#include "plantkit/acquisition/byte_transport.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <sstream>
#include <utility>

#include "plantkit/acquisition/usb_transport.h"
#include "plantkit/data_formats/atomic_file.h"

namespace plantkit {
namespace {

std::string Errno(const std::string& what) {
  return what + ": " + std::strerror(errno);
}

bool BaudConstant(int baud, speed_t* speed) {
  switch (baud) {
    case 9600:
      *speed = B9600;
      return true;
    case 19200:
      *speed = B19200;
      return true;
    case 38400:
      *speed = B38400;
      return true;
    case 57600:
      *speed = B57600;
      return true;
    case 115200:
      *speed = B115200;
      return true;
    case 230400:
      *speed = B230400;
      return true;
    default:
      return false;
  }
}

class SerialTransport : public ByteTransport {
 public:
  SerialTransport(int fd, std::string path) : fd_(fd), path_(std::move(path)) {}
  ~SerialTransport() override {
    if (fd_ >= 0) close(fd_);
  }

  Status Write(const std::string& bytes) override {
    size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = write(fd_, bytes.data() + done, bytes.size() - done);
      if (n < 0) {
        if (errno == EINTR) continue;
        if (errno == EAGAIN) {
          pollfd p{fd_, POLLOUT, 0};
          poll(&p, 1, 100);
          continue;
        }
        return Status::Unavailable(Errno("serial:" + path_ + ": write"));
      }
      done += static_cast<size_t>(n);
    }
    return Status::Ok();
  }

  Status Read(int timeout_ms, size_t max_bytes, std::string* bytes) override {
    pollfd p{fd_, POLLIN, 0};
    const int r = poll(&p, 1, timeout_ms);
    if (r < 0) {
      if (errno == EINTR) return Status::Ok();
      return Status::Unavailable(Errno("serial:" + path_ + ": poll"));
    }
    if (r == 0) return Status::Ok();
    if (p.revents & POLLIN) {
      char buf[4096];
      const ssize_t n =
          read(fd_, buf, max_bytes < sizeof(buf) ? max_bytes : sizeof(buf));
      if (n > 0) {
        bytes->append(buf, static_cast<size_t>(n));
        return Status::Ok();
      }
      if (n < 0 && (errno == EINTR || errno == EAGAIN)) return Status::Ok();
      if (n == 0 || errno == EIO) {
        return Status::Unavailable("serial:" + path_ +
                                   ": device hung up (cable unplugged?)");
      }
      return Status::Unavailable(Errno("serial:" + path_ + ": read"));
    }
    if (p.revents & (POLLHUP | POLLERR | POLLNVAL)) {
      return Status::Unavailable("serial:" + path_ +
                                 ": device hung up (cable unplugged?)");
    }
    return Status::Ok();
  }

  std::string Describe() const override { return "serial:" + path_; }

 private:
  int fd_;
  std::string path_;
};

}  // namespace

bool SerialOptions::IsValid(std::string* error) const {
  speed_t s;
  if (!BaudConstant(baud, &s)) {
    *error = "baud: " + std::to_string(baud) +
             " is not one of 9600 19200 38400 57600 115200 230400";
    return false;
  }
  return true;
}

Status OpenSerialTransport(const std::string& path,
                           const SerialOptions& options,
                           std::unique_ptr<ByteTransport>* transport) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidInput(error);
  const int fd = open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int e = errno;
    const std::string msg =
        "serial:" + path + ": cannot open: " + std::strerror(e);
    return e == ENOENT ? Status::NotFound(msg) : Status::IoError(msg);
  }
  termios tio;
  if (tcgetattr(fd, &tio) != 0) {
    const std::string msg = Errno("serial:" + path + ": not a serial device");
    close(fd);
    return Status::InvalidInput(msg);
  }
  cfmakeraw(&tio);
  tio.c_cflag &= ~(PARENB | CSTOPB | CSIZE | CRTSCTS);
  tio.c_cflag |= CS8 | CLOCAL | CREAD;
  tio.c_iflag &= ~(IXON | IXOFF | IXANY);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  speed_t speed;
  BaudConstant(options.baud, &speed);
  cfsetispeed(&tio, speed);
  cfsetospeed(&tio, speed);
  if (tcsetattr(fd, TCSANOW, &tio) != 0) {
    const std::string msg = Errno("serial:" + path + ": cannot configure");
    close(fd);
    return Status::IoError(msg);
  }
  tcflush(fd, TCIOFLUSH);
  transport->reset(new SerialTransport(fd, path));
  return Status::Ok();
}

ReplayTransport::ReplayTransport(std::string recording,
                                 size_t chunk_size,
                                 std::string name)
    : recording_(std::move(recording)),
      chunk_size_(chunk_size == 0 ? 1 : chunk_size),
      name_(std::move(name)) {}

Status ReplayTransport::Write(const std::string& bytes) {
  written_ += bytes;
  return Status::Ok();
}

Status ReplayTransport::Read(int timeout_ms,
                             size_t max_bytes,
                             std::string* bytes) {
  (void)timeout_ms;
  if (offset_ >= recording_.size()) {
    return Status::Unavailable(name_ + ": end of recording");
  }
  const size_t n =
      std::min({chunk_size_, max_bytes, recording_.size() - offset_});
  bytes->append(recording_, offset_, n);
  offset_ += n;
  return Status::Ok();
}

Status OpenTransport(const std::string& spec,
                     std::unique_ptr<ByteTransport>* transport) {
  if (spec.rfind("serial:", 0) == 0 && spec.size() > 7) {
    return OpenSerialTransport(spec.substr(7), SerialOptions(), transport);
  }
  if (spec.rfind("replay:", 0) == 0 && spec.size() > 7) {
    // Through the input policy: a FIFO or device named as a recording is
    // refused instead of blocking.
    std::string bytes;
    Status read = ReadFileToString(spec.substr(7), &bytes);
    if (!read.ok()) return read;
    transport->reset(new ReplayTransport(std::move(bytes), 64, spec));
    return Status::Ok();
  }
  if (spec == "usb" || spec.rfind("usb:", 0) == 0) {
    const std::string serial = spec.size() > 4 ? spec.substr(4) : "";
    return OpenUsbTransport(MakeLibusbBackend(), serial, UsbTransportOptions(),
                            transport);
  }
  return Status::InvalidInput("--device '" + spec +
                              "': expected serial:PATH, usb, usb:SERIAL or "
                              "replay:FILE");
}

}  // namespace plantkit
