// `gibench check` (docs/check.md): each gate against hand-computed cases, the suite parser's
// messages, and the proof that the gates work — a reduced suite run against deliberately
// broken copies of the algorithms (tests/faults/) must fail on the gate each fault should
// trip, while the unmodified algorithms pass with seeds other than the baseline's.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "common/input_error.h"
#include "common/statistics.h"
#include "harness/check_baselines.h"
#include "harness/check_runner.h"
#include "harness/check_suite.h"
#include "harness/gate_baseline_comparison.h"
#include "harness/gate_consistency.h"
#include "harness/gate_convergence.h"
#include "tests/check_fixtures.h"
#include "tests/faults/fault_algorithms.h"

namespace gibench {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// ---------------------------------------------------------------- convergence

TEST(CheckConvergence, SlopeOfAnExactPowerLaw) {
  std::vector<std::pair<uint64_t, double>> inverse, root;
  for (uint64_t n = 4; n <= 64; n *= 2) {
    inverse.emplace_back(n, 3.0 / static_cast<double>(n));
    root.emplace_back(n, 0.2 / std::sqrt(static_cast<double>(n)));
  }
  EXPECT_NEAR(log_log_slope(inverse), -1.0, 1e-12);
  EXPECT_NEAR(log_log_slope(root), -0.5, 1e-12);
  ConvergenceGateSpec spec;
  EXPECT_TRUE(convergence_slope_gate(inverse, spec).passed);
  EXPECT_FALSE(convergence_slope_gate(root, spec).passed);  // a biased or slower estimator
  // An error at or below the reference's own noise has no slope: the gate fails, it does
  // not pass vacuously.
  inverse[2].second = -1e-9;
  EXPECT_TRUE(std::isnan(log_log_slope(inverse)));
  EXPECT_FALSE(convergence_slope_gate(inverse, spec).passed);
}

TEST(CheckConvergence, NoiseCorrectedRelMseRemovesTheReferenceVariance) {
  RgbImage test(1, 1), reference(1, 1), variance(1, 1);
  test.at(0, 0) = dvec3(1.3);
  reference.at(0, 0) = dvec3(1.0);
  variance.at(0, 0) = dvec3(0.05);
  // ((0.3)² − 0.05) / (1² + 0.01)
  EXPECT_NEAR(noise_corrected_rel_mse(test, reference, variance), 0.04 / 1.01, 1e-12);
}

TEST(CheckConvergence, ResidualMustFallEveryPassUntilConverged) {
  EXPECT_TRUE(falling_residual_gate({{1.0, 0.5, 0.2, 0.1}}, 0.0).passed);
  EXPECT_FALSE(falling_residual_gate({{1.0, 0.5, 0.6, 0.1}}, 0.0).passed);  // a rise
  EXPECT_FALSE(falling_residual_gate({{1.0, 0.5, 0.5, 0.1}}, 0.0).passed);  // a stall
  // Once at the convergence threshold the solver stops: a flat tail is allowed there only.
  EXPECT_TRUE(falling_residual_gate({{1.0, 0.1, 1e-4, 1e-4}}, 1e-3).passed);
  EXPECT_FALSE(falling_residual_gate({{1.0, 0.1, 0.1, 0.1}}, 1e-3).passed);
  EXPECT_FALSE(falling_residual_gate({{1.0}}, 0.0).passed);
  EXPECT_FALSE(falling_residual_gate({}, 0.0).passed);
}

// ---------------------------------------------------------------- consistency

using testing::constant_image;
using testing::film_with;
using testing::parse_error;

TEST(CheckConsistency, ZTestFollowsTestingMd) {
  const int w = 8, h = 4;
  const uint64_t n = 64;
  const RgbImage reference = constant_image(w, h, 1.0);
  RgbImage reference_variance(w, h);
  const ConsistencyGateSpec spec;
  const ZTestOutcome same =
      pixel_z_test(film_with(w, h, 1.0, 0.5, n), reference, reference_variance, spec);
  EXPECT_EQ(same.tests, static_cast<size_t>(w * h * 3));
  EXPECT_NEAR(same.alpha_per_test, 1.0 - std::pow(0.99, 1.0 / (w * h * 3)), 1e-15);
  EXPECT_EQ(same.passed, same.tests);
  EXPECT_TRUE(consistency_gate(same, spec).passed);

  // Standard error 0.5·sqrt(64/63)/8 ≈ 0.063: a shift of 0.5 is 7.9 standard errors.
  const ZTestOutcome shifted =
      pixel_z_test(film_with(w, h, 1.5, 0.5, n), reference, reference_variance, spec);
  EXPECT_EQ(shifted.passed, 0u);
  EXPECT_FALSE(consistency_gate(shifted, spec).passed);
  EXPECT_NEAR(shifted.maps.error.at(3, 2).x, 0.5, 1e-6);
  EXPECT_LT(shifted.maps.p_value.at(3, 2).x, 1e-10);

  // The reference's own variance is part of the denominator: with a variance of the mean of
  // 0.25 (standard error 0.5) the same shift is about one standard error and passes.
  reference_variance = constant_image(w, h, 0.25);
  const ZTestOutcome noisy_reference =
      pixel_z_test(film_with(w, h, 1.5, 0.5, n), reference, reference_variance, spec);
  EXPECT_EQ(noisy_reference.passed, noisy_reference.tests);
  EXPECT_NEAR(noisy_reference.maps.variance.at(0, 0).y, 0.25 * 64.0 / 63.0 / 64.0 + 0.25, 1e-6);
}

TEST(CheckConsistency, VarianceFloorKeepsBlackPixelsFromDividingByZero) {
  RgbImage reference(2, 2), reference_variance(2, 2);
  const ConsistencyGateSpec spec;  // floor 1e-4 per sample
  // A noiseless pixel 0.001 off: z = 0.001 / sqrt(1e-4 / 16) = 0.4, passes.
  EXPECT_EQ(
      pixel_z_test(film_with(2, 2, 0.001, 0.0, 16), reference, reference_variance, spec).passed,
      12u);
  // 0.02 off: z = 8, fails.
  EXPECT_EQ(
      pixel_z_test(film_with(2, 2, 0.02, 0.0, 16), reference, reference_variance, spec).passed, 0u);
}

// Correlated passes (one photon map or radiosity solution per run): each run's film has a tiny
// within-run spread, but the runs disagree with each other by much more. The film variance
// then fails agreeing pixels; the seeds' means with Student's t do not, and a real bias
// still fails them.
TEST(CheckConsistency, SeedMeansJudgeCorrelatedPassesByTheirSpread) {
  const int w = 4, h = 4;
  const RgbImage reference = constant_image(w, h, 0.98), no_variance(w, h);
  const std::vector<double> run_means = {0.96, 1.03, 0.99, 1.05, 0.98, 1.01};
  std::vector<Film> runs;
  for (double m : run_means) runs.push_back(film_with(w, h, m, 0.001, 64));
  const ConsistencyGateSpec spec;
  const ZTestOutcome film =
      pixel_z_test(pool_films(runs), reference, no_variance, spec, ZTestVariance::FilmSamples);
  EXPECT_FALSE(consistency_gate(film, spec).passed);

  const Film means = seed_mean_film(runs);
  EXPECT_EQ(means.pixel(1, 2).samples, run_means.size());
  EXPECT_NEAR(means.mean(1, 2).x, 6.02 / 6.0, 1e-6);
  const ZTestOutcome seeds =
      pixel_z_test(means, reference, no_variance, spec, ZTestVariance::SeedMeans);
  EXPECT_EQ(seeds.passed, seeds.tests);
  EXPECT_TRUE(consistency_gate(seeds, spec).passed);
  EXPECT_EQ(consistency_gate(seeds, spec).record["variance_source"], "seed means");
  EXPECT_NEAR(
      seeds.maps.p_value.at(0, 0).x,
      stats::student_t_two_sided_p((6.02 / 6.0 - 0.98) / std::sqrt(0.0055333 / 5.0 / 6.0), 5.0),
      1e-4);

  // The same runs 30 % too bright: ȳ ≈ 1.3, s ≈ 0.045, t ≈ 17 with 5 degrees of freedom.
  std::vector<Film> biased;
  for (double m : run_means) biased.push_back(film_with(w, h, 1.3 * m, 0.001, 64));
  const ZTestOutcome wrong =
      pixel_z_test(seed_mean_film(biased), reference, no_variance, spec, ZTestVariance::SeedMeans);
  EXPECT_EQ(wrong.passed, 0u);
  // The t distribution, not the normal: at t = 5 with 5 degrees of freedom p ≈ 0.0041
  // (the normal would give 5.7e-7).
  std::vector<Film> five;
  for (double m : {-2.0, -1.0, 0.0, 1.0, 2.0, 0.0}) five.push_back(film_with(1, 1, m, 0.0, 2));
  RgbImage shifted(1, 1), zero(1, 1);
  // s² of the six means is 2, SE = sqrt(2/6); a reference −5·SE away gives t = 5.
  shifted.at(0, 0) = dvec3(-5.0 * std::sqrt(2.0 / 6.0));
  const ZTestOutcome t5 =
      pixel_z_test(seed_mean_film(five), shifted, zero, spec, ZTestVariance::SeedMeans);
  EXPECT_NEAR(t5.maps.p_value.at(0, 0).x, stats::student_t_two_sided_p(5.0, 5.0), 1e-9);
  EXPECT_GT(t5.maps.p_value.at(0, 0).x, 1e-3);
}

// A heavy-tailed pixel: the short run missed the rare bright path, so its own s² is tiny and
// its mean low. The reference, from the same estimator with far more samples, knows the spread.
TEST(CheckConsistency, ReferenceSampleVarianceRaisesATooSmallOwnVariance) {
  RgbImage reference(1, 1), reference_variance(1, 1);
  reference.at(0, 0) = dvec3(1.0);
  // 65,536 reference samples of per-sample variance 4: variance of its mean 4 / 65,536.
  reference_variance.at(0, 0) = dvec3(4.0 / 65536.0);
  const Film run = film_with(1, 1, 0.9, 0.05, 1024);
  const ConsistencyGateSpec spec;
  EXPECT_EQ(pixel_z_test(run, reference, reference_variance, spec).passed, 0u);
  const Film raised = with_reference_sample_variance(run, reference_variance, 65536);
  EXPECT_NEAR(raised.sample_variance(0, 0).y, 4.0, 1e-6);
  EXPECT_NEAR(raised.mean(0, 0).y, 0.9, 1e-6);
  // z = 0.1 / sqrt(4/1024 + 4/65536) ≈ 1.6: agrees.
  EXPECT_EQ(pixel_z_test(raised, reference, reference_variance, spec).passed, 3u);
  // A larger own variance is kept as it is.
  const Film wide = film_with(1, 1, 0.9, 3.0, 1024);
  EXPECT_NEAR(
      with_reference_sample_variance(wide, reference_variance, 65536).sample_variance(0, 0).y,
      wide.sample_variance(0, 0).y, 1e-9);
}

TEST(CheckConsistency, PassFractionThreshold) {
  ZTestOutcome outcome;
  outcome.tests = 10000;
  outcome.passed = 9975;
  outcome.pass_fraction = 0.9975;
  EXPECT_TRUE(consistency_gate(outcome, {}).passed);
  outcome.passed = 9974;
  outcome.pass_fraction = 0.9974;
  EXPECT_FALSE(consistency_gate(outcome, {}).passed);
}

TEST(CheckConsistency, PoolingAddsSumsAndCounts) {
  const Film pooled = pool_films({film_with(1, 1, 1.0, 0.5, 4), film_with(1, 1, 3.0, 0.5, 4)});
  EXPECT_EQ(pooled.pixel(0, 0).samples, 8u);
  EXPECT_NEAR(pooled.mean(0, 0).x, 2.0, 1e-6);
}

// ---------------------------------------------------------------- baseline gates

SeedStatistic statistic(std::vector<double> values) {
  SeedStatistic s;
  s.values = std::move(values);
  return s;
}

TEST(CheckBaselines, SeedStatisticMeanAndSampleDeviation) {
  const SeedStatistic s = statistic({1.0, 2.0, 3.0});
  EXPECT_DOUBLE_EQ(s.mean(), 2.0);
  EXPECT_DOUBLE_EQ(s.stddev(), 1.0);
  // sqrt(1/3 + 1/3)
  EXPECT_NEAR(difference_standard_error(s, s), std::sqrt(2.0 / 3.0), 1e-12);
}

TEST(CheckBaselines, ErrorAtBudgetIsOneSidedAtThreeStandardErrors) {
  const SeedStatistic baseline = statistic({1.0, 2.0, 3.0});  // SE of the difference 0.816
  const ErrorAtBudgetGateSpec spec;
  EXPECT_TRUE(error_at_budget_gate(statistic({1.0, 2.0, 3.0}), &baseline, "", spec).passed);
  // Better than the baseline passes, however much better.
  EXPECT_TRUE(error_at_budget_gate(statistic({0.0, 0.1, 0.2}), &baseline, "", spec).passed);
  // +2.2 and +3.2 over a spread of 1: 2.69 and 3.92 standard errors of the difference.
  EXPECT_TRUE(error_at_budget_gate(statistic({3.2, 4.2, 5.2}), &baseline, "", spec).passed);
  EXPECT_FALSE(error_at_budget_gate(statistic({4.2, 5.2, 6.2}), &baseline, "", spec).passed);
  // Without a usable baseline the gate fails and says why.
  const GateResult missing = error_at_budget_gate(baseline, nullptr, "no baseline", spec);
  EXPECT_FALSE(missing.passed);
  EXPECT_NE(missing.criterion.find("--update-baselines"), std::string::npos);
}

TEST(CheckBaselines, BiasBandIsTwoSidedWithAFloor) {
  const SeedStatistic baseline = statistic({-0.20, -0.21, -0.22});  // SE 0.00816
  const BiasGateSpec spec;
  EXPECT_TRUE(bias_gate(statistic({-0.19, -0.20, -0.21}), &baseline, "", spec).passed);
  EXPECT_FALSE(bias_gate(statistic({-0.17, -0.18, -0.19}), &baseline, "", spec).passed);
  EXPECT_FALSE(bias_gate(statistic({-0.23, -0.24, -0.25}), &baseline, "", spec).passed);
  // A noiseless estimator: the band is the floor, 1e-3.
  const SeedStatistic exact = statistic({0.1, 0.1, 0.1});
  EXPECT_TRUE(bias_gate(statistic({0.1005, 0.1005, 0.1005}), &exact, "", spec).passed);
  EXPECT_FALSE(bias_gate(statistic({0.102, 0.102, 0.102}), &exact, "", spec).passed);
}

TEST(CheckBaselines, MeanRelativeBias) {
  RgbImage test(2, 1), reference(2, 1);
  reference.at(0, 0) = dvec3(1.0);
  reference.at(1, 0) = dvec3(0.0);
  test.at(0, 0) = dvec3(1.1);
  test.at(1, 0) = dvec3(0.001);
  // (0.1 / 1.01 + 0.001 / 0.01) / 2
  EXPECT_NEAR(mean_relative_bias(test, reference), (0.1 / 1.01 + 0.1) / 2.0, 1e-9);
}

TEST(CheckBaselines, RoundTripAndWhatMoved) {
  const fs::path file = fs::path(::testing::TempDir()) / "gibench-baselines-roundtrip.json";
  Baselines old;
  old.cases["a"].identity = {{"samples", 16}};
  old.cases["a"].seeds = {1, 2, 3};
  old.cases["a"].error_at_budget = statistic({1.0, 2.0, 3.0});
  old.cases["gone"].identity = json::object();
  write_baselines(file, old);
  const Baselines read = load_baselines(file);
  ASSERT_EQ(read.cases.size(), 2u);
  EXPECT_EQ(read.cases.at("a").error_at_budget->values, old.cases["a"].error_at_budget->values);
  EXPECT_EQ(read.cases.at("a").seeds, old.cases["a"].seeds);

  Baselines now = old;
  now.cases.erase("gone");
  now.cases["a"].error_at_budget = statistic({2.0, 3.0, 4.0});
  now.cases["b"].bias = statistic({0.1, 0.2, 0.3});
  std::string all;
  for (const std::string& line : describe_baseline_changes(old, now)) all += line + "\n";
  EXPECT_NE(all.find("a error_at_budget: 2 -> 3 (+50%, +1.22 standard errors)"), std::string::npos)
      << all;
  EXPECT_NE(all.find("b: new case"), std::string::npos) << all;
  EXPECT_NE(all.find("gone: removed"), std::string::npos) << all;
  EXPECT_TRUE(load_baselines(file.string() + ".absent").cases.empty());
  fs::remove(file);
}

// ---------------------------------------------------------------- suite parsing

json minimal_suite() {
  return json::parse(R"({
    "format": 1, "name": "t", "baselines": "b.json",
    "cases": [{"name": "c", "scene": "furnace.json", "algorithm": "path",
               "seeds": [1, 2, 3], "samples": 64,
               "gates": {"consistency": {}, "convergence": {"slope": [-1.15, -0.85]},
                         "error_at_budget": {"samples": 16}}}]})");
}

