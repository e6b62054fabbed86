// Image error metrics against a reference. They live in the harness, never in an algorithm
// (docs/design.md, "Layers and data flow"). Images are linear RGB in double precision.
//
// Every metric averages over pixels and the three channels unless it says otherwise:
//   MSE          mean (t − r)²
//   RMSE         √MSE
//   relMSE       mean (t − r)² / (r² + ε),  ε = 1e-2 (Rousselle et al. 2011's relative MSE;
//                ε keeps dark pixels from dominating)
//   MAPE         mean |t − r| / (|r| + ε),  ε = 1e-2
//   SMAPE        mean 2|t − r| / (|t| + |r| + ε),  ε = 1e-2 (bounded by 2)
//   max_abs      max |t − r| over pixels and channels
//   relMSE_trimmed  relMSE after dropping the 0.1% of pixels with the largest per-pixel
//                relMSE (fireflies; the count dropped is ⌊0.001·pixels⌋)
//   SSIM         structural similarity on luminance (Wang, Bovik, Sheikh & Simoncelli,
//                "Image Quality Assessment: From Error Visibility to Structural Similarity",
//                IEEE TIP 13(4), 2004): 11×11 Gaussian window σ = 1.5, C1 = (0.01 D)²,
//                C2 = (0.03 D)², with the dynamic range D the reference's largest luminance
//                (HDR images have no fixed white); windows are clipped at the border.
#pragma once

#include <string>
#include <vector>

#include "common/film.h"
#include "common/math.h"

namespace gibench {

struct RgbImage {
  int width = 0, height = 0;
  std::vector<dvec3> pixels;  // row-major, width * height

  RgbImage() = default;
  RgbImage(int w, int h) : width(w), height(h), pixels(static_cast<size_t>(w) * h, dvec3(0.0)) {}
  dvec3& at(int x, int y) { return pixels[static_cast<size_t>(y) * width + x]; }
  const dvec3& at(int x, int y) const { return pixels[static_cast<size_t>(y) * width + x]; }
};

// The film's per-pixel means as an image.
RgbImage mean_image(const Film& film);

inline constexpr double kRelativeErrorEpsilon = 1e-2;
inline constexpr double kTrimmedFraction = 1e-3;

struct ImageMetrics {
  double mse = 0.0, rmse = 0.0, rel_mse = 0.0, mape = 0.0, smape = 0.0, max_abs = 0.0;
  double rel_mse_trimmed = 0.0, ssim = 0.0;
};

// Throws std::invalid_argument when the sizes differ.
ImageMetrics compute_metrics(const RgbImage& test, const RgbImage& reference);

// Per-pixel relMSE (mean over channels), for false-colour error maps.
std::vector<double> rel_mse_map(const RgbImage& test, const RgbImage& reference);

// SSIM of the luminance images alone (exposed for tests).
double ssim_luminance(const RgbImage& test, const RgbImage& reference);

// Error over several seeds of the same configuration: the mean MSE over the seeds splits
// into squared bias and variance, E[(m − r)²] = (E[m] − r)² + Var[m], estimated per pixel and
// channel from the K images m_k: variance = Σ(m_k − m̄)²/(K − 1) and bias² = (m̄ − r)² −
// variance/K (the unbiased estimate of the squared bias; it can be slightly negative when the
// bias is below the noise, and is reported as it is, not clamped). Both are averaged over
// pixels and channels.
struct SeedSpread {
  size_t seeds = 0;
  double mean_mse = 0.0, stddev_mse = 0.0;
  double bias_squared = 0.0, variance = 0.0;
};
SeedSpread seed_spread(const std::vector<RgbImage>& images, const RgbImage& reference);

}  // namespace gibench
