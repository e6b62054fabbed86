// Peak memory of a 1M-triangle scene rendered at 1024×1024 (target: under 1 GiB;
// docs/performance.md, "Targets, measured"). Peak resident memory is a whole-process high-water
// mark, so each algorithm renders in a child process of its own — gibench_micro re-run with
// --memory-probe=ALGORITHM — and the parent reads the child's peak from wait4's rusage.
#pragma once

#include <string>

namespace gibench::bench {

// The child's job: cornell_box_with_blob(2^20 triangles, 1024) rendered with one pass of
// `algorithm` at its default settings (photon: no final gathering); prints the peak RSS in bytes on
// stdout. Returns the process exit code.
int run_memory_probe(const std::string& algorithm);

}  // namespace gibench::bench