TEST(CheckSuite, ParsesAValidSuite) {
  const CheckSuite suite = parse_check_suite(minimal_suite(), "suite.json", GIBENCH_SCENES_DIR);
  ASSERT_EQ(suite.cases.size(), 1u);
  const CheckCase& c = suite.cases[0];
  EXPECT_EQ(c.scene, fs::path(GIBENCH_SCENES_DIR) / "furnace.json");
  EXPECT_EQ(suite.baselines, fs::path(GIBENCH_SCENES_DIR) / "b.json");
  ASSERT_TRUE(c.consistency && c.convergence && c.error_at_budget);
  EXPECT_FALSE(c.bias);
  EXPECT_EQ(c.convergence->from_samples, 4u);
  EXPECT_EQ(c.error_at_budget->metric, "rel_mse_trimmed");
  EXPECT_DOUBLE_EQ(c.consistency->pass_fraction, 0.9975);
}

TEST(CheckSuite, ErrorsNameTheJsonPath) {
  json j = minimal_suite();
  j["cases"][0]["gates"]["consistensy"] = json::object();
  EXPECT_NE(parse_error(j).find("suite.json: cases[0].gates"), std::string::npos) << parse_error(j);
  EXPECT_NE(parse_error(j).find("consistency"), std::string::npos) << parse_error(j);

  j = minimal_suite();
  j["cases"][0]["samples"] = 32;  // 4 → 32 is three doublings
  EXPECT_NE(parse_error(j).find("four doublings"), std::string::npos) << parse_error(j);

  j = minimal_suite();
  j["cases"][0]["seeds"] = {1, 2};
  EXPECT_NE(parse_error(j).find("cases[0].seeds: error_at_budget, bias, image_mean and "
                                "block_means need at least 3"),
            std::string::npos)
      << parse_error(j);

  j = minimal_suite();
  j["cases"][0]["algorithm"] = "pth";
  EXPECT_NE(parse_error(j).find("cases[0].algorithm"), std::string::npos) << parse_error(j);

  j = minimal_suite();
  j["cases"][0]["gates"]["error_at_budget"]["samples"] = 128;
  EXPECT_NE(parse_error(j).find("cases[0].gates.error_at_budget.samples"), std::string::npos)
      << parse_error(j);

  j = minimal_suite();
  j["cases"][0]["settings"] = {{"max_bounce", 3}};
  EXPECT_NE(parse_error(j).find("max_bounce"), std::string::npos) << parse_error(j);

  j = minimal_suite();
  j["cases"][0]["gates"]["convergence"] = {{"slope", {-0.5, -1.5}}};
  EXPECT_NE(parse_error(j).find("lowest < highest"), std::string::npos) << parse_error(j);
}

