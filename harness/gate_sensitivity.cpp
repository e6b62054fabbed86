#include "harness/gate_sensitivity.h"

#include <cmath>

#include "harness/gate_baseline_comparison.h"
#include "harness/gate_consistency.h"

namespace gibench {

namespace {

constexpr double kSmallest = 1e-4;
constexpr double kStep = 1.2;        // geometric scan: about 47 steps from 1e-4 to 0.5
constexpr double kPrecision = 1e-3;  // relative width the bisection stops at

std::optional<double> smallest_failing(const std::function<bool(double)>& fails, double sign,
                                       double largest) {
  double passing = 0.0;
  for (double delta = kSmallest; delta <= largest * (1.0 + 1e-12); delta *= kStep) {
    if (!fails(1.0 + sign * delta)) {
      passing = delta;
      continue;
    }
    double failing = delta;
    for (int step = 0; step < 64 && failing - passing > kPrecision * failing; ++step) {
      const double middle = 0.5 * (passing + failing);
      (fails(1.0 + sign * middle) ? failing : passing) = middle;
    }
    return failing;
  }
  return std::nullopt;
}

}  // namespace

DetectableScale smallest_failing_scale(const std::function<bool(double scale)>& fails,
                                       double largest) {
  DetectableScale out;
  if (fails(1.0)) {
    out.below = out.above = 0.0;
    return out;
  }
  out.below = smallest_failing(fails, -1.0, largest);
  out.above = smallest_failing(fails, 1.0, largest);
  return out;
}

nlohmann::json detectable_scale_json(const DetectableScale& scale) {
  return {{"below", scale.below ? nlohmann::json(-*scale.below) : nlohmann::json(nullptr)},
          {"above", scale.above ? nlohmann::json(*scale.above) : nlohmann::json(nullptr)}};
}

DetectableScale consistency_detectable_scale(const Film& pooled, const RgbImage& reference,
                                             const RgbImage& reference_variance,
                                             const ConsistencyGateSpec& spec,
                                             ZTestVariance source) {
  return smallest_failing_scale([&](double scale) {
    const Film scaled = scaled_film(pooled, scale);
    return !consistency_gate(pixel_z_test(scaled, reference, reference_variance, spec, source),
                             spec)
                .passed;
  });
}

DetectableScale bias_detectable_scale(const std::vector<RgbImage>& images,
                                      const RgbImage& reference, const SeedStatistic& baseline,
                                      const BiasGateSpec& spec) {
  return smallest_failing_scale([&](double scale) {
    SeedStatistic scaled;
    for (const RgbImage& image : scaled_images(images, scale))
      scaled.values.push_back(mean_relative_bias(image, reference));
    return !bias_gate(scaled, &baseline, "", spec).passed;
  });
}

Film scaled_film(const Film& film, double scale) {
  Film out = film;
  for (int y = 0; y < out.height(); ++y)
    for (int x = 0; x < out.width(); ++x) {
      PixelAccumulator& p = out.pixel(x, y);
      for (int c = 0; c < 3; ++c) {
        p.sum[c] *= scale;
        p.sum_of_squares[c] *= scale * scale;
      }
    }
  return out;
}

std::vector<RgbImage> scaled_images(const std::vector<RgbImage>& images, double scale) {
  std::vector<RgbImage> out = images;
  for (RgbImage& image : out)
    for (dvec3& p : image.pixels) p *= scale;
  return out;
}

}  // namespace gibench
