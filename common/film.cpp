#include "common/film.h"

#include <stdexcept>

namespace gibench {

Film::Film(int width, int height) : width_(width), height_(height) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("Film: empty resolution");
  pixels_.resize(static_cast<size_t>(width) * static_cast<size_t>(height));
}

void Film::add_sample(int x, int y, const Color& value) {
  PixelAccumulator& p = pixels_[index(x, y)];
  if (!is_finite(value)) {
    ++p.nonfinite_samples;
    return;
  }
  for (int c = 0; c < 3; ++c) {
    const double v = value[c];
    p.sum[c] += v;
    p.sum_of_squares[c] += v * v;
  }
  ++p.samples;
}

dvec3 Film::mean(int x, int y) const {
  const PixelAccumulator& p = pixels_[index(x, y)];
  if (p.samples == 0) return dvec3(0.0);
  const double n = static_cast<double>(p.samples);
  return dvec3(p.sum[0] / n, p.sum[1] / n, p.sum[2] / n);
}

dvec3 Film::sample_variance(int x, int y) const {
  const PixelAccumulator& p = pixels_[index(x, y)];
  if (p.samples < 2) return dvec3(0.0);
  const double n = static_cast<double>(p.samples);
  dvec3 out;
  for (int c = 0; c < 3; ++c) {
    // s² = (Σx² − (Σx)²/n) / (n − 1); clamped at 0 only against rounding below zero.
    const double v = (p.sum_of_squares[c] - p.sum[c] * p.sum[c] / n) / (n - 1.0);
    out[c] = v > 0.0 ? v : 0.0;
  }
  return out;
}

dvec3 Film::variance_of_mean(int x, int y) const {
  const PixelAccumulator& p = pixels_[index(x, y)];
  if (p.samples < 2) return dvec3(0.0);
  return sample_variance(x, y) / static_cast<double>(p.samples);
}

uint64_t Film::total_samples() const {
  uint64_t total = 0;
  for (const auto& p : pixels_) total += p.samples;
  return total;
}

uint64_t Film::total_nonfinite_samples() const {
  uint64_t total = 0;
  for (const auto& p : pixels_) total += p.nonfinite_samples;
  return total;
}

void Film::clear() {
  std::fill(pixels_.begin(), pixels_.end(), PixelAccumulator{});
}

}  // namespace gibench