// ---------------------------------------------------------------- fault injection

// The reduced suite tests/check/faults.json (a furnace and a Cornell box for the path tracer,
// a Cornell box for Whitted), its baselines made here from the unmodified algorithms with the
// suite's seeds. Every later run uses other seeds (offset 1000), so passing or failing is a
// statistical conclusion, not a comparison of identical numbers.
class CheckFaults : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // ctest runs each test in its own process, several at once: each gets its own folder.
    root_ = new fs::path(fs::path(::testing::TempDir()) /
                         ("gibench-check-faults-" + std::to_string(getpid())));
    fs::remove_all(*root_);
    suite_ =
        new CheckSuite(load_check_suite(fs::path(GIBENCH_SOURCE_DIR) / "tests/check/faults.json"));
    suite_->baselines = *root_ / "baselines.json";
    CheckOptions options = options_for("baseline");
    options.seed_offset = 0;
    options.update_baselines = true;
    const CheckReport report = run_check(*suite_, options);
    ASSERT_TRUE(report.baselines_written) << report.baselines_refused;
  }
  static void TearDownTestSuite() {
    std::error_code ignored;
    fs::remove_all(*root_, ignored);
    delete suite_;
    delete root_;
  }

  static CheckOptions options_for(const std::string& run) {
    CheckOptions options;
    options.out = *root_ / run;
    options.store = GIBENCH_TEST_STORE;
    options.seed_offset = 1000;
    options.progress = false;
    return options;
  }

  static CheckReport run_with(faults::Fault fault, const std::vector<std::string>& targets) {
    CheckOptions options = options_for(faults::fault_name(fault));
    options.factory = faults::faulty_factory(fault, targets);
    const CheckReport report = run_check(*suite_, options);
    std::cout << "fault: " << faults::fault_name(fault) << "\n" << format_check_table(report);
    return report;
  }

  static bool gate_passed(const CheckReport& report, const std::string& case_name,
                          const std::string& gate) {
    for (const CaseReport& c : report.cases)
      if (c.name == case_name) {
        const GateResult* g = c.gate(gate);
        EXPECT_NE(g, nullptr) << case_name << " has no " << gate << " gate";
        return g && g->passed;
      }
    ADD_FAILURE() << "no case " << case_name;
    return false;
  }

  static fs::path* root_;
  static CheckSuite* suite_;
};
fs::path* CheckFaults::root_ = nullptr;
CheckSuite* CheckFaults::suite_ = nullptr;

