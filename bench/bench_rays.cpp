// Ray-rate and path-tracer benchmarks at 256×256 on cornell-box (and torus-instances for
// comparison); results and how to reproduce them: docs/performance.md.
//
//   CameraRays        bare Embree queries (rtcIntersect1) for jittered camera rays
//   CameraSamples     full camera samples: ray, hit record, emission, film update
//                     (the path tracer with max_bounces 0)
//   DiffuseBounceRays bare Embree queries for the cosine-distributed bounce rays of
//                     five-bounce diffuse paths
//   ShadowRays        bare rtcOccluded1 queries from those paths' vertices to the light
//   PathTracer        max_bounces 5, one sample per pixel per iteration
//   PathTracerEfficiency  the path tracer's time against the bare Embree time for the same
//                     number of camera, bounce and shadow rays, measured in the same run
#include <benchmark/benchmark.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <map>
#include <memory>
#include <vector>

#include "algorithms/path/path_tracer.h"
#include "common/bsdf.h"
#include "common/camera.h"
#include "common/lights.h"
#include "common/rng.h"
#include "common/sampling.h"
#include "common/scene_loader.h"
#include "common/tile_renderer.h"

namespace gibench {
namespace {

constexpr int kResolution = 256;

struct BenchScene {
  Scene scene;
  std::unique_ptr<SceneView> view;
  std::unique_ptr<Camera> camera;
  std::vector<Ray> camera_rays, bounce_rays, shadow_rays;
};

// Scenes are loaded once per process and kept (benchmarks run many times).
BenchScene& bench_scene(const std::string& name) {
  static std::map<std::string, std::unique_ptr<BenchScene>> cache;
  auto& slot = cache[name];
  if (!slot)
    slot = [&] {
      auto b = std::make_unique<BenchScene>();
      b->scene = load_scene(std::string(GIBENCH_SCENES_DIR) + "/" + name + ".json");
      b->scene.camera.width = kResolution;
      b->scene.camera.height = kResolution;
      b->view = std::make_unique<SceneView>(b->scene);
      b->camera = std::make_unique<Camera>(b->scene.camera);
      const LightSampler lights(*b->view);
      // Ray buffers built once, outside any timed region: camera rays, and the bounce and
      // shadow rays of five-bounce diffuse paths from them — the same kinds of rays the path
      // tracer casts at max_bounces 5 (roulette aside).
      for (int y = 0; y < kResolution; ++y) {
        for (int x = 0; x < kResolution; ++x) {
          Sampler sampler(1, static_cast<uint64_t>(y * kResolution + x), 0);
          const vec2 jitter = sampler.next_2d();
          Ray ray = b->camera->generate_ray(static_cast<float>(x) + jitter.x,
                                            static_cast<float>(y) + jitter.y);
          b->camera_rays.push_back(ray);
          for (int bounce = 0; bounce < 5; ++bounce) {
            SurfaceHit hit;
            if (!b->view->intersect(ray, hit, bounce == 0)) break;
            const vec3 wo = -ray.direction;
            LightSample light;
            const float u_select = sampler.next_1d();
            if (lights.sample(hit.position, u_select, sampler.next_2d(), light))
              b->shadow_rays.push_back(
                  b->view->spawn_ray_to(hit, light.point, light.normal, light.point_error));
            BsdfSample scattered;
            const float u_lobe = sampler.next_1d();
            if (!bsdf_sample(hit, wo, u_lobe, sampler.next_2d(), scattered)) break;
            ray = b->view->spawn_ray(hit, scattered.wi);
            b->bounce_rays.push_back(ray);
          }
        }
      }
      return b;
    }();
  return *slot;
}

using Clock = std::chrono::steady_clock;

// Traces a ray buffer in parallel chunks; returns the seconds taken.
template <class Query>
double trace_buffer(const std::vector<Ray>& rays, Query&& query) {
  const auto start = Clock::now();
  tbb::parallel_for(tbb::blocked_range<size_t>(0, rays.size(), 1024),
                    [&](const tbb::blocked_range<size_t>& range) {
                      FlushDenormalsGuard guard;
                      for (size_t i = range.begin(); i != range.end(); ++i) query(rays[i]);
                    });
  return std::chrono::duration<double>(Clock::now() - start).count();
}

double trace_camera(const BenchScene& b) {
  return trace_buffer(b.camera_rays, [&](const Ray& r) {
    benchmark::DoNotOptimize(b.view->nearest_hit_distance(r, true));
  });
}
double trace_bounces(const BenchScene& b) {
  return trace_buffer(b.bounce_rays, [&](const Ray& r) {
    benchmark::DoNotOptimize(b.view->nearest_hit_distance(r, false));
  });
}
double trace_shadows(const BenchScene& b) {
  return trace_buffer(b.shadow_rays,
                      [&](const Ray& r) { benchmark::DoNotOptimize(b.view->occluded(r)); });
}

void report_rate(benchmark::State& state, size_t items_per_iteration, const char* name) {
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * items_per_iteration));
  state.counters[name] = benchmark::Counter(
      static_cast<double>(state.iterations() * items_per_iteration), benchmark::Counter::kIsRate);
}

