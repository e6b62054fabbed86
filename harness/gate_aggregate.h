// Gates 6 and 7, aggregate bias (docs/check.md): the image mean and the block means of the
// case's K independent seeds against the reference's means of the same regions.
//
// Per-pixel Z-tests have little power against a small bias that covers the whole image: each
// pixel's noise is large next to it. A region mean averages that noise away, so a Student
// t-test of the region mean over the seeds (docs/testing.md, "Region means over independent
// renders"; Nori's render tests do the same) resolves a much smaller bias. For a region R (a set of
// pixel × channel values of count n) and seed k, y_k = (1/n) Σ_R m_k. Then
//   ȳ = (1/K) Σ_k y_k,   s² = Σ_k (y_k − ȳ)² / (K − 1),
//   r = (1/n) Σ_R ref,   v_r = (1/n²) Σ_R var_ref    (the reference's pixels are independent)
//   SE² = s²/K + v_r,    t = max(0, |ȳ − r| − τ|r|) / SE,
// with ν = SE⁴ / ((s²/K)² / (K − 1)) degrees of freedom (Welch–Satterthwaite; the reference's
// own count is taken as infinite), and the two-sided p of Student's t with ν. The region
// passes when p > α' (α' = α for the image, Šidák-corrected over the blocks × 3 channels for
// the blocks). The seeds' scatter is a valid standard error for every algorithm, including
// those whose film variance is not one (sppm's correlated passes, radiosity's camera jitter).
// τ, the relative tolerance, is 0 for unbiased algorithms and the measured finite-pass bias
// of consistent ones (docs/check.md).
//
// Heavy tails: a rare bright path (a caustic that path tracing finds once in thousands of
// samples) that no seed happened to find leaves every seed's region mean low together, and
// their scatter small. Where the reference was rendered by the same estimator with N_ref
// samples per pixel against the seeds' N each, its variance predicts one seed's variance of the
// region mean as (N_ref / N) v_r (pixels independent), and s² is raised to that where it is
// larger (`reference_seed_variance_ratio` = N_ref / N; 0 leaves s² as measured).
#pragma once

#include <string>
#include <vector>

#include "common/metrics.h"
#include "harness/check_gate.h"
#include "harness/check_suite.h"

namespace gibench {

// Pixels [x0, x1) × [y0, y1) and the channels c0 … c1 − 1.
struct ImageRegion {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  int c0 = 0, c1 = 3;
  std::string name;  // "image", "block (1, 2) G"
};

struct RegionMeanTest {
  ImageRegion region;
  std::vector<double> seed_means;                          // y_k
  double mean = 0.0;                                       // ȳ
  double seed_standard_error = 0.0;                        // s / √K
  bool seed_variance_from_reference = false;               // s² raised to (N_ref / N) v_r
  double reference = 0.0, reference_standard_error = 0.0;  // r, √v_r
  double standard_error = 0.0;                             // SE
  double degrees_of_freedom = 0.0;                         // ν (infinite when s = 0)
  double relative_bias = 0.0;                              // (ȳ − r) / |r|
  double t = 0.0, p_value = 1.0;
  bool passed = true;
};

// The t-test of one region. `scale` multiplies every test image (1: as rendered); the
// sensitivity measurement (gate_sensitivity.h) uses it to find the smallest bias that fails.
// Throws std::invalid_argument without seeds or when the sizes differ.
RegionMeanTest region_mean_test(const std::vector<RgbImage>& images, const RgbImage& reference,
                                const RgbImage& reference_variance, const ImageRegion& region,
                                double relative_tolerance, double alpha_per_test,
                                double scale = 1.0, double reference_seed_variance_ratio = 0.0);

// The blocks × channels of gate 7: block (i, j) spans pixels [i·W/bx, (i+1)·W/bx) ×
// [j·H/by, (j+1)·H/by). std::invalid_argument when the image has fewer pixels than blocks.
std::vector<ImageRegion> block_regions(int width, int height, int blocks_x, int blocks_y);

struct AggregateOutcome {
  std::vector<RegionMeanTest> tests;  // every region, in block order
  double alpha_per_test = 0.0;
  size_t failed = 0;
  bool passed() const { return failed == 0; }
};

AggregateOutcome image_mean_outcome(const std::vector<RgbImage>& images, const RgbImage& reference,
                                    const RgbImage& reference_variance,
                                    const ImageMeanGateSpec& spec, double scale = 1.0,
                                    double reference_seed_variance_ratio = 0.0);
AggregateOutcome block_means_outcome(const std::vector<RgbImage>& images, const RgbImage& reference,
                                     const RgbImage& reference_variance,
                                     const BlockMeansGateSpec& spec, double scale = 1.0,
                                     double reference_seed_variance_ratio = 0.0);

GateResult image_mean_gate(const AggregateOutcome& outcome, const ImageMeanGateSpec& spec);
GateResult block_means_gate(const AggregateOutcome& outcome, const BlockMeansGateSpec& spec);

// The case's aggregate gates (none, one or both), each record with the smallest bias it
// detects (gate_sensitivity.h). InputError naming `suite_file` and the case's JSON path when
// the blocks do not fit the image.
std::vector<GateResult> aggregate_gates(const CheckCase& c, const std::string& suite_file,
                                        const std::vector<RgbImage>& images,
                                        const RgbImage& reference,
                                        const RgbImage& reference_variance,
                                        double reference_seed_variance_ratio = 0.0);

}  // namespace gibench
