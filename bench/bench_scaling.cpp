// Thread scaling of every algorithm's render phase (target: two threads at least 1.8× as fast
// as one; docs/performance.md). Each iteration prepares a fresh instance (untimed) and times
// the same `advance` passes once with one worker thread and once with two
// (tbb::global_control), in alternating order, so both see the same machine state; `speedup`
// is Σ t_1 / Σ t_2 over the iterations. cornell-box at 128×128 with each algorithm's defaults
// (radiosity also with its hierarchical solver).
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <chrono>
#include <map>
#include <memory>
#include <string>

#include "algorithms/registry.h"
#include "bench/bench_scenes.h"

namespace gibench {
namespace {

// Passes per timed render, chosen so one render takes a few tenths of a second.
int passes_for(const std::string& algorithm) {
  if (algorithm == "photon") return 1;
  if (algorithm == "sppm" || algorithm == "mlt") return 4;
  return 8;
}

double timed_render(const AlgorithmEntry& entry, const SceneView& view, const Settings& settings,
                    int threads, int passes) {
  const tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                                  static_cast<size_t>(threads));
  auto algorithm = entry.create();
  algorithm->prepare(view, settings, 1);
  Film film(view.scene().camera.width, view.scene().camera.height);
  const auto start = std::chrono::steady_clock::now();
  algorithm->advance(film, passes);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// `setting` is one "key=value" override of the algorithm's defaults, or empty.
void ThreadScaling(benchmark::State& state, const char* algorithm_name, const char* setting) {
  static const Scene scene = bench::shipped_scene("cornell-box", 128);
  static const SceneView view(scene);
  const AlgorithmEntry& entry = find_algorithm(algorithm_name);
  std::map<std::string, std::string> overrides;
  if (const std::string s = setting; !s.empty())
    overrides[s.substr(0, s.find('='))] = s.substr(s.find('=') + 1);
  const Settings settings = Settings::resolve(entry.info().settings, overrides, algorithm_name);
  const int passes = passes_for(algorithm_name);
  double one = 0.0, two = 0.0;
  bool two_first = false;
  for (auto _ : state) {
    double t2 = two_first ? timed_render(entry, view, settings, 2, passes) : 0.0;
    const double t1 = timed_render(entry, view, settings, 1, passes);
    if (!two_first) t2 = timed_render(entry, view, settings, 2, passes);
    two_first = !two_first;
    one += t1;
    two += t2;
    state.SetIterationTime(t1 + t2);
  }
  state.counters["seconds_1_thread"] = one / static_cast<double>(state.iterations());
  state.counters["seconds_2_threads"] = two / static_cast<double>(state.iterations());
  state.counters["speedup"] = one / two;
  // Camera samples (pixel × pass) per second on two threads: BDPT's and MLT's rates are
  // compared with other renderers' in these units (docs/performance.md).
  const double samples = static_cast<double>(passes) * scene.camera.width * scene.camera.height;
  state.counters["samples_per_second_2_threads"] =
      samples * static_cast<double>(state.iterations()) / two;
}
BENCHMARK_CAPTURE(ThreadScaling, path, "path", "")->UseManualTime()->Iterations(5);
BENCHMARK_CAPTURE(ThreadScaling, bdpt, "bdpt", "")->UseManualTime()->Iterations(5);
BENCHMARK_CAPTURE(ThreadScaling, mlt, "mlt", "")->UseManualTime()->Iterations(5);
BENCHMARK_CAPTURE(ThreadScaling, whitted, "whitted", "")->UseManualTime()->Iterations(5);
BENCHMARK_CAPTURE(ThreadScaling, photon, "photon", "")->UseManualTime()->Iterations(5);
BENCHMARK_CAPTURE(ThreadScaling, sppm, "sppm", "")->UseManualTime()->Iterations(5);
BENCHMARK_CAPTURE(ThreadScaling, radiosity, "radiosity", "")->UseManualTime()->Iterations(5);
BENCHMARK_CAPTURE(ThreadScaling, radiosity_hierarchical, "radiosity", "solver=hierarchical")
    ->UseManualTime()
    ->Iterations(5);

}  // namespace
}  // namespace gibench
