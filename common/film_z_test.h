// The per-pixel Z-test of a film against an expectation (docs/testing.md, "Per-pixel
// Z-test"; Mitsuba 3's render tests): per pixel and channel
//   z = (mean − expected) / sqrt(max(s², floor)/n + var(expected)),
// with the film's sample variance s² over its n samples and the variance of the expected
// value (zero for a closed form, another film's variance of the mean for a comparison),
// two-sided p from the normal distribution, Šidák-corrected α over every pixel × channel.
//
// The check gate's consistency test (harness/gate_consistency.h) is the same idea with a
// Welch t for few samples and per-pixel maps for the report; stress cases and tests use this.
#pragma once

#include <functional>

#include "common/film.h"

namespace gibench {

struct FilmZTest {
  size_t tests = 0;
  size_t passed = 0;
  double worst_z = 0.0;  // largest |z|
  double pass_fraction() const {
    return tests ? static_cast<double>(passed) / static_cast<double>(tests) : 1.0;
  }
};

// The expected value of pixel (x, y) and its variance (of the mean), per channel.
using PixelExpectation = std::function<void(int x, int y, dvec3& expected, dvec3& variance)>;

FilmZTest film_z_test(const Film& film, const PixelExpectation& expectation, double alpha,
                      double variance_floor);

}  // namespace gibench
