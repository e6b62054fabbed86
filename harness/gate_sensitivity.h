// The smallest bias each gate detects (docs/check.md, "Smallest detectable bias"): the case's
// test images are scaled by 1 + δ, the gate is evaluated again on them, and δ is found where
// the gate starts to fail, above (δ > 0) and below (δ < 0). A global multiplicative bias is
// what a dimmer emitter, a low albedo or a mis-normalised estimator looks like. Evaluated on
// unmodified runs, these numbers say how large a fault must be to be caught; over several
// seed offsets, the largest of them is the bias that fails reliably.
//
// Only gates that read the final images take part (consistency, image_mean, block_means,
// bias). The slope and the error at budget read checkpoints taken while rendering.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "common/film.h"
#include "common/metrics.h"
#include "harness/check_baselines.h"
#include "harness/check_suite.h"
#include "harness/gate_consistency.h"

namespace gibench {

struct DetectableScale {
  // The smallest |δ| with which the gate fails, for each sign; none when even |δ| =
  // `largest` passes, 0 when the unscaled images already fail.
  std::optional<double> below, above;
};

// `fails(scale)`: whether the gate fails with every test image multiplied by `scale`.
// Scans |δ| geometrically from 1e-4 to `largest`, then bisects between the last passing and
// the first failing value (to a relative 1e-3).
DetectableScale smallest_failing_scale(const std::function<bool(double scale)>& fails,
                                       double largest = 0.5);

// {"below": -δ or null, "above": δ or null}
nlohmann::json detectable_scale_json(const DetectableScale& scale);

// Gate 1 on the seeds' pooled film and gate 4 on their images against a usable baseline
// (gates 6 and 7: harness/gate_aggregate.h).
DetectableScale consistency_detectable_scale(const Film& pooled, const RgbImage& reference,
                                             const RgbImage& reference_variance,
                                             const ConsistencyGateSpec& spec,
                                             ZTestVariance source = ZTestVariance::FilmSamples);
DetectableScale bias_detectable_scale(const std::vector<RgbImage>& images,
                                      const RgbImage& reference, const SeedStatistic& baseline,
                                      const BiasGateSpec& spec);

// A film whose every sample was multiplied by `scale`: sums × scale, squares × scale².
Film scaled_film(const Film& film, double scale);
std::vector<RgbImage> scaled_images(const std::vector<RgbImage>& images, double scale);

}  // namespace gibench
