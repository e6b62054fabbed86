// Gate 2, convergence rate (docs/testing.md, "Convergence rates").
//
// Monte Carlo: E[(m − r)²] = Var[m] + Var[r] + bias², and only Var[m] (∝ 1/n for an unbiased
// estimator) should set the slope, so the reference's own variance is taken out per pixel
// before averaging: e(n) = mean over pixels and channels of ((m − r)² − v_r) / (r² + ε), the
// relMSE of common/metrics.h with the reference noise removed. The slope of log e against
// log n is fitted by least squares over the checkpoints, e averaged over the seeds first.
// Radiosity (not a sampler): its residual — the unshot power — must fall every pass.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "common/metrics.h"
#include "harness/check_gate.h"
#include "harness/check_suite.h"

namespace gibench {

double noise_corrected_rel_mse(const RgbImage& test, const RgbImage& reference_mean,
                               const RgbImage& reference_variance_of_mean);

// Least-squares slope of log(value) against log(samples); NaN when a value is not positive
// or fewer than two points are given.
double log_log_slope(const std::vector<std::pair<uint64_t, double>>& points);

// `points`: (passes, seed-averaged noise-corrected relMSE) at each checkpoint in the range.
GateResult convergence_slope_gate(const std::vector<std::pair<uint64_t, double>>& points,
                                  const ConvergenceGateSpec& spec);

// `histories`: per seed, the relative residual after every pass. Passes when each falls
// strictly at every pass until the solver has converged (relative residual at most
// `converged_at`, its convergence_threshold; it then stops shooting and the residual stays)
// and ends below where it started.
GateResult falling_residual_gate(const std::vector<std::vector<double>>& histories,
                                 double converged_at);

}  // namespace gibench