TEST_F(CheckFaults, UnmodifiedAlgorithmsPassWithOtherSeeds) {
  const CheckReport report = run_check(*suite_, options_for("clean"));
  std::cout << format_check_table(report);
  EXPECT_TRUE(report.passed());
  EXPECT_TRUE(fs::exists(*root_ / "clean" / "check.json"));
  EXPECT_FALSE(fs::exists(*root_ / "clean" / "path-furnace"));  // no maps for a pass
}

TEST_F(CheckFaults, AlbedoScaledFailsImageMeanAndBias) {
  const CheckReport report = run_with(faults::Fault::AlbedoScaled, {"path", "whitted", "sppm"});
  EXPECT_FALSE(report.passed());
  // Furnace: L = 1/(1 − 0.485) instead of 1/(1 − 0.5), 2.9% low. Per pixel that is only about
  // 1.7 standard errors at 8 × 64 samples, which the per-pixel Z-test cannot decide (its
  // smallest detectable shift here is about 3 to 4 %, docs/check.md); the image mean can.
  EXPECT_FALSE(gate_passed(report, "whitted-cornell-box", "bias"));
  EXPECT_TRUE(gate_passed(report, "path-furnace", "finite"));
  // The aggregate gates: the furnace's image mean is 2.9% low, far outside its 0.05% noise;
  // sppm's per-pixel noise hides the fault from its consistency gate (99.87%), but its block
  // means (4×4 blocks × 3 channels over the seeds) do not.
  EXPECT_FALSE(gate_passed(report, "path-furnace", "image_mean"));
  EXPECT_FALSE(gate_passed(report, "sppm-cornell-box", "block_means"));
  // The failing case's maps are written as EXR.
  for (const char* map : {"image", "reference", "variance", "error", "p_value"})
    EXPECT_TRUE(fs::exists(*root_ / faults::fault_name(faults::Fault::AlbedoScaled) /
                           "path-furnace" / (std::string(map) + ".exr")))
        << map;
}

