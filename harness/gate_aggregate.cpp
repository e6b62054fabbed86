#include "harness/gate_aggregate.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/input_error.h"
#include "common/statistics.h"
#include "harness/gate_sensitivity.h"

namespace gibench {

namespace {

constexpr size_t kWorstRegions = 5;
constexpr const char* kChannelNames[] = {"R", "G", "B"};

// Sum over the region of one image.
double region_sum(const RgbImage& image, const ImageRegion& r) {
  double sum = 0.0;
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x)
      for (int c = r.c0; c < r.c1; ++c) sum += image.at(x, y)[c];
  return sum;
}

double region_count(const ImageRegion& r) {
  return static_cast<double>(r.x1 - r.x0) * static_cast<double>(r.y1 - r.y0) *
         static_cast<double>(r.c1 - r.c0);
}

// Two-sided p of Student's t; the normal limit where ν is infinite or too large for the
// incomplete beta function to tell apart from it.
double two_sided_p(double t, double degrees_of_freedom) {
  if (!(degrees_of_freedom < 1e7)) return stats::normal_two_sided_p(t);
  return stats::student_t_two_sided_p(t, degrees_of_freedom);
}

nlohmann::json test_json(const RegionMeanTest& t) {
  return {{"region", t.region.name},
          {"seed_means", t.seed_means},
          {"mean", t.mean},
          {"seed_standard_error", t.seed_standard_error},
          {"seed_variance_from_reference", t.seed_variance_from_reference},
          {"reference", t.reference},
          {"reference_standard_error", t.reference_standard_error},
          {"standard_error", t.standard_error},
          {"degrees_of_freedom", std::isfinite(t.degrees_of_freedom)
                                     ? nlohmann::json(t.degrees_of_freedom)
                                     : nlohmann::json("inf")},
          {"relative_bias", t.relative_bias},
          {"t", std::isfinite(t.t) ? nlohmann::json(t.t) : nlohmann::json("inf")},
          {"p_value", t.p_value},
          {"passed", t.passed}};
}

std::string describe_tolerance(double relative_tolerance) {
  return relative_tolerance > 0.0 ? fmt::format(" beyond +-{:g}%", 100.0 * relative_tolerance)
                                  : std::string();
}

}  // namespace

RegionMeanTest region_mean_test(const std::vector<RgbImage>& images, const RgbImage& reference,
                                const RgbImage& reference_variance, const ImageRegion& region,
                                double relative_tolerance, double alpha_per_test, double scale,
                                double reference_seed_variance_ratio) {
  if (images.empty()) throw std::invalid_argument("region mean test: no seeds");
  for (const RgbImage& image : images)
    if (image.width != reference.width || image.height != reference.height ||
        reference_variance.width != reference.width ||
        reference_variance.height != reference.height)
      throw std::invalid_argument(
          fmt::format("region mean test: image is {}x{}, reference is {}x{}", image.width,
                      image.height, reference.width, reference.height));
  RegionMeanTest out;
  out.region = region;
  const double n = region_count(region);
  const double k = static_cast<double>(images.size());
  for (const RgbImage& image : images)
    out.seed_means.push_back(scale * region_sum(image, region) / n);
  for (double y : out.seed_means) out.mean += y / k;
  double squares = 0.0;
  for (double y : out.seed_means) squares += (y - out.mean) * (y - out.mean);
  out.reference = region_sum(reference, region) / n;
  double reference_variance_sum = 0.0;
  for (int y = region.y0; y < region.y1; ++y)
    for (int x = region.x0; x < region.x1; ++x)
      for (int c = region.c0; c < region.c1; ++c)
        reference_variance_sum += std::max(reference_variance.at(x, y)[c], 0.0);
  const double reference_variance_of_mean = reference_variance_sum / (n * n);
  out.reference_standard_error = std::sqrt(reference_variance_of_mean);
  double seed_variance = images.size() > 1 ? squares / (k - 1.0) : 0.0;
  const double predicted =
      reference_seed_variance_ratio * scale * scale * reference_variance_of_mean;
  if (predicted > seed_variance) {
    seed_variance = predicted;
    out.seed_variance_from_reference = true;
  }
  const double seed_variance_of_mean = images.size() > 1 ? seed_variance / k : 0.0;
  out.seed_standard_error = std::sqrt(seed_variance_of_mean);
  const double variance = seed_variance_of_mean + reference_variance_of_mean;
  out.standard_error = std::sqrt(variance);
  // Welch–Satterthwaite with the reference's degrees of freedom infinite.
  out.degrees_of_freedom =
      seed_variance_of_mean > 0.0 && images.size() > 1
          ? variance * variance / (seed_variance_of_mean * seed_variance_of_mean / (k - 1.0))
          : std::numeric_limits<double>::infinity();
  const double difference = out.mean - out.reference;
  out.relative_bias = out.reference != 0.0 ? difference / std::fabs(out.reference) : 0.0;
  const double excess =
      std::max(0.0, std::fabs(difference) - relative_tolerance * std::fabs(out.reference));
  if (out.standard_error > 0.0) {
    out.t = excess / out.standard_error;
    out.p_value = two_sided_p(out.t, out.degrees_of_freedom);
  } else {
    // A noiseless estimator against an exact reference: only the tolerance decides.
    out.t = excess > 0.0 ? std::numeric_limits<double>::infinity() : 0.0;
    out.p_value = excess > 0.0 ? 0.0 : 1.0;
  }
  out.passed = out.p_value > alpha_per_test;
  return out;
}

