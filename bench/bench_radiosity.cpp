// Radiosity (algorithms/radiosity/) on cornell-box: form-factor throughput and solve time
// against patch count for both solvers. Results and how to reproduce them:
// docs/performance.md.
//
//   RadiosityHemisphereRays  rays/s of the progressive solver's row estimator (one
//                            cosine-distributed ray from a random patch, hit located to a
//                            patch): each ray is one sample of a form factor
//   RadiosityPairFormFactors link form factors/s of the hierarchical estimator (4 point
//                            pairs: Lambert's formula and one shadow ray each)
//   RadiositySolve/<solver>/<patches>
//                            one solve to a residual of 1% of the initial power, N = the
//                            patch count; Complexity() fits the growth, and the log-log slope
//                            between the largest sizes is reported in performance.md
#include <benchmark/benchmark.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <memory>

#include "algorithms/radiosity/form_factors.h"
#include "algorithms/radiosity/hierarchical_solver.h"
#include "algorithms/radiosity/progressive_solver.h"
#include "common/scene_loader.h"
#include "common/tile_renderer.h"

namespace gibench {
namespace {

using radiosity::FormFactorCounters;
using radiosity::PatchHierarchy;
using radiosity::PatchLocator;

const Scene& cornell_box() {
  static const Scene scene = load_scene(std::string(GIBENCH_SCENES_DIR) + "/cornell-box.json");
  return scene;
}

void RadiosityHemisphereRays(benchmark::State& state) {
  const SceneView view(cornell_box());
  const PatchHierarchy hierarchy(cornell_box(), 256);
  const PatchLocator locator(hierarchy);
  FormFactorCounters counters;
  constexpr uint64_t kRays = 1 << 18;
  uint64_t round = 0;
  for (auto _ : state) {
    tbb::parallel_for(
        tbb::blocked_range<uint64_t>(0, kRays, 1024), [&](const tbb::blocked_range<uint64_t>& r) {
          FlushDenormalsGuard guard;
          for (uint64_t i = r.begin(); i != r.end(); ++i) {
            Sampler sampler(1, round, i);
            const size_t patch = sampler.next_u32() % hierarchy.patch_count();
            const vec2 a = sampler.next_2d(), b = sampler.next_2d();
            benchmark::DoNotOptimize(radiosity::shoot_hemisphere_ray(
                view, hierarchy, locator, hierarchy.patch(patch), vec4(a, b), counters));
          }
        });
    ++round;
  }
  state.counters["form_factor_rays_per_s"] =
      benchmark::Counter(static_cast<double>(kRays) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
}
BENCHMARK(RadiosityHemisphereRays)->Unit(benchmark::kMillisecond)->UseRealTime();

void RadiosityPairFormFactors(benchmark::State& state) {
  const SceneView view(cornell_box());
  const PatchHierarchy hierarchy(cornell_box(), 256);
  FormFactorCounters counters;
  constexpr uint64_t kPairs = 1 << 16;
  uint64_t round = 0;
  for (auto _ : state) {
    tbb::parallel_for(
        tbb::blocked_range<uint64_t>(0, kPairs, 256), [&](const tbb::blocked_range<uint64_t>& r) {
          FlushDenormalsGuard guard;
          for (uint64_t i = r.begin(); i != r.end(); ++i) {
            Sampler sampler(2, round, i);
            const size_t p = sampler.next_u32() % hierarchy.patch_count();
            const size_t q = sampler.next_u32() % hierarchy.patch_count();
            benchmark::DoNotOptimize(radiosity::estimate_pair_form_factor(
                view, hierarchy, hierarchy.patch(p), hierarchy.patch(q), 4, sampler, counters));
          }
        });
    ++round;
  }
  state.counters["form_factors_per_s"] =
      benchmark::Counter(static_cast<double>(kPairs) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
}
BENCHMARK(RadiosityPairFormFactors)->Unit(benchmark::kMillisecond)->UseRealTime();

// The solve alone: the mesh is built outside the timed region, the solver (its initial
// links for hierarchical) inside it.
template <bool kHierarchical>
void RadiositySolve(benchmark::State& state) {
  const SceneView view(cornell_box());
  const PatchHierarchy hierarchy(cornell_box(), static_cast<uint64_t>(state.range(0)));
  const PatchLocator locator(hierarchy);
  for (auto _ : state) {
    std::unique_ptr<radiosity::RadiositySolver> solver;
    if constexpr (kHierarchical) {
      radiosity::HierarchicalSolver::Options options;
      options.seed = 1;
      solver = std::make_unique<radiosity::HierarchicalSolver>(view, hierarchy, options);
    } else {
      radiosity::ProgressiveSolver::Options options;
      options.rays_per_shot = 2 * hierarchy.patch_count();
      options.shots_per_pass = 1 << 30;
      options.convergence_threshold = 0.01;
      options.seed = 1;
      solver = std::make_unique<radiosity::ProgressiveSolver>(view, hierarchy, locator, options);
    }
    while (solver->residual() > 0.01 * solver->initial_residual()) solver->iterate();
    benchmark::DoNotOptimize(solver->patch_radiosity());
  }
  state.SetComplexityN(static_cast<int64_t>(hierarchy.patch_count()));
  state.counters["patches"] = static_cast<double>(hierarchy.patch_count());
  state.counters["N"] = state.counters["patches"];
}
BENCHMARK_TEMPLATE(RadiositySolve, false)
    ->Name("RadiositySolve/progressive")
    ->RangeMultiplier(4)
    ->Range(16, 1024)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Complexity();
BENCHMARK_TEMPLATE(RadiositySolve, true)
    ->Name("RadiositySolve/hierarchical")
    ->RangeMultiplier(4)
    ->Range(16, 4096)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Complexity();

}  // namespace
}  // namespace gibench
