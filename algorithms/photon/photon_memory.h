// Refusing photon maps that cannot fit in memory before allocating them (docs/stress.md): a request
// for more photons than the machine holds is an InputError naming the estimate and the
// memory available, not a process killed by the OS part-way through tracing.
//
// Bytes per stored photon at the peak of building a map: the per-chunk vectors while
// tracing (up to 2 × 32 B with vector growth) are joined into one array (32 B): 96 B; then
// the kd-tree sorts it into a copy (32 B) beside its index (8 B per photon plus ~3 B of
// nodes at 16 photons per leaf): 75 B. kPhotonPeakBytes = 96 + 8 + 3, rounded up to 112,
// bounds what a photon costs at any moment (the global map, 43 B a photon, is kept while the
// caustic map is traced, which the sum over both maps covers).
#pragma once

#include <cstdint>
#include <string>

namespace gibench {

inline constexpr uint64_t kPhotonPeakBytes = 112;

// MemAvailable from /proc/meminfo (what the kernel can give without swapping), else the
// free physical pages from sysconf; 0 when neither is known.
uint64_t available_memory_bytes();

// Throws InputError(setting, value, …) when `photons` stored photons would need more than
// the available memory. `setting` names the setting that asked for them
// ("photon: global_photons").
void check_photon_memory(uint64_t photons, const std::string& setting);

// The most photons that may be stored before tracing must stop (available / peak bytes).
uint64_t photon_storage_limit();

}  // namespace gibench