TEST_F(CheckFaults, RouletteWeightFailsConsistency) {
  const CheckReport report = run_with(faults::Fault::RouletteWeight, {"path"});
  EXPECT_FALSE(report.passed());
  // At albedo 0.9 most of the light comes after the third bounce, where roulette decides.
  EXPECT_FALSE(gate_passed(report, "path-furnace-rho09", "consistency"));
  EXPECT_FALSE(gate_passed(report, "path-furnace", "image_mean"));
  EXPECT_TRUE(gate_passed(report, "whitted-cornell-box", "bias"));  // untouched
}

TEST_F(CheckFaults, SamplesCountedTwiceFailsErrorAtBudget) {
  const CheckReport report = run_with(faults::Fault::SamplesCountedTwice, {"path"});
  EXPECT_FALSE(report.passed());
  // Unbiased, so consistency can still pass: the error for the sample count is what doubles.
  EXPECT_FALSE(gate_passed(report, "path-cornell-box", "error_at_budget"));
  EXPECT_FALSE(gate_passed(report, "path-furnace", "error_at_budget"));
  // Nor does the image mean move: the aggregate gates test bias, not efficiency.
  EXPECT_TRUE(gate_passed(report, "path-furnace", "image_mean"));
}

TEST_F(CheckFaults, LightPowerHalvedFailsConsistencyAndBias) {
  const CheckReport report = run_with(faults::Fault::LightPowerHalved, {"path", "whitted", "sppm"});
  EXPECT_FALSE(report.passed());
  EXPECT_FALSE(gate_passed(report, "path-furnace", "consistency"));
  EXPECT_FALSE(gate_passed(report, "path-cornell-box", "consistency"));
  EXPECT_FALSE(gate_passed(report, "sppm-cornell-box", "consistency"));
  EXPECT_FALSE(gate_passed(report, "whitted-cornell-box", "bias"));
  EXPECT_FALSE(gate_passed(report, "path-furnace", "image_mean"));
  EXPECT_FALSE(gate_passed(report, "sppm-cornell-box", "image_mean"));
  EXPECT_FALSE(gate_passed(report, "sppm-cornell-box", "block_means"));
}

}  // namespace
}  // namespace gibench
