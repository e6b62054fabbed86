// The bias/variance split of one scene × budget × variant over its seeds: the seeds' final
// images (cells/<id>/image.exr) against the reference image, split by seed_spread
// (common/metrics.h) into squared bias and variance, so that a biased but smooth image
// shows as biased however low its noise (docs/results-schema.md, `derived`).
#pragma once

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <vector>

#include "common/metrics.h"

namespace gibench {

// Reads an image a cell record names: its final image (`images.exr`, relative to the matrix
// output folder) or its reference (`reference.folder`/reference.exr, absolute). Throws when
// the image cannot be read. Tests pass synthetic images through it.
using MatrixImageLoader = std::function<RgbImage(const std::filesystem::path& file)>;

// Reads EXRs (R, G and B channels), relative paths from `output_folder`. Each reference is
// read once per loader: keep one loader for a run to read each reference once per run.
MatrixImageLoader exr_image_loader(const std::filesystem::path& output_folder);

// {"seeds", "bias_squared", "variance", "mean_mse", "stddev_mse"} over the given ok cells
// (one per seed) of one scene, budget and variant. MSE units (absolute, not relative):
// bias_squared + variance = mean_mse. With fewer than two seeds, or an image that cannot be
// read, the three values are null and "problem" says why.
nlohmann::json bias_variance_over_seeds(const std::vector<const nlohmann::json*>& cells,
                                        const MatrixImageLoader& load);

}  // namespace gibench
