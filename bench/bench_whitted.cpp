// Ray rate of the Whitted-style ray tracer (algorithms/whitted/, Whitted 1980) on
// cornell-spheres at 512×512 with stratified light sampling, 4 points per emitter: the
// issue's target is ≥ 8 million rays/s on the 2-core machine. Results and how to reproduce
// them: docs/performance.md.
//
//   WhittedRayTracer    one sample per pixel per iteration; rays_per_s counts every ray
//                       cast (camera, reflected, refracted and shadow rays)
//   WhittedBareRays     the same kinds of rays, in about the same proportions, as bare
//                       Embree queries (rtcIntersect1 / rtcOccluded1 on buffers recorded
//                       once from the pixel centres): the rate Embree alone reaches, against
//                       which the tracer's rate shows the cost of its own shading work
#include <benchmark/benchmark.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <memory>
#include <vector>

#include "algorithms/whitted/specular_branches.h"
#include "algorithms/whitted/whitted_ray_tracer.h"
#include "common/camera.h"
#include "common/scene_loader.h"
#include "common/tile_renderer.h"

namespace gibench {
namespace {

constexpr int kWhittedResolution = 512;

using Clock = std::chrono::steady_clock;

struct WhittedBench {
  Scene scene;
  std::unique_ptr<SceneView> view;
  Settings settings;
};

const WhittedBench& whitted_bench() {
  static const std::unique_ptr<WhittedBench> bench = [] {
    auto b = std::make_unique<WhittedBench>();
    b->scene = load_scene(std::string(GIBENCH_SCENES_DIR) + "/cornell-spheres.json");
    b->scene.camera.width = kWhittedResolution;
    b->scene.camera.height = kWhittedResolution;
    b->view = std::make_unique<SceneView>(b->scene);
    b->settings =
        Settings::resolve(WhittedRayTracer::info().settings,
                          {{"light_sampling", "stratified"}, {"light_samples", "4"}}, "whitted");
    return b;
  }();
  return *bench;
}

void WhittedRayTracerRate(benchmark::State& state) {
  const WhittedBench& b = whitted_bench();
  WhittedRayTracer tracer;
  tracer.prepare(*b.view, b.settings, 1);
  Film film(kWhittedResolution, kWhittedResolution);
  for (auto _ : state) {
    const auto start = Clock::now();
    tracer.advance(film, 1);
    state.SetIterationTime(std::chrono::duration<double>(Clock::now() - start).count());
  }
  const auto stats = tracer.stats();
  state.counters["rays_per_s"] =
      benchmark::Counter(stats["rays_cast"].get<double>(), benchmark::Counter::kIsRate);
  state.counters["samples_per_s"] = benchmark::Counter(
      static_cast<double>(stats["camera_rays"].get<uint64_t>()), benchmark::Counter::kIsRate);
  state.counters["rays_per_sample"] =
      stats["rays_cast"].get<double>() / stats["camera_rays"].get<double>();
  state.counters["shadow_fraction"] =
      stats["shadow_rays"].get<double>() / stats["rays_cast"].get<double>();
}
BENCHMARK(WhittedRayTracerRate)
    ->Name("WhittedRayTracer/cornell_spheres_512")
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

// The rays of one pass, recorded outside the timed region by replaying the ray tree: camera
// rays, reflected and refracted rays, and the shadow rays of the diffuse hits. Shadow rays
// are recorded towards the grid-cell centres of the emitters (same count, same geometry as
// the stratified points up to the jitter).
struct RecordedRays {
  std::vector<Ray> camera, secondary, shadow;
};

const RecordedRays& recorded_rays() {
  static const std::unique_ptr<RecordedRays> rays = [] {
    const WhittedBench& b = whitted_bench();
    auto out = std::make_unique<RecordedRays>();
    const Camera camera(b.scene.camera);
    const SceneView& view = *b.view;
    const whitted::UnitSquareRule rule(whitted::LightSampling::Grid, 4);
    Sampler unused(0, 0, 0);
    for (int y = 0; y < kWhittedResolution; ++y) {
      for (int x = 0; x < kWhittedResolution; ++x) {
        struct Pending {
          Ray ray;
          float weight;
          int depth;
        };
        std::vector<Pending> pending{
            {camera.generate_ray(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f), 1.0f,
             0}};
        out->camera.push_back(pending.back().ray);
        while (!pending.empty()) {
          const Pending current = pending.back();
          pending.pop_back();
          SurfaceHit hit;
          if (!view.intersect(current.ray, hit, current.depth == 0)) continue;
          if (hit.material->kind == MaterialKind::Diffuse) {
            const vec3 side = glm::dot(current.ray.direction, hit.geometric_normal) < 0.0f
                                  ? hit.geometric_normal
                                  : -hit.geometric_normal;
            for (const Emitter& e : view.emitters()) {
              const whitted::EmitterDomain domain(e, hit.position);
              for (int k = 0; k < rule.count(); ++k) {
                const whitted::EmitterPoint p = domain.point(rule.point(k, unused));
                const vec3 d = p.position - hit.position;
                if (glm::dot(d, e.normal) >= 0.0f || glm::dot(d, side) <= 0.0f) continue;
                out->shadow.push_back(view.spawn_ray_to(hit, p.position, p.normal, p.error));
              }
            }
            continue;
          }
          // The tracer's defaults: max_depth 16, min_contribution 1e-3.
          if (current.depth >= 16) continue;
          const auto branches = whitted::specular_branches(hit, -current.ray.direction);
          for (const auto* branch : {&branches.reflected, &branches.refracted}) {
            if (!branch->has_value()) continue;
            const float weight = current.weight * max_component((*branch)->weight);
            if (weight < 1e-3f) continue;
            const Ray next = view.spawn_ray(hit, (*branch)->direction);
            out->secondary.push_back(next);
            pending.push_back({next, weight, current.depth + 1});
          }
        }
      }
    }
    return out;
  }();
  return *rays;
}

template <class Query>
double time_parallel(const std::vector<Ray>& rays, Query&& query) {
  const auto start = Clock::now();
  tbb::parallel_for(tbb::blocked_range<size_t>(0, rays.size(), 1024),
                    [&](const tbb::blocked_range<size_t>& range) {
                      FlushDenormalsGuard guard;
                      for (size_t i = range.begin(); i != range.end(); ++i) query(rays[i]);
                    });
  return std::chrono::duration<double>(Clock::now() - start).count();
}

void WhittedBareRays(benchmark::State& state) {
  const WhittedBench& b = whitted_bench();
  const RecordedRays& rays = recorded_rays();
  const SceneView& view = *b.view;
  for (auto _ : state) {
    const double t =
        time_parallel(
            rays.camera,
            [&](const Ray& r) { benchmark::DoNotOptimize(view.nearest_hit_distance(r, true)); }) +
        time_parallel(
            rays.secondary,
            [&](const Ray& r) { benchmark::DoNotOptimize(view.nearest_hit_distance(r, false)); }) +
        time_parallel(rays.shadow,
                      [&](const Ray& r) { benchmark::DoNotOptimize(view.occluded(r)); });
    state.SetIterationTime(t);
  }
  const double per_iteration =
      static_cast<double>(rays.camera.size() + rays.secondary.size() + rays.shadow.size());
  state.counters["rays_per_s"] = benchmark::Counter(
      per_iteration * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["rays_per_sample"] = per_iteration / static_cast<double>(rays.camera.size());
  state.counters["shadow_fraction"] = static_cast<double>(rays.shadow.size()) / per_iteration;
}
BENCHMARK(WhittedBareRays)
    ->Name("WhittedBareRays/cornell_spheres_512")
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace gibench
