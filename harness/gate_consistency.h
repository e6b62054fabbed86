// Gate 1, consistency: the per-pixel Z-test of docs/testing.md ("Per-pixel Z-test", after
// Mitsuba 3's render tests), with the reference's own variance included.
//
// For every pixel and channel, with the test image's mean m over n samples and per-sample
// variance s² (floored at `variance_floor`, so flat black regions do not divide by zero),
// and the reference's mean r with variance of its mean v_r:
//   z = |m − r| / sqrt(max(s², floor)/n + v_r),   p = 2(1 − Φ(z)).
// The Šidák-corrected per-test level is α' = 1 − (1 − α)^(1/count) with count = pixels × 3,
// and the gate passes when at least `pass_fraction` of the tests have p > α'.
//
// Where s² comes from (docs/check.md, "Gate 1"):
// - FilmSamples: each pass is one independent sample per pixel, so the film's s²/n is the
//   variance of the mean, and z is read against the normal distribution.
// - SeedMeans: the passes of one run are correlated (one photon map or radiosity solution
//   serves them all), so only the seeds are independent. The film then holds one value per
//   seed, its mean (seed_mean_film), and the statistic is Student's t with the
//   Welch–Satterthwaite degrees of freedom ν = (s²/K + v_r)² / ((s²/K)² / (K − 1)).
#pragma once

#include "common/film.h"
#include "common/metrics.h"
#include "harness/check_gate.h"
#include "harness/check_suite.h"

namespace gibench {

struct ZTestMaps {
  RgbImage image, reference, variance, error, p_value;  // variance: the denominator squared
};

struct ZTestPixel {
  int x = 0, y = 0, channel = 0;
  double value = 0.0, reference = 0.0, standard_error = 0.0, p_value = 1.0;
};

enum class ZTestVariance { FilmSamples, SeedMeans };

const char* z_test_variance_name(ZTestVariance source);  // "film samples", "seed means"

struct ZTestOutcome {
  ZTestVariance variance_source = ZTestVariance::FilmSamples;
  size_t tests = 0, passed = 0;
  std::vector<ZTestPixel> worst;  // the (up to) five smallest p-values, smallest first
  double alpha_per_test = 0.0;
  double pass_fraction = 0.0;
  ZTestMaps maps;
};

// Throws std::invalid_argument when the sizes differ.
ZTestOutcome pixel_z_test(const Film& test, const RgbImage& reference_mean,
                          const RgbImage& reference_variance_of_mean,
                          const ConsistencyGateSpec& spec,
                          ZTestVariance source = ZTestVariance::FilmSamples);

GateResult consistency_gate(const ZTestOutcome& outcome, const ConsistencyGateSpec& spec);

// The films of independent runs as one: sums, sums of squares and counts added per pixel.
Film pool_films(const std::vector<Film>& films);

// One "sample" per film: each pixel's sum and sum of squares are those of the K films' means,
// so its sample variance is the spread over the independent runs (ZTestVariance::SeedMeans).
Film seed_mean_film(const std::vector<Film>& films);

// `pooled` with each pixel's per-sample variance raised to the reference's, n_ref · v_ref,
// where that is larger. Only for a reference rendered by the same estimator: it saw hundreds
// of times more samples, so its s² is the better estimate of the same spread. A rare bright
// path (a caustic that path tracing finds once in thousands of samples) missed by a short
// run leaves that run's own s² far too small, and the Z-test then fails pixels that agree
// (docs/references.md, "Heavy tails", measured on cornell-spheres).
Film with_reference_sample_variance(const Film& pooled, const RgbImage& reference_variance_of_mean,
                                    uint64_t reference_samples);

}  // namespace gibench
