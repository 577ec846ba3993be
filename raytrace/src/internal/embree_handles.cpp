#include "internal/embree_handles.hpp"

#include "umbra/model/error.hpp"

namespace umbra::raytrace_internal {

EmbreeDevice::EmbreeDevice() {
  // "verbose=0": Embree prints nothing itself; every error goes through on_error.
  device_ = DeviceHandle(rtcNewDevice("verbose=0"));
  if (!device_) {
    // rtcNewDevice reports through rtcGetDeviceError(nullptr) when it cannot create a device
    // (no supported ISA, bad configuration string).
    throw InternalError(std::string("rtcNewDevice failed: ") + error_name(rtcGetDeviceError(nullptr)));
  }
  rtcSetDeviceErrorFunction(device_.get(), &EmbreeDevice::on_error, this);
}

std::shared_ptr<EmbreeDevice> EmbreeDevice::shared() {
  // A function-local static is initialised once, thread-safely, on first use.
  static const std::shared_ptr<EmbreeDevice> device = std::make_shared<EmbreeDevice>();
  return device;
}

void EmbreeDevice::on_error(void* user, RTCError code, const char* message) noexcept {
  auto* self = static_cast<EmbreeDevice*>(user);
  try {
    std::lock_guard<std::mutex> lock(self->mutex_);
    if (self->error_count_++ == 0) {
      self->first_code_ = code;
      self->first_message_ = message != nullptr ? message : "";
    }
  } catch (...) {
    // Nothing may leave a C callback; an allocation failure here loses only the message text.
  }
}

void EmbreeDevice::check(const char* what) {
  // rtcGetDeviceError returns (and clears) the calling thread's last error; the callback record
  // also catches errors raised on Embree's worker threads.
  const RTCError thread_code = rtcGetDeviceError(device_.get());
  RTCError code = RTC_ERROR_NONE;
  std::string message;
  int count = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    code = first_code_;
    message = std::move(first_message_);
    count = error_count_;
    first_code_ = RTC_ERROR_NONE;
    first_message_.clear();
    error_count_ = 0;
  }
  if (count == 0 && thread_code == RTC_ERROR_NONE) return;
  if (count == 0) code = thread_code;
  std::string text = std::string("Embree error after ") + what + ": " + error_name(code);
  if (!message.empty()) text += ": " + message;
  if (count > 1) text += " (and " + std::to_string(count - 1) + " more)";
  throw InternalError(text);
}

const char* error_name(RTCError code) {
  switch (code) {
    case RTC_ERROR_NONE: return "RTC_ERROR_NONE";
    case RTC_ERROR_UNKNOWN: return "RTC_ERROR_UNKNOWN";
    case RTC_ERROR_INVALID_ARGUMENT: return "RTC_ERROR_INVALID_ARGUMENT";
    case RTC_ERROR_INVALID_OPERATION: return "RTC_ERROR_INVALID_OPERATION";
    case RTC_ERROR_OUT_OF_MEMORY: return "RTC_ERROR_OUT_OF_MEMORY";
    case RTC_ERROR_UNSUPPORTED_CPU: return "RTC_ERROR_UNSUPPORTED_CPU";
    case RTC_ERROR_CANCELLED: return "RTC_ERROR_CANCELLED";
  }
  return "unknown RTCError";
}

}  // namespace umbra::raytrace_internal
