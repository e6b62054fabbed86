// BVH build time against triangle count (docs/performance.md, "BVH build, metrics, film"):
// SceneView construction — Embree's high-quality, robust BVH build plus gibench's copies of the
// vertex and index buffers — for the procedural blob of bench_scenes.h at 2^12 … 2^20 triangles,
// alone in a scene. N is the triangle count; bench/fit_growth.py fits the growth exponent from the
// JSON output, and Complexity() names the closest textbook class.
#include <benchmark/benchmark.h>

#include <chrono>
#include <map>

#include "bench/bench_scenes.h"
#include "common/accel.h"

namespace gibench {
namespace {

const Scene& blob_scene(size_t triangles) {
  static std::map<size_t, Scene> cache;
  auto [it, inserted] = cache.try_emplace(triangles);
  if (inserted) {
    Scene& scene = it->second;
    scene.materials.push_back(Material{});
    Shape shape;
    shape.json_path = "procedural blob";
    shape.mesh = bench::procedural_blob(triangles, vec3(0.0f), 1.0f);
    scene.shapes.push_back(std::move(shape));
  }
  return it->second;
}

void BvhBuild(benchmark::State& state) {
  const Scene& scene = blob_scene(static_cast<size_t>(state.range(0)));
  const size_t triangles = bench::triangle_count(scene);
  size_t bytes = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const SceneView view(scene);
    state.SetIterationTime(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    bytes = view.geometry_bytes();
  }
  state.SetComplexityN(static_cast<int64_t>(triangles));
  state.counters["N"] = static_cast<double>(triangles);
  state.counters["triangles_per_s"] = benchmark::Counter(
      static_cast<double>(triangles * state.iterations()), benchmark::Counter::kIsRate);
  state.counters["geometry_bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BvhBuild)
    ->RangeMultiplier(4)
    ->Range(1 << 12, 1 << 20)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Complexity();

}  // namespace
}  // namespace gibench
