// The matrix's per-cell watchdog (docs/results-schema.md, "The watchdog"): how long a cell may
// run before it is killed and recorded as failed. A render that never returns (such as the
// Embree packet-query hang in docs/performance.md) would otherwise stop a whole matrix run or
// Slurm task until someone notices.
//
// This file is the policy only (which deadline a cell gets, and how the verdict reads);
// harness/child_process.h runs and kills the process.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "harness/budget.h"

namespace gibench {

// `gibench matrix` runs with this factor unless told otherwise: far above what any honest
// cell needs (a time budget ends within 5% of its seconds, or one pass past them), so it only
// ever stops cells that hang or run away.
inline constexpr double kDefaultWatchdogFactor = 10.0;
// A smaller factor would kill cells that the time-budget rule lets run one coarse pass past
// the budget (harness/time_budget.h).
inline constexpr double kMinimumWatchdogFactor = 2.0;
// No deadline from a factor is shorter than this: the cell's untimed work (scene load and BVH
// build, reading the reference, checkpoint metrics, writing the images) does not shrink with
// the budget.
inline constexpr double kWatchdogMinimumSeconds = 2.0;
// A cell's deadline runs from when the cell process says it has started the cell; until then
// (for a new cell process, its start: 0.5 s of dynamic loading, docs/performance.md) this
// bound applies instead, so that a cell process that hangs before it takes the cell is
// stopped too, and a slow start on a loaded machine does not eat into a cell's deadline.
inline constexpr double kWatchdogStartSeconds = 30.0;
// After SIGTERM, the cell's process group has this long to go before SIGKILL.
inline constexpr double kWatchdogGraceSeconds = 2.0;

struct WatchdogPolicy {
  double factor = 0.0;                // × the cell's budget; 0: no deadline from the budget
  std::optional<double> cap_seconds;  // --watchdog-seconds: no cell runs longer, any budget
  // With the watchdog on, the computed cells run in a child process (one for many cells; a new
  // one after a kill or a crash).
  bool enabled() const { return factor > 0.0 || cap_seconds.has_value(); }
};

// `--watchdog FACTOR`: "0" or "off", or a number of at least kMinimumWatchdogFactor.
// `--watchdog-seconds S`: a finite number of seconds above 0. Anything else is an InputError
// naming the option and what it expects.
double parse_watchdog_factor(const std::string& text);
double parse_watchdog_seconds(const std::string& text);

// What passes cost on a scene and variant, from the cells of them that already finished:
// the estimate that gives a sample-budget cell its deadline.
struct PassCost {
  double prepare_seconds = 0.0;
  double seconds_per_pass = 0.0;
};
// The costliest per pass among the ok records in `cells` (cell.json objects), or nothing
// when none ran a pass.
std::optional<PassCost> pass_cost_of(const std::vector<nlohmann::json>& cells);

struct CellDeadline {
  double seconds = 0.0;
  std::string rule;  // how it was set: "10 × the 3 s budget"
};

// The deadline of a cell with `budget`: `factor` × the budget's seconds for a time budget,
// × the cost `observed` predicts for a sample budget, never under kWatchdogMinimumSeconds;
// and never over the cap. Nothing when neither applies (a sample budget with no estimate
// and no cap): the cell still runs in the child process, so a crash is recorded, but nothing
// stops it.
std::optional<CellDeadline> cell_deadline(const WatchdogPolicy& policy, const Budget& budget,
                                          const std::optional<PassCost>& observed);

// The failed cell's `reason`: "watchdog: killed after 31.0 s (10 × the 3 s budget)".
std::string watchdog_reason(const CellDeadline& deadline, double elapsed_seconds);

}  // namespace gibench
