// Statistical comparisons used by the analytic-scene tests (docs/testing.md, "Statistical tests").
#pragma once

#include <cmath>
#include <functional>

#include "common/film.h"
#include "common/film_z_test.h"
#include "common/statistics.h"

namespace gibench::testing {

// Mean of every sample of one channel over the whole film, with its standard error from the
// pooled sample variance. Valid when all samples share one distribution (furnace scenes).
struct PooledMean {
  double mean = 0.0, standard_error = 0.0;
  uint64_t samples = 0;
  // The standard error is floored at `relative_floor`·|expected|: with many samples of a
  // low-variance estimator the z-test would otherwise resolve float rounding (~1e-7
  // relative), which is not what it tests.
  double z_against(double expected, double relative_floor = 1e-6) const {
    const double floor = relative_floor * std::fabs(expected);
    return (mean - expected) / std::sqrt(standard_error * standard_error + floor * floor);
  }
};

inline PooledMean pooled_mean(const Film& film, int channel) {
  double sum = 0.0, sum_sq = 0.0;
  uint64_t n = 0;
  for (int y = 0; y < film.height(); ++y) {
    for (int x = 0; x < film.width(); ++x) {
      const PixelAccumulator& p = film.pixel(x, y);
      sum += p.sum[channel];
      sum_sq += p.sum_of_squares[channel];
      n += p.samples;
    }
  }
  PooledMean out;
  out.samples = n;
  out.mean = sum / static_cast<double>(n);
  const double variance =
      (sum_sq - sum * sum / static_cast<double>(n)) / static_cast<double>(n - 1);
  out.standard_error = std::sqrt(std::max(variance, 0.0) / static_cast<double>(n));
  return out;
}

// The per-pixel Z-test (common/film_z_test.h) against a closed form: the fraction of the
// pixel × channel tests that pass.
inline double pixel_z_test_pass_fraction(const Film& film,
                                         const std::function<dvec3(int, int)>& expected,
                                         double alpha = 0.01, double variance_floor = 1e-4) {
  return film_z_test(
             film,
             [&](int x, int y, dvec3& value, dvec3& variance) {
               value = expected(x, y);
               variance = dvec3(0.0);
             },
             alpha, variance_floor)
      .pass_fraction();
}

// Two-sided critical |z| for family-wise α over `tests` tests.
inline double critical_z(double alpha, size_t tests) {
  return stats::normal_quantile(1.0 - 0.5 * stats::sidak_alpha(alpha, tests));
}

}  // namespace gibench::testing
