// Every metric against a hand-computed example (common/metrics.h).
#include <gtest/gtest.h>

#include "common/metrics.h"

namespace gibench {
namespace {

// Reference (1,1,1), (0,0,0); test (2,1,1), (0,0,0.5): differences (1,0,0) and (0,0,0.5).
void two_pixel_pair(RgbImage& test, RgbImage& reference) {
  reference = RgbImage(2, 1);
  test = RgbImage(2, 1);
  reference.at(0, 0) = dvec3(1.0);
  test.at(0, 0) = dvec3(2.0, 1.0, 1.0);
  test.at(1, 0) = dvec3(0.0, 0.0, 0.5);
}

TEST(Metrics, HandComputedTwoPixelExample) {
  RgbImage test, reference;
  two_pixel_pair(test, reference);
  const ImageMetrics m = compute_metrics(test, reference);
  EXPECT_DOUBLE_EQ(m.mse, (1.0 + 0.25) / 6.0);
  EXPECT_DOUBLE_EQ(m.rmse, std::sqrt((1.0 + 0.25) / 6.0));
  // relMSE per pixel (mean over channels), then over pixels:
  // (1/1.01)/3 and (0.25/0.01)/3.
  EXPECT_NEAR(m.rel_mse, 0.5 * ((1.0 / 1.01) / 3.0 + (0.25 / 0.01) / 3.0), 1e-12);
  EXPECT_NEAR(m.mape, (1.0 / 1.01 + 0.5 / 0.01) / 6.0, 1e-12);
  EXPECT_NEAR(m.smape, (2.0 / 3.01 + 1.0 / 0.51) / 6.0, 1e-12);
  EXPECT_DOUBLE_EQ(m.max_abs, 1.0);
  // Two pixels: ⌊0.001·2⌋ = 0 dropped, so trimming changes nothing.
  EXPECT_DOUBLE_EQ(m.rel_mse_trimmed, m.rel_mse);
  const auto map = rel_mse_map(test, reference);
  ASSERT_EQ(map.size(), 2u);
  EXPECT_NEAR(map[1], 25.0 / 3.0, 1e-12);
}

TEST(Metrics, TrimmingDropsTheWorstTenthOfAPercent) {
  // 1000 pixels with error 0.1 everywhere and one firefly of 100: ⌊0.001·1000⌋ = 1 dropped.
  RgbImage reference(1000, 1), test(1000, 1);
  for (int x = 0; x < 1000; ++x) test.at(x, 0) = dvec3(0.1);
  test.at(500, 0) = dvec3(100.0);
  const ImageMetrics m = compute_metrics(test, reference);
  EXPECT_NEAR(m.rel_mse_trimmed, 0.01 / 0.01, 1e-12);  // 0.1² / (0 + ε) = 1
  EXPECT_GT(m.rel_mse, 10.0 * m.rel_mse_trimmed);
}

TEST(Metrics, SsimOfIdenticalAndOfConstantImages) {
  RgbImage a(16, 16), b(16, 16);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) a.at(x, y) = dvec3(0.1 * ((x * 7 + y * 3) % 5));
  EXPECT_NEAR(ssim_luminance(a, a), 1.0, 1e-12);
  // Constant images α and β: variances and covariance vanish, SSIM = (2αβ + C1)/(α² + β² + C1)
  // with D = β = 1, C1 = 1e-4.
  for (auto& p : a.pixels) p = dvec3(0.5);
  for (auto& p : b.pixels) p = dvec3(1.0);
  EXPECT_NEAR(ssim_luminance(a, b), (1.0 + 1e-4) / (1.25 + 1e-4), 1e-12);
}

// Wang et al.'s definition evaluated directly: an 11×11 Gaussian window (σ = 1.5) clipped
// at the border and renormalised, two-pass local statistics.
double brute_force_ssim(const RgbImage& t, const RgbImage& r) {
  auto lum = [](const dvec3& c) { return 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z; };
  double range = 0.0;
  for (const auto& p : r.pixels) range = std::max(range, lum(p));
  const double c1 = std::pow(0.01 * range, 2), c2 = std::pow(0.03 * range, 2);
  double total = 0.0;
  for (int y = 0; y < t.height; ++y)
    for (int x = 0; x < t.width; ++x) {
      double sw2 = 0, ma2 = 0, mb2 = 0;
      for (int dy = -5; dy <= 5; ++dy)
        for (int dx = -5; dx <= 5; ++dx) {
          const int px = x + dx, py = y + dy;
          if (px < 0 || py < 0 || px >= t.width || py >= t.height) continue;
          const double wt = std::exp(-(dx * dx + dy * dy) / 4.5);
          sw2 += wt;
          ma2 += wt * lum(t.at(px, py));
          mb2 += wt * lum(r.at(px, py));
        }
      ma2 /= sw2;
      mb2 /= sw2;
      double va2 = 0, vb2 = 0, cv2 = 0;
      for (int dy = -5; dy <= 5; ++dy)
        for (int dx = -5; dx <= 5; ++dx) {
          const int px = x + dx, py = y + dy;
          if (px < 0 || py < 0 || px >= t.width || py >= t.height) continue;
          const double wt = std::exp(-(dx * dx + dy * dy) / 4.5) / sw2;
          const double a = lum(t.at(px, py)) - ma2, b = lum(r.at(px, py)) - mb2;
          va2 += wt * a * a;
          vb2 += wt * b * b;
          cv2 += wt * a * b;
        }
      total += ((2 * ma2 * mb2 + c1) * (2 * cv2 + c2)) /
               ((ma2 * ma2 + mb2 * mb2 + c1) * (va2 + vb2 + c2));
    }
  return total / (t.width * t.height);
}

TEST(Metrics, SeparableSsimEqualsTheDirectDefinition) {
  RgbImage reference(23, 17), test(23, 17);
  for (int y = 0; y < 17; ++y)
    for (int x = 0; x < 23; ++x) {
      reference.at(x, y) = dvec3(0.2 + 0.1 * ((x * 13 + y * 7) % 9), 0.3, 0.1 * (x % 4));
      test.at(x, y) = reference.at(x, y) * (1.0 + 0.05 * ((x * 5 + y * 11) % 7 - 3));
    }
  EXPECT_NEAR(ssim_luminance(test, reference), brute_force_ssim(test, reference), 1e-9);
}

TEST(Metrics, SsimFallsWithStructuralNoise) {
  RgbImage reference(32, 32), noisy(32, 32);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      reference.at(x, y) = dvec3(0.5 + 0.4 * std::sin(0.3 * x) * std::cos(0.2 * y));
      noisy.at(x, y) = reference.at(x, y) + dvec3(((x * 31 + y * 17) % 7 - 3) * 0.05);
    }
  EXPECT_LT(ssim_luminance(noisy, reference), 0.95);
  EXPECT_GT(ssim_luminance(noisy, reference), 0.0);
}

