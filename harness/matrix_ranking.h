// The ranking of one scene's variants at one budget (docs/results-schema.md, `derived`):
//
//   - the error compared is each cell's `at_budget.metrics`: at a sample budget the final
//     image, at a time budget the error at exactly the budget (prepare + render), measured
//     or interpolated; cells that cannot fit a time budget (`at_budget` null) are listed
//     under `not_ranked` with their minimum cost, never ranked;
//   - at a sample budget only variants whose pass is one sample per pixel are ranked; the
//     others are listed under `not_ranked` with their pass unit and their numbers;
//   - variants are ordered by mean relMSE over seeds; those whose mean is below
//     kReferenceNoiseFactor × the reference's noise floor (common/reference_noise.h) form one
//     tie placed first, without ranks and without a win;
//   - the others take competition ranks, and a variant whose per-seed relMSE range
//     (min–max) overlaps the one above it, or either has only one seed, shares that one's
//     rank: a ranking never rests on the noise between seeds;
//   - beside relMSE: trimmed relMSE and MAPE (outlier-robust), cost and passes, and the
//     bias/variance split over seeds.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "harness/matrix_bias_variance.h"
#include "harness/matrix_config.h"

namespace gibench {

// One variant's ok cells (one per seed) of one scene at one budget.
struct VariantCells {
  std::string label;
  std::vector<const nlohmann::json*> cells;
};

// The ranking object of `derived.equal_samples[budget]` or `derived.equal_time[budget]`.
// `load` reads the images of the bias/variance split; an empty one leaves it out, saying so.
nlohmann::json rank_at_budget(const Budget& budget, const std::vector<VariantCells>& variants,
                              double noise_floor_rel_mse, const MatrixImageLoader& load);

}  // namespace gibench
