// The libusb-1.0 implementation of UsbBackend. Only this file includes libusb.
#include <libusb.h>

#include <utility>

#include "plantkit/acquisition/usb_transport.h"

namespace plantkit {
namespace {

std::string UsbError(const std::string& what, int code) {
  return "usb: " + what + ": " + libusb_error_name(code);
}

class LibusbBackend : public UsbBackend {
 public:
  LibusbBackend() { init_status_ = libusb_init(&context_); }
  ~LibusbBackend() override {
    Close();
    if (context_ != nullptr) libusb_exit(context_);
  }

  Status Enumerate(std::vector<UsbDeviceInfo>* devices) override {
    if (init_status_ != 0)
      return Status::Unavailable(UsbError("init", init_status_));
    libusb_device** list = nullptr;
    const ssize_t n = libusb_get_device_list(context_, &list);
    if (n < 0)
      return Status::Unavailable(UsbError("list devices", static_cast<int>(n)));
    for (ssize_t i = 0; i < n; ++i) {
      libusb_device_descriptor desc;
      if (libusb_get_device_descriptor(list[i], &desc) != 0) continue;
      if (desc.idVendor != kPolhemusVendorId) continue;
      UsbDeviceInfo info;
      info.vendor_id = desc.idVendor;
      info.product_id = desc.idProduct;
      info.bus = libusb_get_bus_number(list[i]);
      info.address = libusb_get_device_address(list[i]);
      if (desc.iSerialNumber != 0) {
        libusb_device_handle* h = nullptr;
        if (libusb_open(list[i], &h) == 0) {
          unsigned char buf[128];
          const int len = libusb_get_string_descriptor_ascii(
              h, desc.iSerialNumber, buf, sizeof(buf));
          if (len > 0)
            info.serial_number.assign(reinterpret_cast<char*>(buf), len);
          libusb_close(h);
        }
      }
      devices->push_back(info);
    }
    libusb_free_device_list(list, 1);
    return Status::Ok();
  }

  Status Open(const UsbDeviceInfo& device) override {
    Close();
    libusb_device** list = nullptr;
    const ssize_t n = libusb_get_device_list(context_, &list);
    if (n < 0)
      return Status::Unavailable(UsbError("list devices", static_cast<int>(n)));
    int rc = LIBUSB_ERROR_NO_DEVICE;
    for (ssize_t i = 0; i < n; ++i) {
      if (libusb_get_bus_number(list[i]) == device.bus &&
          libusb_get_device_address(list[i]) == device.address) {
        rc = libusb_open(list[i], &handle_);
        break;
      }
    }
    libusb_free_device_list(list, 1);
    if (rc != 0) {
      handle_ = nullptr;
      return Status::Unavailable(UsbError("open", rc) +
                                 (rc == LIBUSB_ERROR_ACCESS
                                      ? " (install the Polhemus udev rules)"
                                      : ""));
    }
    libusb_set_auto_detach_kernel_driver(handle_, 1);
    int config = 0;
    if (libusb_get_configuration(handle_, &config) == 0 && config == 0) {
      libusb_set_configuration(handle_, 1);
    }
    return Status::Ok();
  }

  Status ClaimInterface(int interface_number) override {
    const int rc = libusb_claim_interface(handle_, interface_number);
    if (rc != 0) return Status::Unavailable(UsbError("claim interface", rc));
    claimed_ = interface_number;
    return Status::Ok();
  }

  int MaxPacketSize(uint8_t endpoint) override {
    if (handle_ == nullptr) return 0;
    const int size =
        libusb_get_max_packet_size(libusb_get_device(handle_), endpoint);
    return size > 0 ? size : 0;
  }

  Status BulkWrite(uint8_t endpoint,
                   const std::string& data,
                   int timeout_ms) override {
    std::string copy = data;
    int transferred = 0;
    const int rc = libusb_bulk_transfer(
        handle_, endpoint, reinterpret_cast<unsigned char*>(copy.data()),
        static_cast<int>(copy.size()), &transferred, timeout_ms);
    if (rc != 0) return Status::Unavailable(UsbError("write", rc));
    if (transferred != static_cast<int>(copy.size())) {
      return Status::Unavailable("usb: short write");
    }
    return Status::Ok();
  }

  Status BulkRead(uint8_t endpoint,
                  size_t max_bytes,
                  int timeout_ms,
                  std::string* data) override {
    return Transfer(false, endpoint, max_bytes, timeout_ms, data);
  }
  Status InterruptRead(uint8_t endpoint,
                       size_t max_bytes,
                       int timeout_ms,
                       std::string* data) override {
    return Transfer(true, endpoint, max_bytes, timeout_ms, data);
  }

  void Close() override {
    if (handle_ != nullptr) {
      if (claimed_ >= 0) libusb_release_interface(handle_, claimed_);
      libusb_close(handle_);
      handle_ = nullptr;
      claimed_ = -1;
    }
  }

 private:
  Status Transfer(bool interrupt,
                  uint8_t endpoint,
                  size_t max_bytes,
                  int timeout_ms,
                  std::string* data) {
    std::string buf(max_bytes, '\0');
    int transferred = 0;
    unsigned char* p = reinterpret_cast<unsigned char*>(buf.data());
    const int rc = interrupt
                       ? libusb_interrupt_transfer(handle_, endpoint, p,
                                                   static_cast<int>(max_bytes),
                                                   &transferred, timeout_ms)
                       : libusb_bulk_transfer(handle_, endpoint, p,
                                              static_cast<int>(max_bytes),
                                              &transferred, timeout_ms);
    if (transferred > 0) data->append(buf, 0, static_cast<size_t>(transferred));
    if (rc == 0 || rc == LIBUSB_ERROR_TIMEOUT) return Status::Ok();
    if (rc == LIBUSB_ERROR_NO_DEVICE) {
      return Status::Unavailable("usb: device unplugged");
    }
    return Status::Unavailable(UsbError("read", rc));
  }

  libusb_context* context_ = nullptr;
  int init_status_ = 0;
  libusb_device_handle* handle_ = nullptr;
  int claimed_ = -1;
};

}  // namespace

std::unique_ptr<UsbBackend> MakeLibusbBackend() {
  return std::make_unique<LibusbBackend>();
}

}  // namespace plantkit
