#include "common/film_z_test.h"

#include <algorithm>
#include <cmath>

#include "common/statistics.h"

namespace gibench {

FilmZTest film_z_test(const Film& film, const PixelExpectation& expectation, double alpha,
                      double variance_floor) {
  FilmZTest out;
  out.tests = film.pixel_count() * 3;
  const double alpha_per_test = stats::sidak_alpha(alpha, out.tests);
  dvec3 expected(0.0), expected_variance(0.0);
  for (int y = 0; y < film.height(); ++y) {
    for (int x = 0; x < film.width(); ++x) {
      const dvec3 mean = film.mean(x, y);
      const dvec3 variance = film.sample_variance(x, y);
      const double n = static_cast<double>(std::max<uint64_t>(film.pixel(x, y).samples, 1));
      expectation(x, y, expected, expected_variance);
      for (int c = 0; c < 3; ++c) {
        const double se = std::sqrt(std::max(variance[c], variance_floor) / n +
                                    std::max(expected_variance[c], 0.0));
        const double z = std::fabs(mean[c] - expected[c]) / se;
        out.worst_z = std::max(out.worst_z, z);
        if (stats::normal_two_sided_p(z) > alpha_per_test) ++out.passed;
      }
    }
  }
  return out;
}

}  // namespace gibench
