// Gate 1, consistency: the per-pixel Z-test of docs/testing.md ("Per-pixel Z-test", after
// Mitsuba 3's render tests), with the reference's own variance included.
//
// For every pixel and channel, with the test image's mean m over n samples and per-sample
// variance s² (floored at `variance_floor`, so flat black regions do not divide by zero),
// and the reference's mean r with variance of its mean v_r:
//   z = |m − r| / sqrt(max(s², floor)/n + v_r),   p = 2(1 − Φ(z)).
// The Šidák-corrected per-test level is α' = 1 − (1 − α)^(1/count) with count = pixels × 3,
// and the gate passes when at least `pass_fraction` of the tests have p > α'.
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

struct ZTestOutcome {
  size_t tests = 0, passed = 0;
  std::vector<ZTestPixel> worst;  // the (up to) five smallest p-values, smallest first
  double alpha_per_test = 0.0;
  double pass_fraction = 0.0;
  ZTestMaps maps;
};

// Throws std::invalid_argument when the sizes differ.
ZTestOutcome pixel_z_test(const Film& test, const RgbImage& reference_mean,
                          const RgbImage& reference_variance_of_mean,
                          const ConsistencyGateSpec& spec);

GateResult consistency_gate(const ZTestOutcome& outcome, const ConsistencyGateSpec& spec);

// The films of independent runs as one: sums, sums of squares and counts added per pixel.
Film pool_films(const std::vector<Film>& films);

}  // namespace gibench
