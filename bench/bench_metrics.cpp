// The harness's own per-pixel work (docs/performance.md, "BVH build, metrics, film"): image metrics
// against a reference, per megapixel, and film accumulation, per sample. Both run on one thread, as
// the harness and each render tile do.
//
//   ImageMetrics/<side>  compute_metrics (MSE, relMSE, MAPE, SMAPE, max, trimmed relMSE and
//                        SSIM) on a side × side pair of noisy images
//   FilmAccumulation     Film::add_sample into a 1024×1024 film, pixels in scanline order
#include <benchmark/benchmark.h>

#include "common/film.h"
#include "common/metrics.h"
#include "common/rng.h"

namespace gibench {
namespace {

// A smooth gradient and a noisy copy of it: metric cost does not depend on the values, but
// realistic values keep the relMSE denominators and SSIM statistics away from special cases.
std::pair<RgbImage, RgbImage> image_pair(int side) {
  RgbImage reference, test;
  reference.width = test.width = side;
  reference.height = test.height = side;
  Sampler sampler(7, 0, 0);
  for (int y = 0; y < side; ++y) {
    for (int x = 0; x < side; ++x) {
      const dvec3 value(0.2 + 0.6 * x / side, 0.3 + 0.5 * y / side, 0.5);
      reference.pixels.push_back(value);
      test.pixels.push_back(value * (0.9 + 0.2 * static_cast<double>(sampler.next_1d())));
    }
  }
  return {reference, test};
}

void ImageMetrics(benchmark::State& state) {
  const int side = static_cast<int>(state.range(0));
  const auto [reference, test] = image_pair(side);
  for (auto _ : state) benchmark::DoNotOptimize(compute_metrics(test, reference));
  const double megapixels = static_cast<double>(side) * side * 1e-6;
  state.counters["megapixels_per_s"] = benchmark::Counter(
      megapixels * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(ImageMetrics)->Arg(256)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime();

void FilmAccumulation(benchmark::State& state) {
  constexpr int kSide = 1024;
  Film film(kSide, kSide);
  Sampler sampler(3, 0, 0);
  const Color value(sampler.next_1d(), sampler.next_1d(), sampler.next_1d());
  for (auto _ : state) {
    for (int y = 0; y < kSide; ++y)
      for (int x = 0; x < kSide; ++x) film.add_sample(x, y, value);
    benchmark::ClobberMemory();
  }
  state.counters["samples_per_s"] = benchmark::Counter(
      static_cast<double>(kSide) * kSide * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
}
BENCHMARK(FilmAccumulation)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace gibench
