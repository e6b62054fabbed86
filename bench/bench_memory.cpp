#include "bench/bench_memory.h"

#include <benchmark/benchmark.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <vector>

#include "algorithms/registry.h"
#include "bench/bench_scenes.h"

extern char** environ;

namespace gibench::bench {

namespace {

constexpr size_t kTriangles = size_t{1} << 20;
constexpr int kResolution = 1024;

struct ProbeResult {
  double peak_rss_bytes = 0.0;
  double seconds = 0.0;
};

ProbeResult spawn_probe(const std::string& algorithm) {
  char self[4096];
  const ssize_t length = readlink("/proc/self/exe", self, sizeof(self) - 1);
  if (length <= 0) throw std::runtime_error("cannot find /proc/self/exe");
  self[length] = '\0';
  std::string flag = "--memory-probe=";
  flag.append(algorithm);
  std::vector<char*> argv{self, flag.data(), nullptr};
  const auto start = std::chrono::steady_clock::now();
  pid_t child = 0;
  if (posix_spawn(&child, self, nullptr, nullptr, argv.data(), environ) != 0)
    throw std::runtime_error("cannot start the memory probe");
  int status = 0;
  rusage usage{};
  if (wait4(child, &status, 0, &usage) != child || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error("the memory probe for " + algorithm + " failed");
  ProbeResult result;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.peak_rss_bytes = 1024.0 * static_cast<double>(usage.ru_maxrss);  // ru_maxrss is KiB
  return result;
}

void PeakMemory1MTriangles(benchmark::State& state, const char* algorithm) {
  ProbeResult result;
  for (auto _ : state) {
    try {
      result = spawn_probe(algorithm);
    } catch (const std::exception& e) {
      state.SkipWithError(e.what());
      return;
    }
    state.SetIterationTime(result.seconds);
  }
  state.counters["peak_rss_MiB"] = result.peak_rss_bytes / (1024.0 * 1024.0);
  state.counters["triangles"] = static_cast<double>(kTriangles);
}
BENCHMARK_CAPTURE(PeakMemory1MTriangles, path, "path")->UseManualTime()->Iterations(1);
BENCHMARK_CAPTURE(PeakMemory1MTriangles, whitted, "whitted")->UseManualTime()->Iterations(1);
BENCHMARK_CAPTURE(PeakMemory1MTriangles, photon, "photon")->UseManualTime()->Iterations(1);
BENCHMARK_CAPTURE(PeakMemory1MTriangles, sppm, "sppm")->UseManualTime()->Iterations(1);
// Not radiosity: it meshes at least one patch per triangle, and neither solver finishes a
// million patches in benchmark time (progressive grows as N², hierarchical links its N roots
// pairwise first); docs/performance.md gives the figures.

}  // namespace

int run_memory_probe(const std::string& algorithm) {
  const AlgorithmEntry& entry = find_algorithm(algorithm);
  const Scene scene = cornell_box_with_blob(kTriangles, kResolution);
  const SceneView view(scene);
  auto instance = entry.create();
  // Photon mapping without final gathering: the gather rays allocate nothing that lasts (the
  // maps are built in prepare), and with them one pass at 1024² takes minutes.
  using SettingValues = std::map<std::string, std::string>;
  const SettingValues settings =
      algorithm == "photon" ? SettingValues{{"gather_rays", "0"}} : SettingValues{};
  instance->prepare(view, Settings::resolve(entry.info().settings, settings, entry.info().name), 1);
  Film film(kResolution, kResolution);
  instance->advance(film, 1);
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::printf("%lld\n", 1024LL * static_cast<long long>(usage.ru_maxrss));
  return 0;
}

}  // namespace gibench::bench
