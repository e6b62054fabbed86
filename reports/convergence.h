// What the report's plots show, computed from the cell records so the page only draws:
// convergence curves over seeds, their fitted log-log slopes, and the speed–accuracy
// Pareto front.
#pragma once

#include <cstdint>
#include <vector>

#include "reports/report_data.h"

namespace gibench {

// One point of a convergence curve: the seeds' checkpoints at the same pass count.
struct ConvergencePoint {
  uint64_t passes = 0;
  double mean_total_seconds = 0.0;  // prepare + render (checkpoint total_seconds)
  double mean_rel_mse = 0.0, min_rel_mse = 0.0, max_rel_mse = 0.0;  // the band over seeds
  bool below_noise_floor = false;  // the mean is within reference noise (reference_noise.h)
};

struct ConvergenceCurve {
  std::vector<ConvergencePoint> points;
  size_t seeds = 0;
  // Least-squares slopes of log mean relMSE against log passes and against log prepare +
  // render time over the points (NaN with fewer than 3 usable points). An unbiased Monte Carlo
  // estimator has slope −1; a biased one flattens towards 0.
  double slope_per_sample = 0.0, slope_per_second = 0.0;
};

// The curve of one scene and variant. Per seed it takes the ok cell with the largest cost,
// prepare + render (the cell the harness's derived convergence_slope uses, so curve and
// derived slope describe the same runs), then keeps the pass counts every seed has a
// checkpoint at.
ConvergenceCurve convergence_curve(const std::vector<const ReportCell*>& cells_of_variant);

// Least-squares slope of log y against log x over the pairs with x, y > 0; NaN when fewer
// than 3 such pairs or no spread in x.
double log_log_slope(const std::vector<double>& x, const std::vector<double>& y);

struct SpeedAccuracyPoint {
  double seconds = 0.0;  // mean prepare + render time over seeds
  double rel_mse = 0.0;  // mean final relMSE over seeds
};

// Indices of the points no other point beats in both time and error (ties in both keep
// both), sorted by time: the Pareto front of "faster and more accurate".
std::vector<size_t> pareto_front(const std::vector<SpeedAccuracyPoint>& points);

}  // namespace gibench
