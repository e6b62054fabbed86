#include "harness/cell_watchdog.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "common/input_error.h"

namespace gibench {

namespace {

// The whole text as a finite number, or nothing ("3x", "", "nan" and "inf" are not).
std::optional<double> parse_finite_number(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::string seconds_text(double seconds) {
  return fmt::format("{:.3g} s", seconds);
}

}  // namespace

double parse_watchdog_factor(const std::string& text) {
  if (text == "off") return 0.0;
  const std::optional<double> value = parse_finite_number(text);
  if (!value || (*value != 0.0 && *value < kMinimumWatchdogFactor))
    throw InputError("--watchdog", text,
                     fmt::format("expected a factor of at least {:g} (the deadline is FACTOR × "
                                 "the cell's budget), or 0 or off for no deadline from the "
                                 "budget",
                                 kMinimumWatchdogFactor));
  return *value;
}

double parse_watchdog_seconds(const std::string& text) {
  const std::optional<double> value = parse_finite_number(text);
  if (!value || *value <= 0.0)
    throw InputError("--watchdog-seconds", text,
                     "expected a number of seconds above 0 (the longest any cell may run)");
  return *value;
}

std::optional<PassCost> pass_cost_of(const std::vector<nlohmann::json>& cells) {
  std::optional<PassCost> cost;
  for (const nlohmann::json& cell : cells) {
    if (!cell.is_object() || cell.value("status", "") != "ok") continue;
    const double passes = cell.value("passes", 0.0);
    if (!(passes > 0.0)) continue;
    const PassCost this_cell = {cell.value("prepare_seconds", 0.0),
                                cell.value("render_seconds", 0.0) / passes};
    if (!cost) cost = this_cell;
    cost->prepare_seconds = std::max(cost->prepare_seconds, this_cell.prepare_seconds);
    cost->seconds_per_pass = std::max(cost->seconds_per_pass, this_cell.seconds_per_pass);
  }
  return cost;
}

std::optional<CellDeadline> cell_deadline(const WatchdogPolicy& policy, const Budget& budget,
                                          const std::optional<PassCost>& observed) {
  std::optional<CellDeadline> deadline;
  if (policy.factor > 0.0) {
    const std::string factor = fmt::format("{:g} ×", policy.factor);
    if (budget.kind == Budget::Kind::Seconds) {
      deadline = CellDeadline{policy.factor * budget.seconds,
                              fmt::format("{} the {} budget", factor, budget.label())};
    } else if (observed) {
      const double estimate = observed->prepare_seconds +
                              static_cast<double>(budget.samples) * observed->seconds_per_pass;
      deadline = CellDeadline{
          policy.factor * estimate,
          fmt::format("{} the {} that {} should take, from the finished cells of this scene "
                      "and variant",
                      factor, seconds_text(estimate), budget.label())};
    }
    if (deadline && deadline->seconds < kWatchdogMinimumSeconds) {
      deadline->seconds = kWatchdogMinimumSeconds;
      deadline->rule += fmt::format(", raised to the {:g} s minimum", kWatchdogMinimumSeconds);
    }
  }
  if (policy.cap_seconds && (!deadline || *policy.cap_seconds < deadline->seconds))
    deadline = CellDeadline{*policy.cap_seconds,
                            fmt::format("the --watchdog-seconds {:g} cap", *policy.cap_seconds)};
  return deadline;
}

std::string watchdog_reason(const CellDeadline& deadline, double elapsed_seconds) {
  return fmt::format("watchdog: killed after {:.1f} s ({})", elapsed_seconds, deadline.rule);
}

}  // namespace gibench
