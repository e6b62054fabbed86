// Time budgets (harness/time_budget.h) and the render session that keeps them
// (harness/render_session.h): the stopping rule against simulated pass times (exact, no
// clock), the classification of a finished run, the session's checkpoints with a counting
// algorithm, and a tiny matrix whose recorded times must obey the budgets it was given.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <functional>
#include <random>

#include "harness/interrupt.h"
#include "harness/matrix_runner.h"
#include "harness/progress_meter.h"
#include "harness/render_session.h"
#include "harness/time_budget.h"
#include "scene_builders.h"

namespace gibench {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A render driven by TimeBudgetRule on simulated time: prepare costs `prepare` seconds and
// pass i (0-based) `pass_seconds(i)`. The error falls as 1/passes, the curve of an unbiased
// Monte Carlo estimator.
struct SimulatedRun {
  double cost = 0.0;
  uint64_t passes = 0;
  size_t calls = 0;
  std::vector<BudgetCheckpoint> curve;
};

SimulatedRun simulate(double budget, double prepare,
                      const std::function<double(uint64_t)>& pass_seconds) {
  const TimeBudgetRule rule(budget);
  SimulatedRun run;
  run.cost = prepare;
  TimeBudgetRule::History history;
  history.cost_seconds = prepare;
  while (const uint64_t step = rule.next_passes(history)) {
    double seconds = 0.0;
    for (uint64_t i = 0; i < step; ++i) seconds += pass_seconds(run.passes + i);
    run.cost += seconds;
    run.passes += step;
    history = {run.cost, history.render_seconds + seconds, run.passes, seconds, step};
    ++run.calls;
    run.curve.push_back({static_cast<double>(run.passes),
                         run.cost,
                         {{"rel_mse", 1.0 / static_cast<double>(run.passes)}}});
    if (run.calls > 10000) break;  // a rule that never stops fails below
  }
  return run;
}

TEST(TimeBudgetRule, FinePassesEndWithinTheTolerance) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> jitter(0.5, 1.5);  // ±50% per pass
  for (double budget : {0.05, 0.5, 2.0, 30.0})
    for (double pass : {1e-5, 1e-3, 1e-2})
      for (double prepare_share : {0.0, 0.3, 0.9}) {
        if (pass > 0.02 * budget) continue;  // coarse: the next test
        const SimulatedRun run = simulate(budget, prepare_share * budget,
                                          [&](uint64_t) { return pass * jitter(random); });
        SCOPED_TRACE(::testing::Message() << "budget " << budget << " pass " << pass
                                          << " prepare share " << prepare_share);
        EXPECT_NEAR(run.cost / budget, 1.0, kTimeBudgetTolerance);
        EXPECT_LE(run.calls, 40u);  // passes are batched, not one call per pass
        const TimeBudgetOutcome outcome = classify_time_budget(run.curve, budget);
        EXPECT_EQ(outcome.status, TimeBudgetOutcome::Status::WithinTolerance);
        EXPECT_EQ(outcome.at_budget.passes, static_cast<double>(run.passes));
      }
}

TEST(TimeBudgetRule, SlowDownDuringTheRunIsCaughtByTheNextCall) {
  // Passes become ten times slower a third of the way in (another process takes the cores).
  const double budget = 1.0;
  const SimulatedRun run = simulate(budget, 0.1, [](uint64_t i) { return i < 300 ? 1e-3 : 1e-2; });
  const TimeBudgetOutcome outcome = classify_time_budget(run.curve, budget);
  EXPECT_NE(outcome.status, TimeBudgetOutcome::Status::OverBudget);
  EXPECT_GE(run.cost, budget * (1.0 - kTimeBudgetTolerance));  // never stops short
  if (outcome.status == TimeBudgetOutcome::Status::Interpolated) {
    EXPECT_LE(run.curve[outcome.before].total_seconds, budget);
    EXPECT_GE(run.curve[outcome.after].total_seconds, budget);
  }
}