void CameraRays(benchmark::State& state, const char* scene) {
  const BenchScene& b = bench_scene(scene);
  for (auto _ : state) state.SetIterationTime(trace_camera(b));
  report_rate(state, b.camera_rays.size(), "rays_per_s");
}
BENCHMARK_CAPTURE(CameraRays, cornell_box, "cornell-box")
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

void DiffuseBounceRays(benchmark::State& state, const char* scene) {
  const BenchScene& b = bench_scene(scene);
  for (auto _ : state) state.SetIterationTime(trace_bounces(b));
  report_rate(state, b.bounce_rays.size(), "rays_per_s");
}
BENCHMARK_CAPTURE(DiffuseBounceRays, cornell_box, "cornell-box")
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

void ShadowRays(benchmark::State& state, const char* scene) {
  const BenchScene& b = bench_scene(scene);
  for (auto _ : state) state.SetIterationTime(trace_shadows(b));
  report_rate(state, b.shadow_rays.size(), "rays_per_s");
}
BENCHMARK_CAPTURE(ShadowRays, cornell_box, "cornell-box")
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

std::unique_ptr<PathTracer> make_path_tracer(const BenchScene& b, const std::string& bounces) {
  auto tracer = std::make_unique<PathTracer>();
  tracer->prepare(
      *b.view, Settings::resolve(PathTracer::info().settings, {{"max_bounces", bounces}}, "path"),
      1);
  return tracer;
}

void CameraSamples(benchmark::State& state, const char* scene) {
  const BenchScene& b = bench_scene(scene);
  auto tracer = make_path_tracer(b, "0");
  Film film(kResolution, kResolution);
  for (auto _ : state) {
    const auto start = Clock::now();
    tracer->advance(film, 1);
    state.SetIterationTime(std::chrono::duration<double>(Clock::now() - start).count());
  }
  report_rate(state, kResolution * kResolution, "samples_per_s");
}
BENCHMARK_CAPTURE(CameraSamples, cornell_box, "cornell-box")
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

void PathTracer(benchmark::State& state, const char* scene) {
  const BenchScene& b = bench_scene(scene);
  auto tracer = make_path_tracer(b, "5");
  Film film(kResolution, kResolution);
  for (auto _ : state) {
    const auto start = Clock::now();
    tracer->advance(film, 1);
    state.SetIterationTime(std::chrono::duration<double>(Clock::now() - start).count());
  }
  const auto stats = tracer->stats();
  report_rate(state, kResolution * kResolution, "samples_per_s");
  state.counters["rays_per_s"] =
      benchmark::Counter(stats["rays_cast"].get<double>(), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(PathTracer, cornell_box, "cornell-box")
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

// Each iteration renders one sample per pixel and then times the bare Embree queries on
// buffers of the three ray kinds; the bare time for the path tracer's ray counts is
// n_camera / r_camera + n_bounce / r_bounce + n_shadow / r_shadow.
void PathTracerEfficiency(benchmark::State& state, const char* scene) {
  const BenchScene& b = bench_scene(scene);
  auto tracer = make_path_tracer(b, "5");
  Film film(kResolution, kResolution);
  double path_seconds = 0.0, bare_seconds = 0.0;
  uint64_t previous_camera = 0, previous_extension = 0, previous_shadow = 0;
  for (auto _ : state) {
    const auto start = Clock::now();
    tracer->advance(film, 1);
    const double t = std::chrono::duration<double>(Clock::now() - start).count();
    state.SetIterationTime(t);
    path_seconds += t;
    const auto stats = tracer->stats();
    const uint64_t camera = stats["camera_rays"].get<uint64_t>() - previous_camera;
    const uint64_t extension = stats["extension_rays"].get<uint64_t>() - previous_extension;
    const uint64_t shadow = stats["shadow_rays"].get<uint64_t>() - previous_shadow;
    previous_camera += camera;
    previous_extension += extension;
    previous_shadow += shadow;
    const double r_camera = static_cast<double>(b.camera_rays.size()) / trace_camera(b);
    const double r_bounce = static_cast<double>(b.bounce_rays.size()) / trace_bounces(b);
    const double r_shadow = static_cast<double>(b.shadow_rays.size()) / trace_shadows(b);
    bare_seconds += static_cast<double>(camera) / r_camera +
                    static_cast<double>(extension) / r_bounce +
                    static_cast<double>(shadow) / r_shadow;
  }
  state.counters["efficiency"] = bare_seconds / path_seconds;
  state.counters["path_rays_per_s"] =
      benchmark::Counter(tracer->stats()["rays_cast"].get<double>(), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(PathTracerEfficiency, cornell_box, "cornell-box")
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);
// A larger mesh (2 400 instanced triangles) for comparison: shading cost per ray stays, the
// traversal cost grows.
BENCHMARK_CAPTURE(DiffuseBounceRays, torus_instances, "torus-instances")
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(PathTracerEfficiency, torus_instances, "torus-instances")
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace gibench

BENCHMARK_MAIN();
