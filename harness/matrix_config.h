// The benchmark matrix configuration: scenes × algorithm variants × budgets × seeds
// (docs/results-schema.md documents it together with the results it produces).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/features.h"
#include "harness/budget.h"

namespace gibench {

struct AlgorithmVariant {
  // A registry name, or a peer renderer's "<renderer>:<integrator>" (harness/peer_renderer.h).
  std::string algorithm;
  // Unique in the matrix; the algorithm name by default (a peer's with '-' for ':').
  std::string label;
  nlohmann::json settings = nlohmann::json::object();  // as given (validated)

  bool is_peer() const;
  // What the algorithm or peer declares it can model.
  FeatureSet supported_features() const;
};

struct MatrixConfig {
  std::string name = "matrix";
  std::string file;                           // the configuration file, for messages
  std::vector<std::filesystem::path> scenes;  // resolved paths
  std::vector<std::string> scene_paths;       // their JSON paths ("scenes[1]"), for messages
  std::optional<std::pair<int, int>> resolution;
  std::vector<AlgorithmVariant> variants;
  std::vector<Budget> budgets;
  std::vector<uint64_t> seeds;
  uint64_t reference_samples = 1024;
  uint64_t reference_seed = 0;
  // "reference": {"pinned": FOLDER}: the scenes' pinned references (docs/references.md),
  // resolved against the configuration's folder; reference_samples and _seed do not apply.
  std::optional<std::filesystem::path> reference_pinned_folder;
  double target_rel_mse = 1e-2;  // for "time to target error"
  nlohmann::json source;         // the configuration as read, with scenes resolved
};

// Parses and validates a configuration (InputError naming the file and JSON path): unknown
// algorithms, settings and keys, bad ranges, duplicate labels, scenes, budgets and seeds.
// Scene paths are relative to `base_folder`. The scene files themselves are loaded and
// checked by run_matrix before any cell runs (validate_matrix_inputs).
MatrixConfig parse_matrix_config(const nlohmann::json& json, const std::string& file,
                                 const std::filesystem::path& base_folder);
MatrixConfig load_matrix_config(const std::filesystem::path& file);

// The embedded default (the README's main job), its scenes in `scenes_folder`.
MatrixConfig default_matrix_config(const std::filesystem::path& scenes_folder);

// One cell of the matrix, in the deterministic order scene → variant → budget → seed.
struct CellSpec {
  size_t index = 0;
  size_t scene = 0, variant = 0, budget = 0;
  uint64_t seed = 0;
  std::string id;  // "<scene stem>__<label>__<budget>__seed<k>", safe as a folder name
};
std::vector<CellSpec> enumerate_cells(const MatrixConfig& config);

}  // namespace gibench
