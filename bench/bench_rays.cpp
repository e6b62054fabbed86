// Ray-rate and path-tracer benchmarks at 256×256 on cornell-box, and on cornell-box with a
// procedural mesh of 2^20 triangles (blob_1m) where traversal dominates; results and how to
// reproduce them: docs/performance.md.
//
//   CameraRays        bare Embree queries (rtcIntersect1) for jittered camera rays
//   CameraSamples     full camera samples: ray, hit record, emission, film update
//                     (the path tracer with max_bounces 0)
//   DiffuseBounceRays bare Embree queries for the cosine-distributed bounce rays of
//                     five-bounce diffuse paths
//   ShadowRays        bare rtcOccluded1 queries from those paths' vertices to the light
//   *Streams          the same buffers through the stream calls the path tracer makes
//                     (rtcIntersect1M / rtcOccluded1M, 256 rays per call; camera rays in
//                     16×16 tile order, flagged coherent)
//   PathTracer        max_bounces 5, one sample per pixel per iteration
//   PathTracerEfficiency  the path tracer's time against the bare Embree time for the same
//                     number of camera, bounce and shadow rays, measured in the same run
#include <benchmark/benchmark.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <ctime>
#include <map>
#include <memory>
#include <vector>

#include "algorithms/path/path_tracer.h"
#include "bench/bench_scenes.h"
#include "common/bsdf.h"
#include "common/camera.h"
#include "common/lights.h"
#include "common/rng.h"
#include "common/sampling.h"
#include "common/tile_renderer.h"

namespace gibench {
namespace {

constexpr int kResolution = 256;

struct BenchScene {
  Scene scene;
  std::unique_ptr<SceneView> view;
  std::unique_ptr<Camera> camera;
  std::vector<Ray> camera_rays, bounce_rays, shadow_rays;
  std::vector<Ray> tiled_camera_rays;  // camera_rays in the path tracer's 16×16 tile order
};

// Scenes are loaded once per process and kept (benchmarks run many times).
BenchScene& bench_scene(const std::string& name) {
  static std::map<std::string, std::unique_ptr<BenchScene>> cache;
  auto& slot = cache[name];
  if (!slot)
    slot = [&] {
      auto b = std::make_unique<BenchScene>();
      b->scene = name == "blob-1m" ? bench::cornell_box_with_blob(size_t{1} << 20, kResolution)
                                   : bench::shipped_scene(name, kResolution);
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
      for (int ty = 0; ty < kResolution; ty += kTileSize)
        for (int tx = 0; tx < kResolution; tx += kTileSize)
          for (int y = ty; y < ty + kTileSize; ++y)
            for (int x = tx; x < tx + kTileSize; ++x)
              b->tiled_camera_rays.push_back(
                  b->camera_rays[static_cast<size_t>(y * kResolution + x)]);
      return b;
    }();
  return *slot;
}

using Clock = std::chrono::steady_clock;

// CPU time of the whole process (every thread), in seconds.
double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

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

// The stream calls' batch: one 16×16 tile, as in the path tracer.
constexpr size_t kStreamBatch = 256;

// Traces a ray buffer in parallel chunks of kStreamBatch rays, one stream call per chunk
// (the buffer's tail, less than one chunk, included); returns the seconds taken.
template <class StreamQuery>
double trace_stream_buffer(const std::vector<Ray>& rays, StreamQuery&& query) {
  const size_t chunks = (rays.size() + kStreamBatch - 1) / kStreamBatch;
  const auto start = Clock::now();
  tbb::parallel_for(tbb::blocked_range<size_t>(0, chunks, 4),
                    [&](const tbb::blocked_range<size_t>& range) {
                      FlushDenormalsGuard guard;
                      for (size_t c = range.begin(); c != range.end(); ++c) {
                        const size_t first = c * kStreamBatch;
                        query(&rays[first], std::min(kStreamBatch, rays.size() - first));
                      }
                    });
  return std::chrono::duration<double>(Clock::now() - start).count();
}

double stream_intersections(const BenchScene& b, const std::vector<Ray>& buffer, bool coherent) {
  return trace_stream_buffer(buffer, [&](const Ray* rays, size_t n) {
    thread_local std::vector<RTCRayHit> scratch;
    float distances[kStreamBatch];
    b.view->nearest_hit_distances(rays, n, coherent, scratch, distances);
    benchmark::DoNotOptimize(distances[0]);
  });
}
double stream_camera(const BenchScene& b) {
  return stream_intersections(b, b.tiled_camera_rays, true);
}
double stream_bounces(const BenchScene& b) {
  return stream_intersections(b, b.bounce_rays, false);
}
double stream_shadows(const BenchScene& b) {
  return trace_stream_buffer(b.shadow_rays, [&](const Ray* rays, size_t n) {
    thread_local std::vector<RTCRay> scratch;
    uint8_t blocked[kStreamBatch];
    b.view->occluded_stream(rays, n, scratch, blocked);
    benchmark::DoNotOptimize(blocked[0]);
  });
}

void report_rate(benchmark::State& state, size_t items_per_iteration, const char* name) {
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * items_per_iteration));
  state.counters[name] = benchmark::Counter(
      static_cast<double>(state.iterations() * items_per_iteration), benchmark::Counter::kIsRate);
}

