#include "harness/slurm_manifest.h"

#include <fmt/format.h>

#include <set>

#include "harness/matrix_runner.h"
#include "harness/reference_store.h"
#include "harness/render_job.h"

namespace gibench {

namespace fs = std::filesystem;

std::string shell_quote(const std::string& text) {
  // Inside single quotes nothing is special except the quote itself, which closes the
  // quoted part, is written escaped, and reopens it.
  std::string out = "'";
  for (char c : text) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

std::string array_ranges(const std::vector<size_t>& indices) {
  std::string out;
  for (size_t i = 0; i < indices.size();) {
    size_t j = i;
    while (j + 1 < indices.size() && indices[j + 1] == indices[j] + 1) ++j;
    if (!out.empty()) out += ',';
    out += j == i ? fmt::format("{}", indices[i]) : fmt::format("{}-{}", indices[i], indices[j]);
    i = j + 1;
  }
  return out;
}

namespace {

// The request a matrix run makes for scene `scene` (MatrixRun::reference), so the store key
// a reference task builds is the one the cells look up.
ReferenceRequest matrix_reference_request(const MatrixConfig& config, size_t scene, int threads) {
  ReferenceRequest request;
  request.scene_file = config.scenes[scene];
  request.samples_per_pixel = config.reference_samples;
  request.resolution = config.resolution;
  request.seed = config.reference_seed;
  request.threads = threads;
  request.pinned_folder = config.reference_pinned_folder;
  return request;
}

std::string reference_command(const DistributedRun& run, const ReferenceRequest& request) {
  std::string command =
      fmt::format("{} reference --scene {} --spp {} --seed {}", shell_quote(run.gibench_binary),
                  shell_quote(request.scene_file), request.samples_per_pixel, request.seed);
  if (request.resolution)
    command +=
        fmt::format(" --resolution {}x{}", request.resolution->first, request.resolution->second);
  command += fmt::format(" --store {} --threads {}", shell_quote(run.store), request.threads);
  return command;
}

// Whether any of `cells` on `scene` runs an algorithm that can model it (and so needs the
// reference); a scene that does not load counts as needing it, so its cells record why.
bool scene_needs_reference(const MatrixConfig& config, size_t scene,
                           const std::vector<CellSpec>& cells) {
  std::optional<FeatureSet> required;
  try {
    required = required_features(load_scene_for_render(config.scenes[scene], config.resolution));
  } catch (const std::exception&) {
    return true;
  }
  for (const CellSpec& cell : cells) {
    if (cell.scene != scene) continue;
    if (required->missing_from(config.variants[cell.variant].supported_features()).empty())
      return true;
  }
  return false;
}

}  // namespace

DistributedPlan plan_distributed_run(const MatrixConfig& config, const DistributedRun& run) {
  DistributedPlan plan;
  std::string watchdog;
  for (const auto& [option, value] : run.watchdog_options)
    watchdog += " " + option + " " + shell_quote(value);
  for (const CellSpec& cell : enumerate_cells(config))
    plan.cell_commands.push_back(fmt::format(
        "{} matrix --config {} --out {} --store {} --threads {}{} --cell {}",
        shell_quote(run.gibench_binary), shell_quote(run.config_copy), shell_quote(run.out),
        shell_quote(run.store), run.threads_per_task, watchdog, cell.index));

  const std::vector<CellSpec> missing = uncommitted_cells(config, run.out);
  for (const CellSpec& cell : missing) plan.missing_cells.push_back(cell.index);

  std::set<std::string> planned_keys;
  for (size_t scene = 0; scene < config.scenes.size(); ++scene) {
    if (!scene_needs_reference(config, scene, missing)) continue;
    const ReferenceRequest request = matrix_reference_request(config, scene, run.threads_per_task);
    try {
      const ReferenceLookup lookup = look_up_reference(request, run.store);
      if (lookup.stored || !planned_keys.insert(lookup.key).second) continue;
      plan.reference_commands.push_back(reference_command(run, request));
    } catch (const std::exception& e) {
      plan.notes.push_back(fmt::format("no reference task for {} (its cells will fail): {}",
                                       config.scenes[scene].string(), e.what()));
    }
  }
  return plan;
}

}  // namespace gibench
