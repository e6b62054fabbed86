// `gibench check`'s aggregate gates (harness/gate_aggregate.h: the image mean and the block
// means over the seeds, against the reference) and the smallest-detectable-bias search
// (harness/gate_sensitivity.h), each against hand-computed cases, each shown to fail on a
// deliberately biased input; and the suite keys and `--case` selection that go with them.
#include <gtest/gtest.h>

#include <cmath>

#include "common/input_error.h"
#include "common/statistics.h"
#include "harness/check_suite.h"
#include "harness/gate_aggregate.h"
#include "harness/gate_consistency.h"
#include "harness/gate_sensitivity.h"
#include "tests/check_fixtures.h"

namespace gibench {
namespace {

using nlohmann::json;

using testing::constant_image;
using testing::constant_seeds;
using testing::parse_error;

ImageRegion whole_image(int w, int h) {
  ImageRegion r;
  r.x1 = w;
  r.y1 = h;
  r.name = "image";
  return r;
}

// ---------------------------------------------------------------- the region t-test

TEST(CheckAggregate, RegionMeanTestFollowsTheFormulas) {
  const std::vector<RgbImage> seeds = constant_seeds(2, 2, {1.0, 1.1, 0.9, 1.0});
  const RgbImage reference = constant_image(2, 2, 0.9), no_variance(2, 2);
  const RegionMeanTest t =
      region_mean_test(seeds, reference, no_variance, whole_image(2, 2), 0.0, 1e-3);
  // ȳ = 1, s² = (0 + 0.01 + 0.01 + 0) / 3, SE = s / 2, ν = K − 1 = 3 without reference noise.
  const double se = std::sqrt(0.02 / 3.0) / 2.0;
  EXPECT_NEAR(t.mean, 1.0, 1e-12);
  EXPECT_NEAR(t.seed_standard_error, se, 1e-12);
  EXPECT_NEAR(t.standard_error, se, 1e-12);
  EXPECT_NEAR(t.degrees_of_freedom, 3.0, 1e-9);
  EXPECT_NEAR(t.relative_bias, 0.1 / 0.9, 1e-12);
  EXPECT_NEAR(t.t, 0.1 / se, 1e-9);
  EXPECT_NEAR(t.p_value, stats::student_t_two_sided_p(0.1 / se, 3.0), 1e-12);
  EXPECT_TRUE(t.passed);  // t = 2.45 with 3 degrees of freedom: p ≈ 0.09
  // At α = 0.1 the same difference is significant.
  EXPECT_FALSE(region_mean_test(seeds, reference, no_variance, whole_image(2, 2), 0.0, 0.1).passed);
}

TEST(CheckAggregate, ReferenceVarianceAddsToTheStandardErrorAndTheDegreesOfFreedom) {
  const std::vector<RgbImage> seeds = constant_seeds(2, 2, {1.0, 1.1, 0.9, 1.0});
  const RgbImage reference = constant_image(2, 2, 1.0);
  // Every pixel and channel has a variance of its mean of 0.012: the region mean of 12 values
  // has 12 · 0.012 / 12² = 0.001.
  const RgbImage reference_variance = constant_image(2, 2, 0.012);
  const RegionMeanTest t =
      region_mean_test(seeds, reference, reference_variance, whole_image(2, 2), 0.0, 1e-3);
  const double seed_variance = 0.02 / 3.0 / 4.0;
  EXPECT_NEAR(t.reference_standard_error, std::sqrt(0.001), 1e-12);
  EXPECT_NEAR(t.standard_error, std::sqrt(seed_variance + 0.001), 1e-12);
  // Welch–Satterthwaite: (a + b)² / (a² / (K − 1)).
  EXPECT_NEAR(
      t.degrees_of_freedom,
      (seed_variance + 0.001) * (seed_variance + 0.001) / (seed_variance * seed_variance / 3.0),
      1e-6);
}

// Every seed missed the same rare bright paths: the region means agree with each other and
// are 3 % low together. The reference's variance, from the same estimator with N_ref = 64 N,
// predicts one seed's variance of the region mean as 64 v_r, and the test then agrees.
TEST(CheckAggregate, ReferenceVarianceRatioRaisesATooSmallSeedSpread) {
  const std::vector<RgbImage> seeds = constant_seeds(2, 2, {0.969, 0.970, 0.971, 0.970});
  const RgbImage reference = constant_image(2, 2, 1.0);
  // v_r of the image mean = (1/n²) Σ var = var / n with n = 12 values: var = 12 · 2.5e-5.
  const RgbImage reference_variance = constant_image(2, 2, 12.0 * 2.5e-5);
  const RegionMeanTest measured =
      region_mean_test(seeds, reference, reference_variance, whole_image(2, 2), 0.0, 1e-3);
  EXPECT_FALSE(measured.passed);
  EXPECT_FALSE(measured.seed_variance_from_reference);
  const RegionMeanTest raised = region_mean_test(seeds, reference, reference_variance,
                                                 whole_image(2, 2), 0.0, 1e-3, 1.0, 64.0);
  EXPECT_TRUE(raised.seed_variance_from_reference);
  // s² = 64 · 2.5e-5 = 1.6e-3, SE² = s²/4 + v_r = 4e-4 + 2.5e-5: SE ≈ 0.0206, t ≈ 1.46.
  EXPECT_NEAR(raised.standard_error, std::sqrt(1.6e-3 / 4.0 + 2.5e-5), 1e-9);
  EXPECT_TRUE(raised.passed);
  // A real 30 % bias still fails with the raised spread.
  EXPECT_FALSE(region_mean_test(constant_seeds(2, 2, {0.69, 0.70, 0.71, 0.70}), reference,
                                reference_variance, whole_image(2, 2), 0.0, 1e-3, 1.0, 64.0)
                   .passed);
}

TEST(CheckAggregate, RelativeToleranceIsSubtractedBeforeTheTest) {
  // Four seeds 2% above the reference with a tiny spread: significant without a tolerance,
  // within a 2.5% tolerance, and beyond a 1% tolerance by 1% of r, far outside the noise.
  const std::vector<RgbImage> seeds = constant_seeds(4, 4, {1.0201, 1.0199, 1.0200, 1.0200});
  const RgbImage reference = constant_image(4, 4, 1.0), no_variance(4, 4);
  const ImageRegion all = whole_image(4, 4);
  EXPECT_FALSE(region_mean_test(seeds, reference, no_variance, all, 0.0, 1e-3).passed);
  EXPECT_TRUE(region_mean_test(seeds, reference, no_variance, all, 0.025, 1e-3).passed);
  const RegionMeanTest beyond = region_mean_test(seeds, reference, no_variance, all, 0.01, 1e-3);
  EXPECT_FALSE(beyond.passed);
  EXPECT_NEAR(beyond.t * beyond.standard_error, 0.01, 1e-9);
}

TEST(CheckAggregate, NoiselessEstimatorAgainstAnExactReferenceIsDecidedByTheTolerance) {
  const std::vector<RgbImage> seeds = constant_seeds(2, 2, {3.999, 3.999, 3.999});
  const RgbImage reference = constant_image(2, 2, 4.0), no_variance(2, 2);
  const RegionMeanTest strict =
      region_mean_test(seeds, reference, no_variance, whole_image(2, 2), 0.0, 1e-3);
  EXPECT_EQ(strict.standard_error, 0.0);
  EXPECT_FALSE(strict.passed);
  EXPECT_EQ(strict.p_value, 0.0);
  EXPECT_TRUE(
      region_mean_test(seeds, reference, no_variance, whole_image(2, 2), 1e-3, 1e-3).passed);
}

TEST(CheckAggregate, ScaleMultipliesTheTestImages) {
  const std::vector<RgbImage> seeds = constant_seeds(2, 2, {1.0, 1.1, 0.9, 1.0});
  const RgbImage reference = constant_image(2, 2, 1.0), no_variance(2, 2);
  const RegionMeanTest t =
      region_mean_test(seeds, reference, no_variance, whole_image(2, 2), 0.0, 1e-3, 1.5);
  EXPECT_NEAR(t.mean, 1.5, 1e-12);
  EXPECT_NEAR(t.seed_standard_error, 1.5 * std::sqrt(0.02 / 3.0) / 2.0, 1e-12);
}

TEST(CheckAggregate, SizesMustMatch) {
  const RgbImage small(2, 2), large(3, 3);
  EXPECT_THROW(region_mean_test({small}, large, large, whole_image(3, 3), 0.0, 1e-3),
               std::invalid_argument);
  EXPECT_THROW(region_mean_test({}, large, large, whole_image(3, 3), 0.0, 1e-3),
               std::invalid_argument);
}

// ---------------------------------------------------------------- the two gates

TEST(CheckAggregate, BlocksPartitionTheImage) {
  const std::vector<ImageRegion> blocks = block_regions(10, 7, 4, 4);
  ASSERT_EQ(blocks.size(), 4u * 4u * 3u);
  std::vector<int> covered(10 * 7, 0);
  for (const ImageRegion& b : blocks)
    for (int y = b.y0; y < b.y1; ++y)
      for (int x = b.x0; x < b.x1; ++x) covered[static_cast<size_t>(y * 10 + x)] += b.c1 - b.c0;
  for (int count : covered) EXPECT_EQ(count, 3);  // every pixel once per channel
  EXPECT_EQ(blocks[5].name, "block (1, 0) B");
  EXPECT_THROW(block_regions(3, 8, 4, 4), std::invalid_argument);
}

// Eight seeds of a 16×16 image of 1 with independent noise of relative spread 1% per seed
// mean: a fixed pattern of deviations, so the test is reproducible.
std::vector<RgbImage> noisy_seeds(double bias) {
  std::vector<RgbImage> out;
  for (int k = 0; k < 8; ++k) {
    RgbImage image = constant_image(16, 16, 1.0 + bias + 0.01 * ((k % 4) - 1.5) / 1.29);
    out.push_back(image);
  }
  return out;
}

TEST(CheckAggregate, ImageMeanGateFailsOnAThreePercentBias) {
  const RgbImage reference = constant_image(16, 16, 1.0), no_variance(16, 16);
  const ImageMeanGateSpec spec;
  const AggregateOutcome clean = image_mean_outcome(noisy_seeds(0.0), reference, no_variance, spec);
  EXPECT_TRUE(clean.passed());
  const GateResult passing = image_mean_gate(clean, spec);
  EXPECT_TRUE(passing.passed);
  EXPECT_EQ(passing.gate, "image_mean");
  const AggregateOutcome biased =
      image_mean_outcome(noisy_seeds(-0.03), reference, no_variance, spec);
  EXPECT_FALSE(biased.passed());
  const GateResult failing = image_mean_gate(biased, spec);
  EXPECT_FALSE(failing.passed);
  EXPECT_NEAR(failing.record["relative_bias"].get<double>(), -0.03, 1e-9);
}

TEST(CheckAggregate, BlockMeansGateFailsOnALocalBiasTheImageMeanMisses) {
  const RgbImage reference = constant_image(16, 16, 1.0), no_variance(16, 16);
  std::vector<RgbImage> seeds = noisy_seeds(0.0);
  // One 4×4 block of the green channel 15% bright: 1/48 of the image's values, so the image
  // mean moves by 0.3%, inside its noise.
  for (RgbImage& image : seeds)
    for (int y = 4; y < 8; ++y)
      for (int x = 8; x < 12; ++x) image.at(x, y).y *= 1.15;
  EXPECT_TRUE(image_mean_outcome(seeds, reference, no_variance, {}).passed());
  const BlockMeansGateSpec spec;
  const AggregateOutcome blocks = block_means_outcome(seeds, reference, no_variance, spec);
  EXPECT_EQ(blocks.failed, 1u);
  EXPECT_NEAR(blocks.alpha_per_test, stats::sidak_alpha(1e-3, 48), 1e-15);
  const GateResult result = block_means_gate(blocks, spec);
  EXPECT_FALSE(result.passed);
  EXPECT_EQ(result.record["smallest_p_values"][0]["region"], "block (2, 1) G");
}

// ---------------------------------------------------------------- smallest detectable bias

TEST(CheckSensitivity, FindsTheThresholdOnBothSides) {
  const DetectableScale s =
      smallest_failing_scale([](double scale) { return scale < 0.98 || scale > 1.0123; });
  ASSERT_TRUE(s.below && s.above);
  EXPECT_NEAR(*s.below, 0.02, 0.02 * 2e-3);
  EXPECT_NEAR(*s.above, 0.0123, 0.0123 * 2e-3);
  const json j = detectable_scale_json(s);
  EXPECT_LT(j["below"].get<double>(), 0.0);
}

TEST(CheckSensitivity, AlreadyFailingIsZeroAndNeverFailingIsNone) {
  const DetectableScale failing = smallest_failing_scale([](double) { return true; });
  EXPECT_EQ(failing.below, 0.0);
  EXPECT_EQ(failing.above, 0.0);
  const DetectableScale blind = smallest_failing_scale([](double) { return false; });
  EXPECT_FALSE(blind.below);
  EXPECT_FALSE(blind.above);
  EXPECT_TRUE(detectable_scale_json(blind)["above"].is_null());
}

TEST(CheckSensitivity, ScaledFilmAndImages) {
  Film film(1, 1);
  film.add_sample(0, 0, Color(1.0f));
  film.add_sample(0, 0, Color(3.0f));
  const Film scaled = scaled_film(film, 2.0);
  EXPECT_NEAR(scaled.mean(0, 0).x, 4.0, 1e-12);
  EXPECT_NEAR(scaled.sample_variance(0, 0).x, 4.0 * film.sample_variance(0, 0).x, 1e-12);
  EXPECT_NEAR(scaled_images({constant_image(1, 1, 2.0)}, 0.5)[0].at(0, 0).z, 1.0, 1e-12);
}

TEST(CheckSensitivity, ImageMeanThresholdMatchesTheClosedForm) {
  // Noiseless seeds equal to the reference with a 1% tolerance: the gate fails exactly when
  // |scale − 1| > 1%.
  const std::vector<RgbImage> seeds = constant_seeds(4, 4, {2.0, 2.0, 2.0});
  const RgbImage reference = constant_image(4, 4, 2.0), no_variance(4, 4);
  ImageMeanGateSpec spec;
  spec.relative_tolerance = 0.01;
  const DetectableScale s = smallest_failing_scale([&](double scale) {
    return !image_mean_outcome(seeds, reference, no_variance, spec, scale).passed();
  });
  ASSERT_TRUE(s.below && s.above);
  EXPECT_NEAR(*s.below, 0.01, 2e-5);
  EXPECT_NEAR(*s.above, 0.01, 2e-5);
}

TEST(CheckSensitivity, ConsistencyThresholdMatchesTheZTest) {
  // 2×2 noiseless pixels of 1 over 16 samples, an exact reference: every test has the floored
  // standard error sqrt(1e-4 / 16) = 0.0025, so all 12 fail together once |δ| exceeds the
  // Šidák-corrected normal quantile times 0.0025.
  const Film film = testing::film_with(2, 2, 1.0, 0.0, 16);
  const RgbImage reference = constant_image(2, 2, 1.0), no_variance(2, 2);
  const DetectableScale s = consistency_detectable_scale(film, reference, no_variance, {});
  const double z = stats::normal_quantile(1.0 - stats::sidak_alpha(0.01, 12) / 2.0);
  ASSERT_TRUE(s.below && s.above);
  EXPECT_NEAR(*s.below, z * 0.0025, 2e-3 * z * 0.0025);
  EXPECT_NEAR(*s.above, z * 0.0025, 2e-3 * z * 0.0025);
}

TEST(CheckSensitivity, BiasThresholdIsTheBandFloor) {
  // Noiseless seeds equal to the reference of 1, a baseline of exactly 0: the mean relative
  // bias δ · 1 / (1 + 0.01) leaves the 0.1% floor at δ = 1.01e-3.
  const std::vector<RgbImage> seeds = constant_seeds(4, 4, {1.0, 1.0, 1.0});
  const RgbImage reference = constant_image(4, 4, 1.0);
  SeedStatistic baseline;
  baseline.values = {0.0, 0.0, 0.0};
  const DetectableScale s = bias_detectable_scale(seeds, reference, baseline, {});
  ASSERT_TRUE(s.below && s.above);
  EXPECT_NEAR(*s.below, 1.01e-3, 3e-6);
  EXPECT_NEAR(*s.above, 1.01e-3, 3e-6);
}

// ---------------------------------------------------------------- suite keys and --case

json suite_with_gates(const json& gates) {
  return {{"format", 1},
          {"name", "t"},
          {"baselines", "b.json"},
          {"cases",
           {{{"name", "a"},
             {"scene", "furnace.json"},
             {"algorithm", "path"},
             {"seeds", {1, 2, 3}},
             {"samples", 4},
             {"gates", gates}},
            {{"name", "b"},
             {"scene", "furnace.json"},
             {"algorithm", "path"},
             {"seeds", {1, 2, 3}},
             {"samples", 4},
             {"gates", {{"consistency", json::object()}}}}}}};
}

TEST(CheckAggregateSuite, ParsesTheGatesWithDefaults) {
  const CheckSuite suite = parse_check_suite(
      suite_with_gates({{"image_mean", json::object()},
                        {"block_means", {{"blocks", {2, 3}}, {"relative_tolerance", 0.02}}}}),
      "suite.json", GIBENCH_SCENES_DIR);
  const CheckCase& c = suite.cases.at(0);
  ASSERT_TRUE(c.image_mean && c.block_means);
  EXPECT_DOUBLE_EQ(c.image_mean->alpha, 1e-3);
  EXPECT_DOUBLE_EQ(c.image_mean->relative_tolerance, 0.0);
  EXPECT_EQ(c.block_means->blocks_x, 2);
  EXPECT_EQ(c.block_means->blocks_y, 3);
  EXPECT_DOUBLE_EQ(c.block_means->relative_tolerance, 0.02);
}

TEST(CheckAggregateSuite, ErrorsNameTheJsonPath) {
  std::string e = parse_error(suite_with_gates({{"block_mean", json::object()}}));
  EXPECT_NE(e.find("suite.json: cases[0].gates.block_mean: unknown key"), std::string::npos) << e;
  EXPECT_NE(e.find("block_means"), std::string::npos) << e;
  e = parse_error(suite_with_gates({{"image_mean", {{"alpa", 0.01}}}}));
  EXPECT_NE(e.find("cases[0].gates.image_mean"), std::string::npos) << e;
  EXPECT_NE(e.find("alpha"), std::string::npos) << e;
  e = parse_error(suite_with_gates({{"image_mean", {{"relative_tolerance", -0.1}}}}));
  EXPECT_NE(e.find("cases[0].gates.image_mean.relative_tolerance"), std::string::npos) << e;
  e = parse_error(suite_with_gates({{"block_means", {{"blocks", {0, 4}}}}}));
  EXPECT_NE(e.find("cases[0].gates.block_means.blocks[0]"), std::string::npos) << e;
  json two_seeds = suite_with_gates({{"image_mean", json::object()}});
  two_seeds["cases"][0]["seeds"] = {1, 2};
  e = parse_error(two_seeds);
  EXPECT_NE(e.find("cases[0].seeds"), std::string::npos) << e;
  EXPECT_NE(e.find("image_mean"), std::string::npos) << e;
}

TEST(CheckAggregateSuite, CaseSelectionKeepsTheNamedCasesAndRejectsUnknownOnes) {
  CheckSuite suite = parse_check_suite(suite_with_gates({{"image_mean", json::object()}}),
                                       "suite.json", GIBENCH_SCENES_DIR);
  CheckSuite only_b = suite;
  select_check_cases(only_b, {"b"});
  ASSERT_EQ(only_b.cases.size(), 1u);
  EXPECT_EQ(only_b.cases[0].name, "b");
  try {
    select_check_cases(suite, {"a", "c"});
    ADD_FAILURE() << "no error for an unknown case";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("suite.json"), std::string::npos) << message;
    EXPECT_NE(message.find("--case 'c'"), std::string::npos) << message;
    EXPECT_NE(message.find("did you mean"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace gibench