// One bare buffer per iteration: `time_buffer` traces it and returns the seconds taken.
void bare_ray_rate(benchmark::State& state, const char* scene,
                   double (*time_buffer)(const BenchScene&), std::vector<Ray> BenchScene::*buffer) {
  const BenchScene& b = bench_scene(scene);
  for (auto _ : state) state.SetIterationTime(time_buffer(b));
  report_rate(state, (b.*buffer).size(), "rays_per_s");
}

void CameraRays(benchmark::State& state, const char* scene) {
  bare_ray_rate(state, scene, trace_camera, &BenchScene::camera_rays);
}
void DiffuseBounceRays(benchmark::State& state, const char* scene) {
  bare_ray_rate(state, scene, trace_bounces, &BenchScene::bounce_rays);
}
void ShadowRays(benchmark::State& state, const char* scene) {
  bare_ray_rate(state, scene, trace_shadows, &BenchScene::shadow_rays);
}
void CameraRayStreams(benchmark::State& state, const char* scene) {
  bare_ray_rate(state, scene, stream_camera, &BenchScene::tiled_camera_rays);
}
void DiffuseBounceRayStreams(benchmark::State& state, const char* scene) {
  bare_ray_rate(state, scene, stream_bounces, &BenchScene::bounce_rays);
}
void ShadowRayStreams(benchmark::State& state, const char* scene) {
  bare_ray_rate(state, scene, stream_shadows, &BenchScene::shadow_rays);
}
BENCHMARK_CAPTURE(CameraRays, cornell_box, "cornell-box")
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(DiffuseBounceRays, cornell_box, "cornell-box")
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(ShadowRays, cornell_box, "cornell-box")
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(CameraRayStreams, cornell_box, "cornell-box")
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(DiffuseBounceRayStreams, cornell_box, "cornell-box")
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(ShadowRayStreams, cornell_box, "cornell-box")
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
// buffers of the three ray kinds, so both are measured under the same machine load. The
// bare buffers go through the stream calls the path tracer makes (same API, same batch of
// 256); the `_single` counters time them as one call per ray instead (rtcIntersect1 /
// rtcOccluded1), for comparison.
//   target_ratio  the path tracer's rays/s over bare Embree's rate for incoherent (diffuse
//                 bounce) rays: the target (≥ 0.8; docs/performance.md)
//   efficiency    stricter: the bare time for the path tracer's own ray counts,
//                 n_camera / r_camera + n_bounce / r_bounce + n_shadow / r_shadow, over the
//                 path tracer's time (camera and shadow rays are cheaper than bounce rays)
//   *_cpu         the same two ratios from process CPU time instead of wall time: on a
//                 shared machine they move less with the other processes' load
void PathTracerEfficiency(benchmark::State& state, const char* scene) {
  const BenchScene& b = bench_scene(scene);
  auto tracer = make_path_tracer(b, "5");
  Film film(kResolution, kResolution);
  // Seconds summed over the iterations: [0] stream calls, [1] single-ray calls.
  struct Sums {
    double bare = 0.0, bare_cpu = 0.0, bounce = 0.0, bounce_cpu = 0.0;
  } sums[2];
  double path_seconds = 0.0, path_cpu = 0.0;
  uint64_t bounce_rays = 0, previous_camera = 0, previous_extension = 0, previous_shadow = 0;
  const auto n = [](const std::vector<Ray>& rays) { return static_cast<double>(rays.size()); };
  for (auto _ : state) {
    const double cpu_start = process_cpu_seconds();
    const auto start = Clock::now();
    tracer->advance(film, 1);
    const double t = std::chrono::duration<double>(Clock::now() - start).count();
    const double t_cpu = process_cpu_seconds() - cpu_start;
    state.SetIterationTime(t);
    path_seconds += t;
    path_cpu += t_cpu;
    const auto stats = tracer->stats();
    const double camera =
        static_cast<double>(stats["camera_rays"].get<uint64_t>() - previous_camera);
    const double extension =
        static_cast<double>(stats["extension_rays"].get<uint64_t>() - previous_extension);
    const double shadow =
        static_cast<double>(stats["shadow_rays"].get<uint64_t>() - previous_shadow);
    previous_camera = stats["camera_rays"].get<uint64_t>();
    previous_extension = stats["extension_rays"].get<uint64_t>();
    previous_shadow = stats["shadow_rays"].get<uint64_t>();
    for (int single = 0; single < 2; ++single) {
      const double c0 = process_cpu_seconds();
      const double t_camera = single ? trace_camera(b) : stream_camera(b);
      const double c1 = process_cpu_seconds();
      const double t_bounce = single ? trace_bounces(b) : stream_bounces(b);
      const double c2 = process_cpu_seconds();
      const double t_shadow = single ? trace_shadows(b) : stream_shadows(b);
      const double c3 = process_cpu_seconds();
      Sums& sum = sums[single];
      sum.bare += camera * t_camera / n(b.camera_rays) + extension * t_bounce / n(b.bounce_rays) +
                  shadow * t_shadow / n(b.shadow_rays);
      sum.bare_cpu += camera * (c1 - c0) / n(b.camera_rays) +
                      extension * (c2 - c1) / n(b.bounce_rays) +
                      shadow * (c3 - c2) / n(b.shadow_rays);
      sum.bounce += t_bounce;
      sum.bounce_cpu += c2 - c1;
    }
    bounce_rays += b.bounce_rays.size();
  }
  const double path_rays = tracer->stats()["rays_cast"].get<double>();
  const double bounce = static_cast<double>(bounce_rays);
  for (int single = 0; single < 2; ++single) {
    const Sums& sum = sums[single];
    const std::string suffix = single ? "_single" : "";
    state.counters["target_ratio" + suffix] = (path_rays / path_seconds) / (bounce / sum.bounce);
    state.counters["target_ratio_cpu" + suffix] =
        (path_rays / path_cpu) / (bounce / sum.bounce_cpu);
    state.counters["efficiency" + suffix] = sum.bare / path_seconds;
    state.counters["efficiency_cpu" + suffix] = sum.bare_cpu / path_cpu;
    state.counters["bare_incoherent_rays_per_s" + suffix] = bounce / sum.bounce;
  }
  state.counters["path_rays_per_s"] = benchmark::Counter(path_rays, benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(PathTracerEfficiency, cornell_box, "cornell-box")
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);
// About a million triangles: the shading cost per ray stays, the traversal cost grows.
BENCHMARK_CAPTURE(CameraRays, blob_1m, "blob-1m")->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(DiffuseBounceRays, blob_1m, "blob-1m")
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(PathTracer, blob_1m, "blob-1m")->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(PathTracerEfficiency, blob_1m, "blob-1m")
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace gibench
