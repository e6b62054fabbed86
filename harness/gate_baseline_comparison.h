// Gates 3 and 4: a statistic measured over the seeds, compared with its stored baseline.
//
// Gate 3, error at budget: the mean error (`metric`, default the trimmed relMSE of
// common/metrics.h) after a fixed number of passes may not exceed the
// baseline's by more than `sigmas` standard errors of the difference of the two means,
// sqrt(s_now²/K_now + s_base²/K_base) — one-sided: an algorithm that converges more slowly
// fails here even when it is still unbiased, one that improves passes (and --update-baselines
// records it).
// Gate 4, bias (biased algorithms): the mean relative bias, mean over pixels and channels of
// (m − r) / (|r| + ε) with ε = 1e-2 as in common/metrics.h, may move from the baseline by at
// most max(sigmas · standard error, min_half_width) either way — the floor keeps a
// noiseless estimator (zero spread) from failing on rounding. Relative per pixel, not the
// image's total: in a box with a visible emitter the few emitter pixels (and how the jitter
// covers their edges) would otherwise set both the statistic and its spread.
#pragma once

#include <string>

#include "common/metrics.h"
#include "harness/check_baselines.h"
#include "harness/check_gate.h"
#include "harness/check_suite.h"

namespace gibench {

// The mean relative bias of one image against the reference.
double mean_relative_bias(const RgbImage& test, const RgbImage& reference);

// `baseline` null: no usable baseline (`why` says why: none stored, or stale); the gate fails.
GateResult error_at_budget_gate(const SeedStatistic& now, const SeedStatistic* baseline,
                                const std::string& why, const ErrorAtBudgetGateSpec& spec);
GateResult bias_gate(const SeedStatistic& now, const SeedStatistic* baseline,
                     const std::string& why, const BiasGateSpec& spec);

}  // namespace gibench
