#include "common/metrics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gibench {

namespace {

void require_same_size(const RgbImage& a, const RgbImage& b) {
  if (a.width != b.width || a.height != b.height || a.pixels.size() != b.pixels.size())
    throw std::invalid_argument("metrics: image is " + std::to_string(a.width) + "x" +
                                std::to_string(a.height) + ", reference is " +
                                std::to_string(b.width) + "x" + std::to_string(b.height));
}

double pixel_rel_mse(const dvec3& t, const dvec3& r) {
  double sum = 0.0;
  for (int c = 0; c < 3; ++c) {
    const double d = t[c] - r[c];
    sum += d * d / (r[c] * r[c] + kRelativeErrorEpsilon);
  }
  return sum / 3.0;
}

double luminance(const dvec3& c) {
  return 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z;
}

}  // namespace

RgbImage mean_image(const Film& film) {
  RgbImage image(film.width(), film.height());
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) image.at(x, y) = film.mean(x, y);
  return image;
}

std::vector<double> rel_mse_map(const RgbImage& test, const RgbImage& reference) {
  require_same_size(test, reference);
  std::vector<double> map(test.pixels.size());
  for (size_t i = 0; i < map.size(); ++i)
    map[i] = pixel_rel_mse(test.pixels[i], reference.pixels[i]);
  return map;
}

double ssim_luminance(const RgbImage& test, const RgbImage& reference) {
  require_same_size(test, reference);
  const int w = test.width, h = test.height;
  std::vector<double> a(test.pixels.size()), b(test.pixels.size());
  double dynamic_range = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    a[i] = luminance(test.pixels[i]);
    b[i] = luminance(reference.pixels[i]);
    dynamic_range = std::max(dynamic_range, b[i]);
  }
  if (!(dynamic_range > 0.0)) dynamic_range = 1.0;  // black reference: any positive range
  const double c1 = (0.01 * dynamic_range) * (0.01 * dynamic_range);
  const double c2 = (0.03 * dynamic_range) * (0.03 * dynamic_range);

  // The Gaussian window is separable, and so is its clipping at the border (the clipped
  // window is the product of clipped 1D windows), so every windowed mean is two 1D passes:
  // 22 instead of 121 weights per pixel. Variances and covariance follow from the windowed
  // second moments, E[ab] − E[a]E[b].
  constexpr int kRadius = 5;  // 11×11 window
  constexpr double kSigma = 1.5;
  double weights[2 * kRadius + 1];
  for (int d = -kRadius; d <= kRadius; ++d)
    weights[d + kRadius] = std::exp(-(d * d) / (2.0 * kSigma * kSigma));
  const size_t n = a.size();
  // Five fields to filter: a, b, a², b², ab.
  std::vector<double> fields[5];
  for (auto& f : fields) f.resize(n);
  for (size_t i = 0; i < n; ++i) {
    fields[0][i] = a[i];
    fields[1][i] = b[i];
    fields[2][i] = a[i] * a[i];
    fields[3][i] = b[i] * b[i];
    fields[4][i] = a[i] * b[i];
  }
  std::vector<double> row(n);
  for (auto& f : fields) {
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        double sum = 0.0, sum_w = 0.0;
        for (int d = std::max(-kRadius, -x); d <= std::min(kRadius, w - 1 - x); ++d) {
          sum += weights[d + kRadius] * f[static_cast<size_t>(y) * w + x + d];
          sum_w += weights[d + kRadius];
        }
        row[static_cast<size_t>(y) * w + x] = sum / sum_w;
      }
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        double sum = 0.0, sum_w = 0.0;
        for (int d = std::max(-kRadius, -y); d <= std::min(kRadius, h - 1 - y); ++d) {
          sum += weights[d + kRadius] * row[static_cast<size_t>(y + d) * w + x];
          sum_w += weights[d + kRadius];
        }
        f[static_cast<size_t>(y) * w + x] = sum / sum_w;
      }
  }
  double total = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const double mean_a = fields[0][i], mean_b = fields[1][i];
    const double var_a = fields[2][i] - mean_a * mean_a;
    const double var_b = fields[3][i] - mean_b * mean_b;
    const double cov = fields[4][i] - mean_a * mean_b;
    // Wang et al. eq. 13.
    total += ((2.0 * mean_a * mean_b + c1) * (2.0 * cov + c2)) /
             ((mean_a * mean_a + mean_b * mean_b + c1) * (var_a + var_b + c2));
  }
  return total / static_cast<double>(w * h);
}

