#include "harness/time_budget.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gibench {

using nlohmann::json;

namespace {

// Passes of one call are capped by what Algorithm::advance takes (an int), far above any
// budget's needs.
constexpr double kMaxPassesPerCall = 1 << 30;

// The share of the remaining time a call of several passes aims at. Per-pass times scatter
// and drift (shared machines, caches, solver passes whose cost grows or shrinks with the pass
// count), and an overshoot cannot be taken back, while a shortfall is topped up by the next,
// smaller call. Aiming at half of what is left, a call may run twice as slow as predicted and
// still end on the budget; the price is a few more calls (about log2(1 / tolerance)).
constexpr double kAimFraction = 0.5;

}  // namespace

TimeBudgetRule::TimeBudgetRule(double budget_seconds, double tolerance)
    : budget_(budget_seconds), tolerance_(tolerance) {
  if (!(budget_seconds > 0.0) || !(tolerance >= 0.0))
    throw std::invalid_argument("a time budget needs seconds > 0 and a tolerance >= 0");
}

uint64_t TimeBudgetRule::next_passes(const History& history) const {
  if (history.passes == 0 || history.last_call_passes == 0) return 1;  // a pass for the rate
  const double remaining = budget_ - history.cost_seconds;
  if (!(remaining > 0.0)) return 0;
  const double seconds_per_pass =
      std::max({history.last_call_seconds / static_cast<double>(history.last_call_passes),
                history.render_seconds / static_cast<double>(history.passes), 1e-9});
  // Stop when one more pass would end farther from the budget than stopping now does, and
  // stopping now is within the tolerance. A pass so coarse that stopping now would be short
  // by more than the tolerance is still run: the run then crosses the budget, and the
  // checkpoints on either side of it give the error at the budget (classify_time_budget).
  if (remaining <= std::min(0.5 * seconds_per_pass, tolerance_ * budget_)) return 0;
  const double fitting = remaining / seconds_per_pass;
  if (fitting < 2.0) return 1;
  const double passes = std::min({std::floor(kAimFraction * fitting),
                                  2.0 * static_cast<double>(history.passes), kMaxPassesPerCall});
  return static_cast<uint64_t>(passes);
}

std::string time_budget_status_name(TimeBudgetOutcome::Status status) {
  switch (status) {
    case TimeBudgetOutcome::Status::WithinTolerance:
      return "within_tolerance";
    case TimeBudgetOutcome::Status::Interpolated:
      return "interpolated";
    case TimeBudgetOutcome::Status::OverBudget:
      return "over_budget";
  }
  return "over_budget";
}

BudgetCheckpoint interpolate_checkpoint(const BudgetCheckpoint& a, const BudgetCheckpoint& b,
                                        double seconds) {
  const bool log_time = a.total_seconds > 0.0 && b.total_seconds > a.total_seconds;
  double f = 1.0;
  if (log_time) {
    f = (std::log(seconds) - std::log(a.total_seconds)) /
        (std::log(b.total_seconds) - std::log(a.total_seconds));
  } else if (b.total_seconds > a.total_seconds) {
    f = (seconds - a.total_seconds) / (b.total_seconds - a.total_seconds);
  }
  f = std::clamp(f, 0.0, 1.0);
  BudgetCheckpoint out;
  out.total_seconds = seconds;
  out.passes = a.passes + f * (b.passes - a.passes);
  out.metrics = json::object();
  for (const auto& [name, value] : a.metrics.items()) {
    const auto other = b.metrics.find(name);
    if (!value.is_number() || other == b.metrics.end() || !other->is_number()) continue;
    const double va = value.get<double>(), vb = other->get<double>();
    out.metrics[name] = va > 0.0 && vb > 0.0
                            ? std::exp(std::log(va) + f * (std::log(vb) - std::log(va)))
                            : va + f * (vb - va);
  }
  return out;
}

TimeBudgetOutcome classify_time_budget(const std::vector<BudgetCheckpoint>& checkpoints,
                                       double budget_seconds, double tolerance) {
  if (checkpoints.empty()) throw std::invalid_argument("a time-budget run without checkpoints");
  TimeBudgetOutcome out;
  out.budget_seconds = budget_seconds;
  out.cost_seconds = checkpoints.back().total_seconds;
  out.minimum_cost_seconds = checkpoints.front().total_seconds;
  const size_t last = checkpoints.size() - 1;
  if (std::fabs(out.cost_seconds / budget_seconds - 1.0) <= tolerance) {
    out.status = TimeBudgetOutcome::Status::WithinTolerance;
    out.at_budget = checkpoints.back();
    out.before = out.after = last;
    return out;
  }
  if (out.minimum_cost_seconds > budget_seconds * (1.0 + tolerance)) {
    out.status = TimeBudgetOutcome::Status::OverBudget;
    return out;
  }
  for (size_t i = 0; i + 1 < checkpoints.size(); ++i) {
    if (checkpoints[i].total_seconds <= budget_seconds &&
        budget_seconds <= checkpoints[i + 1].total_seconds) {
      out.status = TimeBudgetOutcome::Status::Interpolated;
      out.before = i;
      out.after = i + 1;
      out.at_budget = interpolate_checkpoint(checkpoints[i], checkpoints[i + 1], budget_seconds);
      return out;
    }
  }
  // TimeBudgetRule never stops short of the tolerance band, so this is a broken run.
  throw std::logic_error("the render stopped at " + std::to_string(out.cost_seconds) +
                         " s, short of its " + std::to_string(budget_seconds) +
                         " s budget, with no checkpoint beyond it");
}

}  // namespace gibench