TEST(TimeBudgetRule, CoarsePassesCrossTheBudgetAndAreInterpolated) {
  // 0.2 s passes against 0.5 s: stopping at 0.4 s would be 20% short, so the run goes on to
  // 0.6 s and the error at exactly 0.5 s comes from the checkpoints at 0.4 and 0.6 s.
  const SimulatedRun run = simulate(0.5, 0.0, [](uint64_t) { return 0.2; });
  EXPECT_EQ(run.passes, 3u);
  const TimeBudgetOutcome outcome = classify_time_budget(run.curve, 0.5);
  ASSERT_EQ(outcome.status, TimeBudgetOutcome::Status::Interpolated);
  EXPECT_NEAR(outcome.cost_seconds, 0.6, 1e-12);
  EXPECT_NEAR(run.curve[outcome.before].total_seconds, 0.4, 1e-12);
  EXPECT_NEAR(run.curve[outcome.after].total_seconds, 0.6, 1e-12);
  EXPECT_DOUBLE_EQ(outcome.at_budget.total_seconds, 0.5);
  // rel_mse = 0.2/t exactly on this curve (passes = t/0.2): a power law, interpolated exactly.
  EXPECT_NEAR(outcome.at_budget.metrics["rel_mse"].get<double>(), 0.2 / 0.5, 1e-12);
  EXPECT_GT(outcome.at_budget.passes, 2.0);
  EXPECT_LT(outcome.at_budget.passes, 3.0);
}

TEST(TimeBudgetRule, PrepareAloneOverTheBudgetHasNoErrorAtTheBudget) {
  const SimulatedRun run = simulate(0.5, 0.6, [](uint64_t) { return 0.01; });
  EXPECT_EQ(run.passes, 1u);  // one pass for an image, then stop
  const TimeBudgetOutcome outcome = classify_time_budget(run.curve, 0.5);
  EXPECT_EQ(outcome.status, TimeBudgetOutcome::Status::OverBudget);
  EXPECT_NEAR(outcome.minimum_cost_seconds, 0.61, 1e-12);
}

TEST(TimeBudgetRule, PassCloserThanHalfOfItselfEndsTheRun) {
  const TimeBudgetRule rule(1.0);
  // {cost, render seconds, passes, last call seconds, last call passes}
  EXPECT_EQ(rule.next_passes({0.0, 0.0, 0, 0.0, 0}), 1u);        // a first pass to measure the rate
  EXPECT_EQ(rule.next_passes({0.992, 0.992, 50, 0.02, 1}), 0u);  // 0.8% short, a pass: 1.2% over
  EXPECT_EQ(rule.next_passes({0.97, 0.97, 50, 0.02, 1}), 1u);    // 3% short, a pass: 1% over
  EXPECT_EQ(rule.next_passes({0.5, 0.5, 500, 0.1, 100}), 250u);  // half of the 500 that fit
  EXPECT_EQ(rule.next_passes({0.5, 0.5, 1000, 0.2, 100}), 125u);  // the slower rate counts
  EXPECT_EQ(rule.next_passes({0.1, 0.001, 1, 0.001, 1}), 2u);     // at most twice the passes
  EXPECT_EQ(rule.next_passes({1.0, 1.0, 1000, 0.001, 1}), 0u);
  EXPECT_THROW(TimeBudgetRule(0.0), std::invalid_argument);
}

TEST(TimeBudgetOutcome, StoppingShortWithoutABracketIsAnError) {
  const std::vector<BudgetCheckpoint> curve = {{1, 0.1, {{"rel_mse", 1.0}}},
                                               {2, 0.2, {{"rel_mse", 0.5}}}};
  EXPECT_THROW(classify_time_budget(curve, 1.0), std::logic_error);
  EXPECT_THROW(classify_time_budget({}, 1.0), std::invalid_argument);
}