TEST(Metrics, BiasVarianceSplitOverSeeds) {
  // One pixel, reference 0, seeds giving 1 and 3 in every channel: mean 2, variance
  // ((1−2)² + (3−2)²)/1 = 2, bias² = 2² − 2/2 = 3; MSEs 1 and 9: mean 5 = bias² + variance,
  // standard deviation √32.
  RgbImage reference(1, 1), first(1, 1), second(1, 1);
  first.at(0, 0) = dvec3(1.0);
  second.at(0, 0) = dvec3(3.0);
  const SeedSpread s = seed_spread({first, second}, reference);
  EXPECT_EQ(s.seeds, 2u);
  EXPECT_DOUBLE_EQ(s.mean_mse, 5.0);
  EXPECT_DOUBLE_EQ(s.stddev_mse, std::sqrt(32.0));
  EXPECT_DOUBLE_EQ(s.variance, 2.0);
  EXPECT_DOUBLE_EQ(s.bias_squared, 3.0);
  EXPECT_DOUBLE_EQ(s.bias_squared + s.variance, s.mean_mse);
}

TEST(Metrics, SizeMismatchIsAnError) {
  EXPECT_THROW(compute_metrics(RgbImage(2, 2), RgbImage(2, 3)), std::invalid_argument);
}

TEST(Metrics, MeanImageOfAFilm) {
  Film film(2, 1);
  film.add_sample(1, 0, Color(1.0f, 2.0f, 3.0f));
  film.add_sample(1, 0, Color(3.0f, 2.0f, 1.0f));
  const RgbImage image = mean_image(film);
  EXPECT_EQ(image.at(1, 0), dvec3(2.0));
  EXPECT_EQ(image.at(0, 0), dvec3(0.0));
}

}  // namespace
}  // namespace gibench
