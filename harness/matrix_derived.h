// What a matrix run concludes per scene, computed from its finished cells
// (docs/results-schema.md, `derived`):
//   equal-sample and equal-time rankings (harness/matrix_ranking.h: the error at exactly the
//   budget, ties within the reference's noise, ranks shared where seeds overlap, the
//   variants that are listed but not ranked, the bias/variance split over seeds),
//   time to reach the target relMSE (prepare + render seconds, log-log interpolation
//   between checkpoints),
//   the convergence slope of log relMSE against log prepare + render time, fitted per seed
//   by least squares over the checkpoints of the variant's largest budget, with its mean and
//   a 95% Student-t confidence interval over seeds,
//   and the hosts and CPU models behind the time-based conclusions, with mixed_cpus when
//   cells measured on different CPU models are compared (a distributed run).
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "harness/matrix_bias_variance.h"
#include "harness/matrix_config.h"

namespace gibench {

// `load_image` reads the cells' final images and their references for the bias/variance
// split (exr_image_loader(output folder) for a matrix output folder).
nlohmann::json derive_matrix_conclusions(const MatrixConfig& config,
                                         const std::vector<nlohmann::json>& cells,
                                         const MatrixImageLoader& load_image);
// Without images: every bias/variance split says the derive step was given none.
nlohmann::json derive_matrix_conclusions(const MatrixConfig& config,
                                         const std::vector<nlohmann::json>& cells);

// Least-squares slope of y against x (at least two distinct x); NaN otherwise.
double least_squares_slope(const std::vector<double>& x, const std::vector<double>& y);

// Two-sided Student-t critical value t_{1−α/2, dof} (bisection on the p-value).
double student_t_critical(double alpha, double degrees_of_freedom);

}  // namespace gibench