TEST(TimeBudgetOutcome, InterpolationIsLogLogForPositiveMetricsAndLinearOtherwise) {
  const BudgetCheckpoint a{4, 1.0, {{"rel_mse", 1.0}, {"ssim", 0.5}, {"bias", -0.2}}};
  const BudgetCheckpoint b{16, 4.0, {{"rel_mse", 0.25}, {"ssim", 0.9}, {"bias", 0.2}}};
  const BudgetCheckpoint mid = interpolate_checkpoint(a, b, 2.0);
  EXPECT_NEAR(mid.metrics["rel_mse"].get<double>(), 0.5, 1e-12);                // power law t^-1
  EXPECT_NEAR(mid.metrics["ssim"].get<double>(), std::sqrt(0.5 * 0.9), 1e-12);  // log-log
  EXPECT_NEAR(mid.metrics["bias"].get<double>(), 0.0, 1e-12);  // not positive: linear in log t
  EXPECT_NEAR(mid.passes, 10.0, 1e-12);                        // halfway in log time
}

// A counting algorithm: every pass adds one sample of value 1 to every pixel, and takes
// `pass_seconds` of busy wall time.
class CountingAlgorithm : public Algorithm {
 public:
  explicit CountingAlgorithm(double pass_seconds, std::vector<int>* calls)
      : pass_seconds_(pass_seconds), calls_(calls) {}
  void prepare(const SceneView&, const Settings&, uint64_t) override {}
  void advance(Film& film, int passes) override {
    calls_->push_back(passes);
    const auto until =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(pass_seconds_ * passes);
    for (int y = 0; y < film.height(); ++y)
      for (int x = 0; x < film.width(); ++x)
        for (int p = 0; p < passes; ++p) film.add_sample(x, y, Color(1.0f));
    while (std::chrono::steady_clock::now() < until) {
    }
  }
  nlohmann::json stats() const override { return {{"calls", calls_->size()}}; }

 private:
  double pass_seconds_;
  std::vector<int>* calls_;
};

class RenderSessionTest : public ::testing::Test {
 protected:
  RenderSessionTest() {
    const uint32_t white = testing::add_material(scene_, MaterialKind::Diffuse, Color(0.5f));
    scene_.shapes.push_back(testing::make_sphere(vec3(0.0f), 1.0f, white));
    scene_.camera = testing::make_camera(vec3(0.0f), vec3(0.0f, 0.0f, 1.0f), 60.0f, 4, 3);
    view_ = std::make_unique<SceneView>(scene_);
  }

  std::vector<uint64_t> run(const Budget& budget, const CheckpointSchedule& schedule,
                            double pass_seconds = 0.0) {
    RenderSession session(*view_, std::make_unique<CountingAlgorithm>(pass_seconds, &calls_), 1);
    session.prepare(Settings{}, 1);
    std::vector<uint64_t> checkpoints;
    session.run(budget, schedule, [&](const RenderProgress& progress, const Film& film) {
      checkpoints.push_back(progress.passes);
      EXPECT_EQ(film.pixel(0, 0).samples, progress.passes);  // the film is current
    });
    progress_ = session.progress();
    EXPECT_EQ(session.film().total_samples(), 12u * progress_.passes);
    return checkpoints;
  }

  // 1000 passes under a progress meter that writes to `log`, shown or hidden
  // (--no-progress); the meter is closed on return.
  void run_with_meter(std::FILE* log, bool shown) {
    ProgressMeter meter("box", "pass", "passes", log, false, shown);
    RenderSession session(*view_, std::make_unique<CountingAlgorithm>(0.0, &calls_), 1);
    session.show_progress(&meter);
    session.prepare(Settings{}, 1);
    session.run(Budget::of_samples(1000), CheckpointSchedule::final_only());
    progress_ = session.progress();
    EXPECT_EQ(session.film().total_samples(), 12u * progress_.passes);
  }

  Scene scene_;
  std::unique_ptr<SceneView> view_;
  std::vector<int> calls_;
  RenderProgress progress_;
};