ImageMetrics compute_metrics(const RgbImage& test, const RgbImage& reference) {
  require_same_size(test, reference);
  ImageMetrics m;
  const size_t n = test.pixels.size();
  if (n == 0) return m;
  std::vector<double> per_pixel_rel(n);
  for (size_t i = 0; i < n; ++i) {
    const dvec3& t = test.pixels[i];
    const dvec3& r = reference.pixels[i];
    for (int c = 0; c < 3; ++c) {
      const double d = t[c] - r[c];
      m.mse += d * d;
      m.mape += std::fabs(d) / (std::fabs(r[c]) + kRelativeErrorEpsilon);
      m.smape += 2.0 * std::fabs(d) / (std::fabs(t[c]) + std::fabs(r[c]) + kRelativeErrorEpsilon);
      m.max_abs = std::max(m.max_abs, std::fabs(d));
    }
    per_pixel_rel[i] = pixel_rel_mse(t, r);
    m.rel_mse += per_pixel_rel[i];
  }
  const double values = 3.0 * static_cast<double>(n);
  m.mse /= values;
  m.rmse = std::sqrt(m.mse);
  m.mape /= values;
  m.smape /= values;
  m.rel_mse /= static_cast<double>(n);

  const size_t dropped = static_cast<size_t>(std::floor(kTrimmedFraction * static_cast<double>(n)));
  std::sort(per_pixel_rel.begin(), per_pixel_rel.end());
  double kept = 0.0;
  for (size_t i = 0; i + dropped < n; ++i) kept += per_pixel_rel[i];
  m.rel_mse_trimmed = kept / static_cast<double>(n - dropped);
  m.ssim = ssim_luminance(test, reference);
  return m;
}

SeedSpread seed_spread(const std::vector<RgbImage>& images, const RgbImage& reference) {
  SeedSpread out;
  out.seeds = images.size();
  if (images.empty()) return out;
  for (const RgbImage& image : images) require_same_size(image, reference);
  const double k = static_cast<double>(images.size());

  std::vector<double> mses;
  for (const RgbImage& image : images) mses.push_back(compute_metrics(image, reference).mse);
  for (double v : mses) out.mean_mse += v / k;
  if (images.size() > 1) {
    double sum_sq = 0.0;
    for (double v : mses) sum_sq += (v - out.mean_mse) * (v - out.mean_mse);
    out.stddev_mse = std::sqrt(sum_sq / (k - 1.0));
  }

  if (images.size() < 2) {
    out.bias_squared = out.mean_mse;  // one seed: nothing to separate
    return out;
  }
  const size_t n = reference.pixels.size();
  double bias_sum = 0.0, variance_sum = 0.0;
  for (size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) {
      double mean = 0.0;
      for (const RgbImage& image : images) mean += image.pixels[i][c] / k;
      double spread = 0.0;
      for (const RgbImage& image : images) {
        const double d = image.pixels[i][c] - mean;
        spread += d * d;
      }
      const double variance = spread / (k - 1.0);
      const double offset = mean - reference.pixels[i][c];
      bias_sum += offset * offset - variance / k;
      variance_sum += variance;
    }
  }
  out.bias_squared = bias_sum / (3.0 * static_cast<double>(n));
  out.variance = variance_sum / (3.0 * static_cast<double>(n));
  return out;
}

}  // namespace gibench
