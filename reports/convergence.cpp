#include "reports/convergence.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "common/reference_noise.h"

namespace gibench {

double log_log_slope(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<double> lx, ly;
  for (size_t i = 0; i < std::min(x.size(), y.size()); ++i)
    if (x[i] > 0.0 && y[i] > 0.0 && std::isfinite(x[i]) && std::isfinite(y[i])) {
      lx.push_back(std::log(x[i]));
      ly.push_back(std::log(y[i]));
    }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (lx.size() < 3) return nan;
  const double n = static_cast<double>(lx.size());
  double mx = 0.0, my = 0.0;
  for (size_t i = 0; i < lx.size(); ++i) {
    mx += lx[i] / n;
    my += ly[i] / n;
  }
  double sxy = 0.0, sxx = 0.0;
  for (size_t i = 0; i < lx.size(); ++i) {
    sxy += (lx[i] - mx) * (ly[i] - my);
    sxx += (lx[i] - mx) * (lx[i] - mx);
  }
  return sxx > 0.0 ? sxy / sxx : nan;
}

ConvergenceCurve convergence_curve(const std::vector<const ReportCell*>& cells_of_variant) {
  std::map<uint64_t, const ReportCell*> longest;
  for (const ReportCell* cell : cells_of_variant) {
    if (cell->status != "ok" || cell->checkpoints.empty()) continue;
    const ReportCell*& best = longest[cell->seed];
    if (!best ||
        cell->prepare_seconds + cell->render_seconds > best->prepare_seconds + best->render_seconds)
      best = cell;
  }
  ConvergenceCurve curve;
  curve.seeds = longest.size();
  if (longest.empty()) return curve;
  // Pass count → the checkpoints of the seeds that have it.
  std::map<uint64_t, std::vector<const ReportCheckpoint*>> by_passes;
  for (const auto& [seed, cell] : longest)
    for (const ReportCheckpoint& c : cell->checkpoints) by_passes[c.passes].push_back(&c);
  std::vector<double> passes, seconds, errors;
  for (const auto& [count, checkpoints] : by_passes) {
    if (checkpoints.size() != longest.size()) continue;
    ConvergencePoint p;
    p.passes = count;
    p.min_rel_mse = std::numeric_limits<double>::infinity();
    p.max_rel_mse = -std::numeric_limits<double>::infinity();
    const double n = static_cast<double>(checkpoints.size());
    for (const ReportCheckpoint* c : checkpoints) {
      p.mean_total_seconds += c->total_seconds / n;
      p.mean_rel_mse += c->rel_mse / n;
      p.min_rel_mse = std::min(p.min_rel_mse, c->rel_mse);
      p.max_rel_mse = std::max(p.max_rel_mse, c->rel_mse);
    }
    const double floor = longest.begin()->second->noise_floor_rel_mse;
    p.below_noise_floor = within_reference_noise(p.mean_rel_mse, floor);
    curve.points.push_back(p);
    passes.push_back(static_cast<double>(count));
    seconds.push_back(p.mean_total_seconds);
    errors.push_back(p.mean_rel_mse);
  }
  curve.slope_per_sample = log_log_slope(passes, errors);
  curve.slope_per_second = log_log_slope(seconds, errors);
  return curve;
}

std::vector<size_t> pareto_front(const std::vector<SpeedAccuracyPoint>& points) {
  std::vector<size_t> front;
  for (size_t i = 0; i < points.size(); ++i) {
    bool dominated = false;
    for (size_t j = 0; j < points.size() && !dominated; ++j) {
      const bool no_worse =
          points[j].seconds <= points[i].seconds && points[j].rel_mse <= points[i].rel_mse;
      const bool better =
          points[j].seconds < points[i].seconds || points[j].rel_mse < points[i].rel_mse;
      dominated = j != i && no_worse && better;
    }
    if (!dominated) front.push_back(i);
  }
  std::sort(front.begin(), front.end(), [&](size_t a, size_t b) {
    return points[a].seconds < points[b].seconds ||
           (points[a].seconds == points[b].seconds && points[a].rel_mse < points[b].rel_mse);
  });
  return front;
}

}  // namespace gibench