std::vector<ImageRegion> block_regions(int width, int height, int blocks_x, int blocks_y) {
  if (blocks_x < 1 || blocks_y < 1 || width < blocks_x || height < blocks_y)
    throw std::invalid_argument(
        fmt::format("{}x{} blocks do not fit a {}x{} image", blocks_x, blocks_y, width, height));
  std::vector<ImageRegion> out;
  for (int j = 0; j < blocks_y; ++j)
    for (int i = 0; i < blocks_x; ++i)
      for (int c = 0; c < 3; ++c) {
        ImageRegion r;
        r.x0 = i * width / blocks_x;
        r.x1 = (i + 1) * width / blocks_x;
        r.y0 = j * height / blocks_y;
        r.y1 = (j + 1) * height / blocks_y;
        r.c0 = c;
        r.c1 = c + 1;
        r.name = fmt::format("block ({}, {}) {}", i, j, kChannelNames[c]);
        out.push_back(r);
      }
  return out;
}

AggregateOutcome image_mean_outcome(const std::vector<RgbImage>& images, const RgbImage& reference,
                                    const RgbImage& reference_variance,
                                    const ImageMeanGateSpec& spec, double scale,
                                    double reference_seed_variance_ratio) {
  AggregateOutcome out;
  out.alpha_per_test = spec.alpha;
  ImageRegion whole;
  whole.x1 = reference.width;
  whole.y1 = reference.height;
  whole.name = "image";
  out.tests.push_back(region_mean_test(images, reference, reference_variance, whole,
                                       spec.relative_tolerance, out.alpha_per_test, scale,
                                       reference_seed_variance_ratio));
  out.failed = out.tests.back().passed ? 0 : 1;
  return out;
}

AggregateOutcome block_means_outcome(const std::vector<RgbImage>& images, const RgbImage& reference,
                                     const RgbImage& reference_variance,
                                     const BlockMeansGateSpec& spec, double scale,
                                     double reference_seed_variance_ratio) {
  AggregateOutcome out;
  const std::vector<ImageRegion> regions =
      block_regions(reference.width, reference.height, spec.blocks_x, spec.blocks_y);
  out.alpha_per_test = stats::sidak_alpha(spec.alpha, regions.size());
  for (const ImageRegion& region : regions) {
    out.tests.push_back(region_mean_test(images, reference, reference_variance, region,
                                         spec.relative_tolerance, out.alpha_per_test, scale,
                                         reference_seed_variance_ratio));
    if (!out.tests.back().passed) ++out.failed;
  }
  return out;
}

