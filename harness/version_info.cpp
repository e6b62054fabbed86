#include "harness/version_info.h"

#include <embree3/rtcore.h>
#include <fmt/format.h>
#include <oneapi/tbb/version.h>

#include <OpenImageIO/imageio.h>
#include <OpenImageIO/oiioversion.h>
#include <fstream>
#include <thread>

#include "common/embree_device.h"
#include "gibench_version.h"

namespace gibench {

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
    }
  }
  return "unknown";
}

std::string embree_isa() {
  const EmbreeDevice device;
  const auto supported = [&](RTCDeviceProperty property) {
    return rtcGetDeviceProperty(device.get(), property) != 0;
  };
  if (supported(RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED)) return "AVX-512 (16-ray packets)";
  if (supported(RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED)) return "AVX/AVX2 (8-ray packets)";
  if (supported(RTC_DEVICE_PROPERTY_NATIVE_RAY4_SUPPORTED)) return "SSE (4-ray packets)";
  return "no native ray packets";
}

std::string version_text() {
  const int oiio = OIIO::openimageio_version();  // 10000 major + 100 minor + patch
  return fmt::format(
      "gibench {}\n"
      "Embree {}\n"
      "oneTBB {} (loaded: {})\n"
      "OpenImageIO {} (loaded: {}.{}.{})\n"
      "CPU: {}, {} hardware threads; Embree kernels: {}",
      GIBENCH_CODE_VERSION, RTC_VERSION_STRING, TBB_VERSION_STRING, TBB_runtime_version(),
      OIIO_VERSION_STRING, oiio / 10000, oiio / 100 % 100, oiio % 100, cpu_model(),
      std::thread::hardware_concurrency(), embree_isa());
}

}  // namespace gibench
