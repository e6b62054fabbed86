// Photon-mapping benchmarks on cornell-box (results and how to reproduce them:
// docs/performance.md):
//
//   PhotonTracing   photons emitted and traced per second into a global map (200,000
//                   photons, every hardware thread); counters: stored photons per emitted
//   PhotonTreeBuild nanoflann kd-tree build over those stored photons (single-threaded, as
//                   the library builds); counter: bytes per stored photon, tree included
//   PhotonKnn       k = 50 nearest-neighbour radiance estimates per second at the first
//                   diffuse hits of 256×256 camera rays (every hardware thread)
//   SppmPass        one SPPM pass at 128×128 with 100,000 photons (visible points, photon
//                   pass, tree build, gather)
#include <benchmark/benchmark.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <memory>
#include <vector>

#include "algorithms/photon/photon_emission.h"
#include "algorithms/photon/photon_map.h"
#include "algorithms/photon/photon_tracer.h"
#include "algorithms/photon/sppm.h"
#include "common/camera.h"
#include "common/rng.h"
#include "common/scene_loader.h"
#include "common/tile_renderer.h"

namespace gibench {
namespace {

using Clock = std::chrono::steady_clock;
constexpr uint64_t kPhotons = 200000;

struct PhotonBench {
  Scene scene;
  std::unique_ptr<SceneView> view;
  std::unique_ptr<PhotonSource> source;
  std::vector<Photon> photons;   // one traced global map, for the tree and query cases
  std::vector<SurfaceHit> hits;  // first diffuse hits of camera rays
};

PhotonBench& cornell_box() {
  static std::unique_ptr<PhotonBench> bench = [] {
    auto b = std::make_unique<PhotonBench>();
    b->scene = load_scene(std::string(GIBENCH_SCENES_DIR) + "/cornell-box.json");
    b->scene.camera.width = 256;
    b->scene.camera.height = 256;
    b->view = std::make_unique<SceneView>(b->scene);
    b->source = std::make_unique<PhotonSource>(*b->view, kPhotons);
    b->photons = trace_photons(*b->view, *b->source, {PhotonStorage::Global, 64, 1, 0, 1}).photons;
    const Camera camera(b->scene.camera);
    for (int y = 0; y < 256; ++y) {
      for (int x = 0; x < 256; ++x) {
        SurfaceHit hit;
        const Ray ray =
            camera.generate_ray(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f);
        if (b->view->intersect(ray, hit, true)) b->hits.push_back(hit);
      }
    }
    return b;
  }();
  return *bench;
}

void PhotonTracing(benchmark::State& state) {
  PhotonBench& b = cornell_box();
  uint64_t stored = 0, pass = 0;
  for (auto _ : state) {
    const TracedPhotons traced =
        trace_photons(*b.view, *b.source, {PhotonStorage::Global, 64, 1, pass++, 1});
    stored += traced.photons.size();
    benchmark::DoNotOptimize(traced.photons.data());
  }
  const double emitted = static_cast<double>(state.iterations() * b.source->photon_count());
  state.SetItemsProcessed(static_cast<int64_t>(emitted));
  state.counters["photons_per_s"] = benchmark::Counter(emitted, benchmark::Counter::kIsRate);
  state.counters["stored_per_emitted"] = static_cast<double>(stored) / emitted;
}
BENCHMARK(PhotonTracing)->Unit(benchmark::kMillisecond)->UseRealTime();

void PhotonTreeBuild(benchmark::State& state) {
  PhotonBench& b = cornell_box();
  double bytes_per_photon = 0.0;
  for (auto _ : state) {
    std::vector<Photon> copy = b.photons;
    const auto start = Clock::now();
    const PhotonMap map(std::move(copy));
    state.SetIterationTime(std::chrono::duration<double>(Clock::now() - start).count());
    bytes_per_photon = static_cast<double>(map.bytes()) / static_cast<double>(map.size());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * b.photons.size()));
  state.counters["photons"] = static_cast<double>(b.photons.size());
  state.counters["bytes_per_photon"] = bytes_per_photon;
  state.counters["photon_record_bytes"] = static_cast<double>(sizeof(Photon));
}
BENCHMARK(PhotonTreeBuild)->Unit(benchmark::kMillisecond)->UseManualTime();

void PhotonKnn(benchmark::State& state) {
  PhotonBench& b = cornell_box();
  const PhotonMap map(b.photons);
  const EstimateSettings settings{50, 0.05f * b.view->bounds_radius(), PhotonFilter::Cone,
                                  kAllPhotonPaths};
  for (auto _ : state) {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, b.hits.size(), 1024),
                      [&](const tbb::blocked_range<size_t>& range) {
                        FlushDenormalsGuard guard;
                        NearestScratch scratch;
                        Color sum(0.0f);
                        for (size_t i = range.begin(); i != range.end(); ++i) {
                          const SurfaceHit& hit = b.hits[i];
                          sum += map.radiance_estimate(hit, hit.shading_normal, settings, scratch);
                        }
                        benchmark::DoNotOptimize(sum);
                      });
  }
  const double queries = static_cast<double>(state.iterations() * b.hits.size());
  state.SetItemsProcessed(static_cast<int64_t>(queries));
  state.counters["queries_per_s"] = benchmark::Counter(queries, benchmark::Counter::kIsRate);
}
BENCHMARK(PhotonKnn)->Unit(benchmark::kMillisecond)->UseRealTime();

void SppmPass(benchmark::State& state) {
  PhotonBench& b = cornell_box();
  Scene scene = b.scene;
  scene.camera.width = 128;
  scene.camera.height = 128;
  const SceneView view(scene);
  StochasticProgressivePhotonMapper sppm;
  const auto info = StochasticProgressivePhotonMapper::info();
  sppm.prepare(view, Settings::resolve(info.settings, {{"photons_per_pass", "100000"}}, "sppm"), 1);
  Film film(128, 128);
  for (auto _ : state) sppm.advance(film, 1);
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}
BENCHMARK(SppmPass)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace gibench
