// RAII ownership of an Embree device with an error callback. Embree reports errors through
// a C callback; throwing through Embree's C frames is not safe, so the callback records the
// message and `throw_if_error` turns it into an exception after each API step.
#pragma once

#include <embree3/rtcore.h>

#include <mutex>
#include <stdexcept>
#include <string>

namespace gibench {

class EmbreeDevice {
 public:
  // `config` is Embree's device configuration (rtcNewDevice), for example "isa=avx2" to cap
  // the kernels' instruction set; empty for Embree's defaults.
  explicit EmbreeDevice(const std::string& config = {}) {
    device_ = rtcNewDevice(config.empty() ? nullptr : config.c_str());
    if (device_ == nullptr)
      throw std::runtime_error("Embree: cannot create a device" +
                               (config.empty() ? std::string() : " with \"" + config + "\"") +
                               " (" + error_name(rtcGetDeviceError(nullptr)) + ")");
    rtcSetDeviceErrorFunction(device_, &EmbreeDevice::on_error, this);
  }
  ~EmbreeDevice() { rtcReleaseDevice(device_); }
  EmbreeDevice(const EmbreeDevice&) = delete;
  EmbreeDevice& operator=(const EmbreeDevice&) = delete;

  RTCDevice get() const { return device_; }

  void throw_if_error(const std::string& step) {
    const RTCError code = rtcGetDeviceError(device_);
    std::string message;
    {
      std::lock_guard lock(mutex_);
      message.swap(last_message_);
    }
    if (code != RTC_ERROR_NONE || !message.empty())
      throw std::runtime_error("Embree error during " + step + ": " + error_name(code) +
                               (message.empty() ? "" : " — " + message));
  }

  static std::string error_name(RTCError code) {
    switch (code) {
      case RTC_ERROR_NONE:
        return "no error";
      case RTC_ERROR_UNKNOWN:
        return "unknown error";
      case RTC_ERROR_INVALID_ARGUMENT:
        return "invalid argument";
      case RTC_ERROR_INVALID_OPERATION:
        return "invalid operation";
      case RTC_ERROR_OUT_OF_MEMORY:
        return "out of memory";
      case RTC_ERROR_UNSUPPORTED_CPU:
        return "unsupported CPU";
      case RTC_ERROR_CANCELLED:
        return "cancelled";
    }
    return "error " + std::to_string(static_cast<int>(code));
  }

 private:
  static void on_error(void* user, RTCError, const char* text) {
    auto* self = static_cast<EmbreeDevice*>(user);
    std::lock_guard lock(self->mutex_);
    if (!self->last_message_.empty()) self->last_message_ += "; ";
    self->last_message_ += text ? text : "";
  }

  RTCDevice device_ = nullptr;
  std::mutex mutex_;
  std::string last_message_;
};

}  // namespace gibench
