// The report's view of a matrix output folder: results.json read strictly (every problem an
// InputError naming the file and the JSON path), cells grouped by scene, variant and budget,
// and the reference provenance each scene's cells name. Only results files are read here —
// nothing links an algorithm (docs/design.md).
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace gibench {

struct ReportCheckpoint {
  uint64_t passes = 0;
  double render_seconds = 0.0, total_seconds = 0.0;
  double rel_mse = 0.0;
  bool below_noise_floor = false;
};

struct ReportCell {
  std::string id, algorithm, label, budget_label, status, reason;
  size_t scene_index = 0, budget_index = 0;
  uint64_t seed = 0;
  std::vector<std::string> missing_features;  // not_applicable cells
  // The rest is present for cells that ran (ok, and failed cells that got as far as
  // rendering); `ran` says which.
  bool ran = false;
  double prepare_seconds = 0.0, render_seconds = 0.0;
  uint64_t passes = 0;
  std::string pass_unit;
  std::optional<double> rays_cast;
  // The algorithm's own data (stats.peak_bytes, or the sum of stats.bytes), when it says.
  std::optional<double> algorithm_bytes;
  std::optional<double> process_peak_rss_bytes;
  uint64_t nonfinite_samples = 0;
  std::vector<ReportCheckpoint> checkpoints;
  nlohmann::json final_metrics;  // object of metric name → number
  nlohmann::json settings;       // effective settings (object), null when not run
  std::string exr;               // relative to the output folder; empty when none
  std::string reference_folder;
  double noise_floor_rel_mse = 0.0;
  // A peer renderer's account of the cell (docs/peers.md): null for gibench's algorithms.
  nlohmann::json peer;
};

struct ReportBudget {
  std::string label;          // "16spp", "2s": as the harness names it
  bool equal_time = false;    // a seconds budget (equal time), else samples (equal samples)
  nlohmann::json definition;  // the configuration's entry
};

// One scene's reference, from the provenance.json beside reference.exr in its folder.
struct ReportReference {
  std::filesystem::path folder;
  bool found = false;   // provenance.json and reference.exr present and readable
  std::string problem;  // why not, when not found
  nlohmann::json provenance;
  double noise_floor_rel_mse = 0.0;
};

struct ReportScene {
  std::string key;           // scene file stem, as results.json's `derived` names it
  std::string display_name;  // the scene's own `name` (from the reference provenance) or key
  std::string file;
  std::vector<size_t> cells;  // indices into ReportData::cells, in cell order
  ReportReference reference;
  nlohmann::json derived;  // results.json derived[key], an object (empty when absent)

  // derived.equal_time[label] or derived.equal_samples[label]: the ranking object
  // (docs/results-schema.md), an array in results derived before rankings were objects, or
  // null when absent.
  const nlohmann::json& conclusions_at(const ReportBudget& budget) const;
};

struct ReportData {
  std::filesystem::path folder;  // the matrix output folder
  nlohmann::json machine, config, summary;
  std::string matrix_name;
  size_t cells_expected = 0, cells_finished = 0;
  bool complete = false;
  double target_rel_mse = 0.01;
  std::vector<ReportBudget> budgets;
  std::vector<std::string> variants;  // labels, in configuration order
  std::vector<uint64_t> seeds;
  std::vector<ReportScene> scenes;
  std::vector<ReportCell> cells;
  // DIR/stress.json when `gibench stress --out DIR` wrote one there (docs/stress.md): the
  // report's robustness section. Null when absent.
  nlohmann::json stress;

  // The cells of one scene, variant and budget (all seeds), in seed order.
  std::vector<const ReportCell*> group(size_t scene, const std::string& variant,
                                       size_t budget) const;
  std::vector<const ReportCell*> scene_cells(size_t scene) const;
};

// What load_report_data checks in results.json, from the parsed file (`file` names it in
// messages), without reading any file: each scene's `reference` is left not found and without
// a problem, its `display_name` is its key, and `stress` is null. `folder` is only recorded.
// The results fuzzer calls this (docs/testing.md, "Fuzzing").
ReportData parse_report_results(const nlohmann::json& root, const std::string& file,
                                const std::filesystem::path& folder);

// Reads DIR/results.json and the reference provenance its cells name. InputError for a
// missing folder or file, malformed JSON (line:column) or content that does not match
// docs/results-schema.md (JSON path). A missing reference is not an error: the report says so.
// DIR/stress.json, when present, is read as strictly (schema gibench-stress/1).
ReportData load_report_data(const std::filesystem::path& folder);

}  // namespace gibench
