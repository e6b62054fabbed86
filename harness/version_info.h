// What `gibench --version` prints and the records' provenance names: the code version, the
// libraries gibench was built against and runs with, and the machine.
#pragma once

#include <string>

namespace gibench {

// The CPU's model name from /proc/cpuinfo ("unknown" where there is none).
std::string cpu_model();

// The instruction set of the Embree kernels this CPU runs, from the widest ray packet the
// device traces natively: "AVX-512 (16-ray packets)", "AVX/AVX2 (8-ray packets)" or
// "SSE (4-ray packets)".
std::string embree_isa();

// Several lines: gibench's code version, Embree, oneTBB and OpenImageIO (as built and, where
// the library says, as loaded), the CPU with its hardware threads and Embree's ISA on it.
std::string version_text();

}  // namespace gibench
