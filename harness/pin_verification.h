// Re-verifying pinned references against the current code (`gibench reference --verify`,
// docs/references.md, "Verifying pins"): the scene's reference algorithm renders the pin's
// scene afresh with independent seeds, and two tests compare that render with the pin.
//
//  1. The per-pixel Z-test of `gibench check` (gate_consistency.h) on the seeds' pooled film
//     against the pin's mean and variance of the mean: it sees local errors. Each pixel's
//     per-sample variance is the pin's (n_pin · v_pin) where that is larger than the fresh
//     run's: the pin saw far more samples, and a short run that misses rare bright paths
//     underestimates its own (docs/references.md, "Heavy tails").
//  2. The image mean (over pixels and channels): the fresh mean μ_f against the pinned mean
//     μ_p, z = (μ_f − μ_p) / sqrt(se_f² + se_p²). A global bias of 1–2 % moves every pixel a
//     little, far less than one pixel's standard error, but the mean of W·H·3 values by
//     many of its own. Each standard error bounds the channels of a pixel as perfectly
//     correlated, se² = Σ_pixels ((σ_R + σ_G + σ_B) / 3)² / pixels², which can only widen it.
//     For an algorithm whose passes are not independent samples (sppm: a film variance that
//     is a rough noise figure, docs/algorithms.md), se_f is the larger of the spread of the
//     seeds' image means and the film's figure, z is read as Student's t with K − 1 degrees
//     of freedom, and the pixel test is reported but does not decide (docs/references.md,
//     "SPPM pins", has the measurements behind this).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "harness/check_gate.h"
#include "harness/gate_consistency.h"
#include "harness/reference_store.h"

namespace gibench {

struct VerifyOptions {
  std::optional<uint64_t> samples_per_pixel;  // passes per seed ...
  std::optional<double> seconds;              // ... or render seconds per pin, shared by the seeds
  // Independent renders per pin; by default kSeedsForFilmVariance, or kSeedsForSpread where
  // the seeds' spread is the standard error.
  std::optional<size_t> seeds;
  int threads = 0;
  std::filesystem::path source_dir;  // the repository, where the pins' scene paths start
};

inline constexpr size_t kSeedsForFilmVariance = 4;
inline constexpr size_t kSeedsForSpread = 16;

// |z| above this fails the image-mean test: a false alarm has probability 6e-5 per pin for
// a normal statistic, and less with the standard errors' conservative bound.
inline constexpr double kMeanZLimit = 4.0;

struct ImageMeanTest {
  double pinned = 0.0, pinned_standard_error = 0.0;
  double fresh = 0.0, fresh_standard_error = 0.0;
  std::string fresh_error_source;  // "film variance", or "spread of K seeds" (or the film's)
  double fresh_film_standard_error = 0.0;  // what the film variance says, either way
  double z = 0.0;                          // (fresh − pinned) / sqrt(se_f² + se_p²)
  double limit = kMeanZLimit;     // on |z|; Student's t quantile where se_f is a seed spread
  size_t degrees_of_freedom = 0;  // of that t; 0 for a normal z
  double relative_difference = 0.0;
  bool passed = false;
};

struct PinVerdict {
  std::filesystem::path folder, scene_file;
  std::string pinned_algorithm;  // as recorded: "path", "sppm", "closed_form", ...
  std::string fresh_algorithm;
  nlohmann::json fresh_settings;
  std::vector<uint64_t> seeds, passes;  // per seed
  double seconds = 0.0;                 // wall time of the fresh renders
  ZTestOutcome pixel;                   // computed for every pin ...
  GateResult pixel_gate;
  bool pixel_test_applied = false;  // ... and part of the verdict only where this is true
  std::string pixel_test_skipped_because;
  ImageMeanTest mean;
  bool agrees() const;
  std::string summary_line() const;  // one line with the numbers
  nlohmann::json to_json() const;
};

// Which pins to verify: those whose recorded scene is one of `scenes` (all when empty) at
// `resolution` (any when none).
struct PinSelection {
  std::vector<std::filesystem::path> scenes;
  std::optional<std::pair<int, int>> resolution;
};

// The pin folders in `pinned_folder` that `selection` chooses. InputError when a named scene
// has no pin (at that resolution) or nothing is chosen.
std::vector<std::filesystem::path> pins_to_verify(const std::filesystem::path& pinned_folder,
                                                  const PinSelection& selection,
                                                  const std::filesystem::path& source_dir);

// Checks the pin in `folder` the way a matrix would use it (its scene loads, its content hash
// matches, its EXR is intact: load_pinned_reference's InputErrors) and returns it with its
// scene file. Renders nothing: verify runs it for every pin before the first render.
struct ResolvedPin {
  Reference pin;
  std::filesystem::path scene_file;
};
ResolvedPin resolve_pin_for_verification(const std::filesystem::path& folder,
                                         const std::filesystem::path& source_dir);

// Renders and tests one resolved pin. InputError for bad options (no budget, too few seeds for
// an algorithm judged by its seed spread).
PinVerdict verify_pin(const ResolvedPin& resolved, const VerifyOptions& options);

}  // namespace gibench