TEST_F(RenderSessionTest, SampleBudgetEndsExactlyOnItsCount) {
  EXPECT_EQ(run(Budget::of_samples(10), CheckpointSchedule::doubling()),
            (std::vector<uint64_t>{1, 2, 4, 8, 10}));
  EXPECT_EQ(calls_, (std::vector<int>{1, 1, 2, 4, 2}));
  EXPECT_EQ(progress_.advance_calls, 5u);
  calls_.clear();
  EXPECT_EQ(run(Budget::of_samples(10), CheckpointSchedule::at({3, 5, 16})),
            (std::vector<uint64_t>{3, 5, 10}));
  calls_.clear();
  EXPECT_EQ(run(Budget::of_samples(10), CheckpointSchedule::final_only()),
            (std::vector<uint64_t>{10}));
  EXPECT_EQ(calls_, (std::vector<int>{10}));  // one call: nothing to look at in between
}

TEST_F(RenderSessionTest, TimeBudgetIsNeverCutShortAndCountsPrepare) {
  // Busy passes of 2 ms against 0.2 s. The upper side depends on the machine's load (a
  // descheduled pass overshoots, and the matrix then interpolates); the rule itself never
  // stops more than the tolerance short.
  const std::vector<uint64_t> checkpoints =
      run(Budget::of_seconds(0.2), CheckpointSchedule::doubling(), 2e-3);
  EXPECT_GE(progress_.total_seconds(), 0.2 * (1.0 - kTimeBudgetTolerance));
  EXPECT_LT(progress_.advance_calls, 20u);
  EXPECT_EQ(checkpoints.back(), progress_.passes);
  EXPECT_EQ(checkpoints.size(), progress_.advance_calls);  // one after every call
}

// Ctrl-C (harness/interrupt.h) is seen between advance calls: the call in progress ends, no
// other starts, and Interrupted reaches the caller.
TEST_F(RenderSessionTest, InterruptStopsTheRunBetweenCalls) {
  RenderSession session(*view_, std::make_unique<CountingAlgorithm>(0.0, &calls_), 1);
  session.prepare(Settings{}, 1);
  EXPECT_THROW(session.run(Budget::of_samples(100), CheckpointSchedule::doubling(),
                           [](const RenderProgress& progress, const Film&) {
                             if (progress.passes == 2) set_interrupt_requested(true);
                           }),
               Interrupted);
  set_interrupt_requested(false);
  EXPECT_EQ(calls_, (std::vector<int>{1, 1}));
  // Before prepare, too: nothing is prepared.
  set_interrupt_requested(true);
  RenderSession second(*view_, std::make_unique<CountingAlgorithm>(0.0, &calls_), 1);
  EXPECT_THROW(second.prepare(Settings{}, 1), Interrupted);
  set_interrupt_requested(false);
}

// Shown on a meter, a sample budget runs in calls of at most 1% of its passes (each
// reported), to the same count; without one, in one call.
TEST_F(RenderSessionTest, ShownOnAMeterCallsAreShortAndReported) {
  std::FILE* log = std::tmpfile();
  ASSERT_NE(log, nullptr);
  run_with_meter(log, true);
  EXPECT_EQ(progress_.passes, 1000u);
  EXPECT_EQ(calls_.front(), 1);
  EXPECT_GE(calls_.size(), 100u);
  for (const int passes : calls_) EXPECT_LE(passes, 10);
  std::rewind(log);
  std::string text;
  for (int c = std::fgetc(log); c != EOF; c = std::fgetc(log)) text += static_cast<char>(c);
  std::fclose(log);
  EXPECT_NE(text.find("box: prepare ..."), std::string::npos) << text;
  EXPECT_NE(text.find("box: 50% ("), std::string::npos) << text;
  EXPECT_NE(text.find("box: done, 1000 passes"), std::string::npos) << text;
}

