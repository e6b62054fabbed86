#include "algorithms/photon/photon_memory.h"

#include <fmt/format.h>
#include <unistd.h>

#include <fstream>
#include <limits>
#include <sstream>

#include "common/input_error.h"

namespace gibench {

uint64_t available_memory_bytes() {
  std::ifstream meminfo("/proc/meminfo");
  std::string line;
  while (std::getline(meminfo, line)) {
    if (line.rfind("MemAvailable:", 0) != 0) continue;
    std::istringstream in(line.substr(13));
    uint64_t kibibytes = 0;
    if (in >> kibibytes) return kibibytes * 1024;
  }
  const long pages = sysconf(_SC_AVPHYS_PAGES), page_size = sysconf(_SC_PAGESIZE);
  if (pages > 0 && page_size > 0)
    return static_cast<uint64_t>(pages) * static_cast<uint64_t>(page_size);
  return 0;
}

uint64_t photon_storage_limit() {
  const uint64_t available = available_memory_bytes();
  if (available == 0) return std::numeric_limits<uint64_t>::max();
  return available / kPhotonPeakBytes;
}

void check_photon_memory(uint64_t photons, const std::string& setting) {
  const uint64_t available = available_memory_bytes();
  if (available == 0) return;  // unknown: nothing to compare with
  const double needed = static_cast<double>(photons) * static_cast<double>(kPhotonPeakBytes);
  if (needed <= static_cast<double>(available)) return;
  throw InputError(
      setting, std::to_string(photons),
      fmt::format("{} photons need about {:.3g} GB for the photon map ({} bytes per photon "
                  "while it is built) but only {:.3g} GB of memory are available "
                  "(MemAvailable): lower it to at most {}",
                  photons, needed / 1e9, kPhotonPeakBytes, static_cast<double>(available) / 1e9,
                  available / kPhotonPeakBytes));
}

}  // namespace gibench