GateResult image_mean_gate(const AggregateOutcome& outcome, const ImageMeanGateSpec& spec) {
  const RegionMeanTest& t = outcome.tests.at(0);
  GateResult result;
  result.gate = "image_mean";
  result.passed = outcome.passed();
  result.measured = fmt::format(
      "{:+.3f}% +- {:.3f}% (p = {:.2g})", 100.0 * t.relative_bias,
      t.reference != 0.0 ? 100.0 * t.standard_error / std::fabs(t.reference) : 0.0, t.p_value);
  result.criterion = fmt::format("p > {:g}{}", outcome.alpha_per_test,
                                 describe_tolerance(spec.relative_tolerance));
  result.record = test_json(t);
  result.record["alpha"] = spec.alpha;
  result.record["relative_tolerance"] = spec.relative_tolerance;
  return result;
}

GateResult block_means_gate(const AggregateOutcome& outcome, const BlockMeansGateSpec& spec) {
  std::vector<const RegionMeanTest*> order;
  for (const RegionMeanTest& t : outcome.tests) order.push_back(&t);
  std::sort(order.begin(), order.end(), [](const RegionMeanTest* a, const RegionMeanTest* b) {
    return a->p_value < b->p_value;
  });
  GateResult result;
  result.gate = "block_means";
  result.passed = outcome.passed();
  const RegionMeanTest& worst = *order.at(0);
  result.measured = fmt::format("{} of {} fail; worst {} {:+.2f}% (p = {:.2g})", outcome.failed,
                                outcome.tests.size(), worst.region.name,
                                100.0 * worst.relative_bias, worst.p_value);
  result.criterion = fmt::format("all p > {:.3g}{}", outcome.alpha_per_test,
                                 describe_tolerance(spec.relative_tolerance));
  nlohmann::json worst_blocks = nlohmann::json::array();
  for (size_t i = 0; i < std::min(kWorstRegions, order.size()); ++i)
    worst_blocks.push_back(test_json(*order[i]));
  result.record = {{"blocks", {spec.blocks_x, spec.blocks_y}},
                   {"tests", outcome.tests.size()},
                   {"failed", outcome.failed},
                   {"alpha", spec.alpha},
                   {"alpha_per_test", outcome.alpha_per_test},
                   {"relative_tolerance", spec.relative_tolerance},
                   {"smallest_p_values", worst_blocks}};
  return result;
}

std::vector<GateResult> aggregate_gates(const CheckCase& c, const std::string& suite_file,
                                        const std::vector<RgbImage>& images,
                                        const RgbImage& reference,
                                        const RgbImage& reference_variance,
                                        double reference_seed_variance_ratio) {
  const double ratio = reference_seed_variance_ratio;
  std::vector<GateResult> out;
  if (c.image_mean) {
    const ImageMeanGateSpec& spec = *c.image_mean;
    out.push_back(image_mean_gate(
        image_mean_outcome(images, reference, reference_variance, spec, 1.0, ratio), spec));
    out.back().record["detectable_scale"] =
        detectable_scale_json(smallest_failing_scale([&](double scale) {
          return !image_mean_outcome(images, reference, reference_variance, spec, scale, ratio)
                      .passed();
        }));
  }
  if (c.block_means) {
    const BlockMeansGateSpec& spec = *c.block_means;
    if (reference.width < spec.blocks_x || reference.height < spec.blocks_y)
      throw InputError(suite_file, c.json_path + ".gates.block_means.blocks",
                       fmt::format("{}x{} blocks do not fit the case's {}x{} image", spec.blocks_x,
                                   spec.blocks_y, reference.width, reference.height));
    out.push_back(block_means_gate(
        block_means_outcome(images, reference, reference_variance, spec, 1.0, ratio), spec));
    out.back().record["detectable_scale"] =
        detectable_scale_json(smallest_failing_scale([&](double scale) {
          return !block_means_outcome(images, reference, reference_variance, spec, scale, ratio)
                      .passed();
        }));
  }
  return out;
}

}  // namespace gibench
