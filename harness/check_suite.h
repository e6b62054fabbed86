// The `gibench check` suite: small scenes × algorithms, each case with the statistical gates
// it must pass (docs/check.md documents the format, the gates and their bands).
//
// Every case renders `seeds.size()` independent progressive runs of `samples` passes each,
// with checkpoints after 1, 2, 4, … passes; every gate of the case reads those same runs, so
// no gate pays for its own renders.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace gibench {

// Gate 1: per-pixel Z-test of the seeds' pooled film against the reference (docs/testing.md,
// "Per-pixel Z-test").
struct ConsistencyGateSpec {
  double alpha = 0.01;            // family-wise, Šidák-corrected over pixel × channel tests
  double pass_fraction = 0.9975;  // of the tests that must have p > α'
  double variance_floor = 1e-4;   // per-sample variance floor of the test image
};

// Gate 2: either the least-squares slope of log(reference-noise-corrected relMSE) against
// log(passes) over the checkpoints from `from_samples` to the case's `samples` (at least
// four doublings) lies in [slope_min, slope_max], or (radiosity) the solver's residual
// falls every pass.
struct ConvergenceGateSpec {
  enum class Kind { MseSlope, FallingResidual } kind = Kind::MseSlope;
  uint64_t from_samples = 4;
  double slope_min = -1.15, slope_max = -0.85;
};

// Gate 3: the mean error over the seeds after `samples` passes is not worse than the
// baseline's by more than `sigmas` standard errors of the difference.
struct ErrorAtBudgetGateSpec {
  uint64_t samples = 16;
  std::string metric = "rel_mse_trimmed";  // rel_mse, rel_mse_trimmed, mse or mape
  double sigmas = 3.0;
};

// Gate 4: the mean relative bias over the seeds stays within the baseline's band:
// |now − baseline| ≤ max(sigmas · standard error of the difference, min_half_width).
struct BiasGateSpec {
  double sigmas = 3.0;
  double min_half_width = 1e-3;
};

// Gates 6 and 7, aggregate bias (harness/gate_aggregate.h): a Student t-test of a region's
// mean over the case's seeds against the reference's mean of the same region, passing when
// |mean − reference| − relative_tolerance · |reference| is not significant at `alpha`
// (Šidák-corrected over the blocks × channels of gate 7). The tolerance is for consistent
// algorithms whose finite-pass bias was measured (docs/check.md); 0 for unbiased ones.
struct ImageMeanGateSpec {
  double alpha = 1e-3;
  double relative_tolerance = 0.0;
};
struct BlockMeansGateSpec {
  int blocks_x = 4, blocks_y = 4;
  double alpha = 1e-3;  // family-wise over blocks_x · blocks_y · 3 tests
  double relative_tolerance = 0.0;
};

struct CheckCase {
  std::string name;       // unique; letters, digits, '-', '_', '.'
  std::string json_path;  // where it is in the suite ("cases[2]"), for messages
  std::filesystem::path scene;
  std::optional<std::pair<int, int>> resolution;
  std::string algorithm;
  nlohmann::json settings = nlohmann::json::object();
  std::vector<uint64_t> seeds;
  uint64_t samples = 64;  // passes per seed
  std::optional<ConsistencyGateSpec> consistency;
  std::optional<ConvergenceGateSpec> convergence;
  std::optional<ErrorAtBudgetGateSpec> error_at_budget;
  std::optional<BiasGateSpec> bias;
  std::optional<ImageMeanGateSpec> image_mean;
  std::optional<BlockMeansGateSpec> block_means;
  // Gate 5 (no NaN/Inf sample in any run of the case) always applies.
};

struct CheckSuite {
  std::string name = "check";
  std::filesystem::path file;       // where it was read from ("" when embedded)
  std::filesystem::path baselines;  // resolved baseline file
  uint64_t reference_samples = 4096;
  uint64_t reference_seed = 0;
  // "reference": {"pinned": FOLDER}: every case's pinned reference (docs/references.md),
  // resolved against the suite's folder; reference_samples and _seed do not apply.
  std::optional<std::filesystem::path> reference_pinned_folder;
  std::vector<CheckCase> cases;
  nlohmann::json source;  // as read
};

// Strict parsing (InputError with the file, the JSON path and what was expected): unknown
// keys, algorithms and settings, bad ranges, too few doublings for a slope, gates that need
// more seeds than given. Paths are relative to `base_folder`.
CheckSuite parse_check_suite(const nlohmann::json& json, const std::string& file,
                             const std::filesystem::path& base_folder);
CheckSuite load_check_suite(const std::filesystem::path& file);

// Keeps only the named cases, in the suite's order (`gibench check --case`). InputError
// naming the suite file for a name the suite does not have, with the nearest name.
void select_check_cases(CheckSuite& suite, const std::vector<std::string>& names);

}  // namespace gibench
