// A time budget is a promise about a render's whole cost: prepare plus every `advance` call
// (docs/design.md, "Measuring honestly"). Two pieces keep it, one for each side of the
// render:
//
// - TimeBudgetRule sizes each `advance` call from the rate measured on the calls before it,
//   so that the cost ends within the tolerance (5%) of the budget. When one pass is too
//   coarse to stop that close, it lets the run cross the budget by one pass, so that the
//   checkpoints bracket the budget.
// - classify_time_budget reads the checkpoints afterwards: the cost landed within the
//   tolerance (the final image is the image at the budget), or the error at exactly the
//   budget is interpolated on the log-log checkpoint curve between the two checkpoints
//   around it, or even prepare plus one pass costs more than the budget and the cell has no
//   error at the budget at all.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace gibench {

inline constexpr double kTimeBudgetTolerance = 0.05;

class TimeBudgetRule {
 public:
  explicit TimeBudgetRule(double budget_seconds, double tolerance = kTimeBudgetTolerance);

  // What the render has done so far.
  struct History {
    double cost_seconds = 0.0;    // prepare + render
    double render_seconds = 0.0;  // every advance call
    uint64_t passes = 0;
    double last_call_seconds = 0.0;
    uint64_t last_call_passes = 0;
  };

  // Passes for the next `advance` call, or 0 to stop. The time of a pass is predicted by the
  // slower of the latest call's rate (which sees a machine that got busier) and the mean rate
  // so far (which one short, lucky call cannot fool), and a call may at most double the
  // passes done, so every prediction rests on at least half as many passes as it commits.
  uint64_t next_passes(const History& history) const;

  double budget_seconds() const { return budget_; }
  double tolerance() const { return tolerance_; }

 private:
  double budget_, tolerance_;
};

// One point of a render's error curve, as the matrix records it.
struct BudgetCheckpoint {
  double passes = 0.0;
  double total_seconds = 0.0;  // prepare + render up to this checkpoint
  nlohmann::json metrics;      // name → value (metrics_json in the matrix runner)
};

struct TimeBudgetOutcome {
  enum class Status { WithinTolerance, Interpolated, OverBudget } status = Status::OverBudget;
  double budget_seconds = 0.0, cost_seconds = 0.0, minimum_cost_seconds = 0.0;
  // The error at the budget (status != OverBudget): the final checkpoint, or the log-log
  // interpolation at exactly the budget between checkpoints `before` and `after`.
  BudgetCheckpoint at_budget;
  size_t before = 0, after = 0;
  double ratio() const { return cost_seconds / budget_seconds; }
};

std::string time_budget_status_name(TimeBudgetOutcome::Status status);

// Checkpoints in order of time, the last one the final image. Throws std::invalid_argument
// when there are none.
TimeBudgetOutcome classify_time_budget(const std::vector<BudgetCheckpoint>& checkpoints,
                                       double budget_seconds,
                                       double tolerance = kTimeBudgetTolerance);

// The checkpoint curve at `seconds` between a and b (a.total_seconds ≤ seconds ≤
// b.total_seconds): every metric positive at both ends log-linearly in log time (a power law
// e ∝ t^s through both points, as the error of a converging estimator is), any other one
// and the passes linearly in log time.
BudgetCheckpoint interpolate_checkpoint(const BudgetCheckpoint& a, const BudgetCheckpoint& b,
                                        double seconds);

}  // namespace gibench
