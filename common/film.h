// The image an algorithm renders into. Each pixel keeps, in double precision, the sum and
// the sum of squares of its samples per channel plus the sample count, so every image has a
// per-pixel variance estimate (docs/design.md, "Measuring honestly").
//
// Non-finite samples (NaN or ±Inf) are counted per pixel and kept out of the sums: the count
// makes the run fail; leaving them out keeps the rest of the image inspectable. Nothing is
// clamped.
#pragma once

#include <cstdint>
#include <vector>

#include "common/math.h"

namespace gibench {

struct PixelAccumulator {
  double sum[3] = {0.0, 0.0, 0.0};
  double sum_of_squares[3] = {0.0, 0.0, 0.0};
  uint64_t samples = 0;
  uint64_t nonfinite_samples = 0;
};

class Film {
 public:
  Film(int width, int height);

  int width() const { return width_; }
  int height() const { return height_; }
  size_t pixel_count() const { return pixels_.size(); }

  // Not thread-safe per pixel: algorithms give each pixel to one thread at a time (tiles).
  void add_sample(int x, int y, const Color& value);
  // The pixel's accumulator itself, for algorithms whose pass produces a whole-pixel estimate
  // rather than single samples (SPPM overwrites its sums each pass); same threading rule.
  PixelAccumulator& pixel(int x, int y) { return pixels_[index(x, y)]; }
  const PixelAccumulator& pixel(int x, int y) const { return pixels_[index(x, y)]; }

  // Mean of the pixel's finite samples (zero when it has none).
  dvec3 mean(int x, int y) const;
  // Unbiased sample variance s² of one sample, per channel (zero with fewer than 2 samples).
  dvec3 sample_variance(int x, int y) const;
  // Variance of the pixel mean, s² / n.
  dvec3 variance_of_mean(int x, int y) const;

  uint64_t total_samples() const;
  uint64_t total_nonfinite_samples() const;

  void clear();

 private:
  size_t index(int x, int y) const {
    return static_cast<size_t>(y) * static_cast<size_t>(width_) + static_cast<size_t>(x);
  }
  int width_, height_;
  std::vector<PixelAccumulator> pixels_;
};

}  // namespace gibench
