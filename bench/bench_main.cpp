// gibench_micro: every microbenchmark in one executable (docs/performance.md). Google Benchmark's
// own flags apply (--benchmark_filter, --benchmark_format=json, --benchmark_out=FILE, ...);
// --memory-probe=ALGORITHM is the child mode of the peak-memory cases (bench_memory.h).
// Results and how to reproduce them: docs/performance.md.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <exception>
#include <string_view>

#include "bench/bench_memory.h"

int main(int argc, char** argv) {
  constexpr std::string_view kProbe = "--memory-probe=";
  if (argc == 2 && std::string_view(argv[1]).starts_with(kProbe)) {
    try {
      return gibench::bench::run_memory_probe(std::string(argv[1] + kProbe.size()));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "memory probe failed: %s\n", e.what());
      return 1;
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