// A meter that is not shown (--no-progress) splits nothing: each call costs what an algorithm
// does once per call (MLT writes its chains to the film), which would count in the render
// time of benchmark runs.
TEST_F(RenderSessionTest, HiddenMeterLeavesOneCall) {
  std::FILE* log = std::tmpfile();
  ASSERT_NE(log, nullptr);
  run_with_meter(log, false);
  EXPECT_EQ(progress_.passes, 1000u);
  EXPECT_EQ(progress_.advance_calls, 1u);
  std::fclose(log);
  EXPECT_EQ(calls_, std::vector<int>{1000});
}

// The default matrix's cells must keep their time budgets; here a tiny one that runs in
// seconds checks what every cell record says about it.
TEST(MatrixTimeBudgets, RecordedCostsObeyTheBudgets) {
  const fs::path root =
      fs::temp_directory_path() / ("gibench_test_budgets_" + std::to_string(getpid()));
  fs::remove_all(root);
  const json j = {{"format", 1},
                  {"scenes", {std::string(GIBENCH_SCENES_DIR) + "/furnace.json"}},
                  {"resolution", {8, 8}},
                  {"algorithms",
                   {{{"name", "path"}}, {{"name", "radiosity"}, {"settings", {{"patches", 64}}}}}},
                  {"budgets", {{{"samples", 3}}, {{"seconds", 0.15}}, {{"seconds", 0.3}}}},
                  {"seeds", {1}},
                  {"reference", {{"samples", 16}}}};
  MatrixOptions options;
  options.out = root / "out";
  options.store = root / "store";
  run_matrix(parse_matrix_config(j, "budgets.json", root), options);
  const json results = json::parse(std::ifstream(root / "out" / "results.json"));
  size_t timed = 0;
  for (const json& cell : results["cells"]) {
    SCOPED_TRACE(cell["id"].get<std::string>());
    ASSERT_EQ(cell["status"], "ok");
    const json& outcome = cell["budget_outcome"];
    const double cost = cell["cost_seconds"].get<double>();
    EXPECT_DOUBLE_EQ(cost,
                     cell["prepare_seconds"].get<double>() + cell["render_seconds"].get<double>());
    EXPECT_DOUBLE_EQ(cell["checkpoints"].back()["total_seconds"].get<double>(), cost);
    if (outcome["kind"] == "samples") {
      EXPECT_EQ(outcome["status"], "exact");
      EXPECT_EQ(cell["passes"], 3);
      EXPECT_EQ(cell["at_budget"]["metrics"], cell["final_metrics"]);
      continue;
    }
    ++timed;
    const double budget = cell["budget"]["seconds"].get<double>();
    EXPECT_DOUBLE_EQ(outcome["budget_seconds"].get<double>(), budget);
    EXPECT_DOUBLE_EQ(outcome["ratio"].get<double>(), cost / budget);
    EXPECT_GE(cost, budget * (1.0 - kTimeBudgetTolerance));  // never stopped short
    const std::string status = outcome["status"];
    if (status == "within_tolerance") {
      EXPECT_LE(cost, budget * (1.0 + kTimeBudgetTolerance));
      EXPECT_EQ(cell["at_budget"]["method"], "final");
      EXPECT_EQ(cell["at_budget"]["metrics"], cell["final_metrics"]);
    } else {
      // A pass slower than the tolerance (a loaded machine): the error at the budget sits
      // between the two checkpoints around it.
      ASSERT_EQ(status, "interpolated");
      const json& between = cell["at_budget"]["between_checkpoints"];
      EXPECT_LE(cell["checkpoints"][between[0].get<size_t>()]["total_seconds"].get<double>(),
                budget);
      EXPECT_GE(cell["checkpoints"][between[1].get<size_t>()]["total_seconds"].get<double>(),
                budget);
      EXPECT_DOUBLE_EQ(cell["at_budget"]["seconds"].get<double>(), budget);
    }
  }
  EXPECT_EQ(timed, 4u);
  fs::remove_all(root);
}

}  // namespace
}  // namespace gibench
