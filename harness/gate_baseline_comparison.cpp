#include "harness/gate_baseline_comparison.h"

#include <fmt/format.h>

#include <cmath>

#include "common/counted.h"

namespace gibench {

double mean_relative_bias(const RgbImage& test, const RgbImage& reference) {
  double sum = 0.0;
  for (size_t i = 0; i < test.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c)
      sum += (test.pixels[i][c] - reference.pixels[i][c]) /
             (std::fabs(reference.pixels[i][c]) + kRelativeErrorEpsilon);
  return sum / (3.0 * static_cast<double>(test.pixels.size()));
}

namespace {

GateResult without_baseline(const char* gate, const SeedStatistic& now, const std::string& why) {
  GateResult result;
  result.gate = gate;
  result.passed = false;
  result.measured = fmt::format("{:.5g} over {}", now.mean(), counted(now.values.size(), "seed"));
  result.criterion = why + "; run gibench check --update-baselines";
  result.record = {{"now", now.to_json()}, {"baseline", nullptr}, {"reason", why}};
  return result;
}

}  // namespace

GateResult error_at_budget_gate(const SeedStatistic& now, const SeedStatistic* baseline,
                                const std::string& why, const ErrorAtBudgetGateSpec& spec) {
  if (!baseline) return without_baseline("error_at_budget", now, why);
  GateResult result;
  result.gate = "error_at_budget";
  const double se = difference_standard_error(now, *baseline);
  const double limit = baseline->mean() + spec.sigmas * se;
  const double excess = now.mean() - baseline->mean();
  result.passed = now.mean() <= limit;
  result.measured = fmt::format("{}@{} {:.5g} ({:+.2f} SE)", spec.metric, spec.samples, now.mean(),
                                se > 0.0 ? excess / se : 0.0);
  result.criterion =
      fmt::format("<= {:.5g} (baseline {:.5g} + {:g} SE)", limit, baseline->mean(), spec.sigmas);
  result.record = {{"samples", spec.samples}, {"metric", spec.metric},
                   {"now", now.to_json()},    {"baseline", baseline->to_json()},
                   {"standard_error", se},    {"limit", limit}};
  return result;
}

GateResult bias_gate(const SeedStatistic& now, const SeedStatistic* baseline,
                     const std::string& why, const BiasGateSpec& spec) {
  if (!baseline) return without_baseline("bias", now, why);
  GateResult result;
  result.gate = "bias";
  const double se = difference_standard_error(now, *baseline);
  const double half_width = std::max(spec.sigmas * se, spec.min_half_width);
  const double moved = now.mean() - baseline->mean();
  result.passed = std::fabs(moved) <= half_width;
  result.measured = fmt::format("mean relative bias {:+.3f}%", 100.0 * now.mean());
  result.criterion =
      fmt::format("{:+.4f}% +- {:.4f}%", 100.0 * baseline->mean(), 100.0 * half_width);
  result.record = {{"now", now.to_json()},
                   {"baseline", baseline->to_json()},
                   {"standard_error", se},
                   {"half_width", half_width}};
  return result;
}

}  // namespace gibench
