#include "harness/gate_convergence.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>

namespace gibench {

double noise_corrected_rel_mse(const RgbImage& test, const RgbImage& reference_mean,
                               const RgbImage& reference_variance_of_mean) {
  double sum = 0.0;
  for (size_t i = 0; i < test.pixels.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      const double r = reference_mean.pixels[i][c];
      const double d = test.pixels[i][c] - r;
      sum += (d * d - reference_variance_of_mean.pixels[i][c]) / (r * r + kRelativeErrorEpsilon);
    }
  }
  return sum / (3.0 * static_cast<double>(test.pixels.size()));
}

double log_log_slope(const std::vector<std::pair<uint64_t, double>>& points) {
  if (points.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  double sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0;
  for (const auto& [n, value] : points) {
    if (!(value > 0.0)) return std::numeric_limits<double>::quiet_NaN();
    const double x = std::log(static_cast<double>(n)), y = std::log(value);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double k = static_cast<double>(points.size());
  return (k * sxy - sx * sy) / (k * sxx - sx * sx);
}

GateResult convergence_slope_gate(const std::vector<std::pair<uint64_t, double>>& points,
                                  const ConvergenceGateSpec& spec) {
  GateResult result;
  result.gate = "convergence";
  const double slope = log_log_slope(points);
  result.passed = std::isfinite(slope) && slope >= spec.slope_min && slope <= spec.slope_max;
  result.measured = std::isfinite(slope) ? fmt::format("slope {:.3f} over {}..{} passes", slope,
                                                       points.front().first, points.back().first)
                                         : "no slope (an error at or below the reference's noise)";
  result.criterion = fmt::format("in [{:.2f}, {:.2f}]", spec.slope_min, spec.slope_max);
  nlohmann::json curve = nlohmann::json::array();
  for (const auto& [n, value] : points) curve.push_back({{"passes", n}, {"rel_mse", value}});
  result.record = {{"kind", "mse_slope"},
                   {"slope", std::isfinite(slope) ? nlohmann::json(slope) : nlohmann::json()},
                   {"band", {spec.slope_min, spec.slope_max}},
                   {"curve", curve}};
  return result;
}

GateResult falling_residual_gate(const std::vector<std::vector<double>>& histories,
                                 double converged_at) {
  GateResult result;
  result.gate = "convergence";
  result.passed = !histories.empty();
  std::string first_failure;
  double worst_final = 0.0;
  for (size_t s = 0; s < histories.size(); ++s) {
    const std::vector<double>& h = histories[s];
    if (h.size() < 2) {
      result.passed = false;
      first_failure = fmt::format("seed #{}: fewer than two passes", s);
      continue;
    }
    for (size_t i = 1; i < h.size(); ++i) {
      const bool falls = h[i - 1] <= converged_at ? h[i] <= h[i - 1] : h[i] < h[i - 1];
      if (!falls && result.passed) {
        result.passed = false;
        first_failure = fmt::format("seed #{}: residual {:.3g} after pass {} is not below {:.3g}",
                                    s, h[i], i + 1, h[i - 1]);
      }
    }
    if (!(h.back() < h.front()) && result.passed) {
      result.passed = false;
      first_failure = fmt::format("seed #{}: residual did not fall", s);
    }
    worst_final = std::max(worst_final, h.back());
  }
  result.measured =
      result.passed ? fmt::format("falls every pass, to {:.3g}", worst_final) : first_failure;
  result.criterion = fmt::format("falls every pass until <= {:g}", converged_at);
  result.record = {{"kind", "falling_residual"},
                   {"converged_at", converged_at},
                   {"relative_residual_histories", histories}};
  return result;
}

}  // namespace gibench
