// What the tests of `gibench check` build their cases from (test_check.cpp,
// test_check_aggregate.cpp): constant images, several seeds of them, films with a known
// sample mean and variance, and the message a suite is rejected with.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/film.h"
#include "common/input_error.h"
#include "common/metrics.h"
#include "harness/check_suite.h"

namespace gibench::testing {

// Every pixel and channel `value`.
inline RgbImage constant_image(int w, int h, double value) {
  RgbImage image(w, h);
  for (dvec3& p : image.pixels) p = dvec3(value);
  return image;
}

// One constant image per seed, of the values given.
inline std::vector<RgbImage> constant_seeds(int w, int h, const std::vector<double>& values) {
  std::vector<RgbImage> out;
  for (double v : values) out.push_back(constant_image(w, h, v));
  return out;
}

// A film whose every pixel holds n samples alternating mean ± spread, i.e. sample mean
// `mean` and unbiased sample variance spread²·n/(n − 1); with spread 0, n noiseless samples
// of `mean`.
inline Film film_with(int w, int h, double mean, double spread, uint64_t n) {
  Film film(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (uint64_t s = 0; s < n; ++s) {
        const float v = static_cast<float>(mean + (s % 2 == 0 ? spread : -spread));
        film.add_sample(x, y, Color(v));
      }
  return film;
}

// The InputError parse_check_suite throws for `suite` (scenes relative to scenes/), or
// "(no error)".
inline std::string parse_error(const nlohmann::json& suite) {
  try {
    parse_check_suite(suite, "suite.json", GIBENCH_SCENES_DIR);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace gibench::testing
