#include "harness/matrix_config.h"

#include <fmt/format.h>

#include <set>

#include "algorithms/registry.h"
#include "common/input_error.h"
#include "common/json_reader.h"

namespace gibench {

namespace fs = std::filesystem;
using nlohmann::json;

std::string Budget::label() const {
  return kind == Kind::Samples ? fmt::format("{}spp", samples) : fmt::format("{:g}s", seconds);
}

json Budget::to_json() const {
  return kind == Kind::Samples ? json{{"samples", samples}} : json{{"seconds", seconds}};
}

namespace {

// Labels become folder names: letters, digits, '-', '_' and '.' only.
bool is_safe_label(const std::string& label) {
  if (label.empty() || label[0] == '.') return false;
  for (char c : label)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.')
      return false;
  return true;
}

}  // namespace

MatrixConfig parse_matrix_config(const json& root, const std::string& file,
                                 const fs::path& base_folder) {
  MatrixConfig config;
  JsonObject top = JsonValue(root, file).as_object();
  top.get_int("format", Range::closed(1, 1));
  config.name = top.get_string_or("name", "matrix");

  json resolved_scenes = json::array();
  for (const JsonValue& scene : top.required("scenes", "an array of scene files").as_array(1)) {
    fs::path path = scene.as_nonempty_string();
    if (path.is_relative()) path = base_folder / path;
    config.scenes.push_back(path);
    resolved_scenes.push_back(path.string());
  }

  if (auto resolution = top.optional("resolution")) {
    const auto sides = resolution->as_array(2, 2);
    config.resolution = std::make_pair(sides[0].as_int(Range::closed(1, 16384)),
                                       sides[1].as_int(Range::closed(1, 16384)));
  }

  // "all": every registered algorithm with its default settings.
  const JsonValue algorithms = top.required("algorithms", "\"all\" or an array of variants");
  if (algorithms.json().is_string()) {
    if (algorithms.as_string() != "all") algorithms.fail_expected("\"all\" or an array");
    for (const AlgorithmEntry& entry : algorithm_table()) {
      const AlgorithmInfo info = entry.info();
      config.variants.push_back({info.name, info.name, json::object()});
    }
  } else {
    std::set<std::string> labels;
    for (const JsonValue& item : algorithms.as_array(1)) {
      JsonObject variant = item.as_object();
      AlgorithmVariant v;
      const JsonValue name = variant.required("name", "an algorithm name");
      v.algorithm = name.as_nonempty_string();
      const AlgorithmEntry* entry = nullptr;
      try {
        entry = &find_algorithm(v.algorithm);
      } catch (const InputError& e) {
        name.fail(e.detail());
      }
      v.label = variant.get_string_or("label", v.algorithm);
      if (!is_safe_label(v.label))
        variant.required("label").fail("labels may hold letters, digits, '-', '_' and '.' only");
      if (!labels.insert(v.label).second)
        item.fail("label '" + v.label + "' is used twice; give each variant its own label");
      if (auto settings = variant.optional("settings")) {
        const AlgorithmInfo info = entry->info();
        // Validated now, so a misspelled setting stops the matrix before it starts.
        Settings::resolve_json(info.settings, settings->json(), info.name, file, settings->path());
        v.settings = settings->json();
      }
      variant.finish();
      config.variants.push_back(v);
    }
  }

  for (const JsonValue& item : top.required("budgets", "an array of budgets").as_array(1)) {
    JsonObject b = item.as_object();
    Budget budget;
    const std::string kind = b.exactly_one_of({"samples", "seconds"});
    if (kind == "samples") {
      budget.kind = Budget::Kind::Samples;
      budget.samples =
          static_cast<uint64_t>(b.required("samples").as_int64(Range::closed(1, 1 << 30)));
    } else {
      budget.kind = Budget::Kind::Seconds;
      budget.seconds = b.get_double("seconds", Range::greater_than(0.0));
    }
    b.finish();
    config.budgets.push_back(budget);
  }

  for (const JsonValue& seed : top.required("seeds", "an array of seeds").as_array(1))
    config.seeds.push_back(static_cast<uint64_t>(seed.as_int64(Range::at_least(0.0))));

  if (auto reference = top.optional("reference")) {
    JsonObject r = reference->as_object();
    config.reference_samples =
        static_cast<uint64_t>(r.get_int_or("samples", 1024, Range::closed(1, 1 << 24)));
    config.reference_seed = static_cast<uint64_t>(r.get_int_or("seed", 0, Range::at_least(0.0)));
    r.finish();
  }
  config.target_rel_mse = top.get_double_or("target_rel_mse", 1e-2, Range::greater_than(0.0));
  top.finish();

  config.source = root;
  config.source["scenes"] = resolved_scenes;
  return config;
}

MatrixConfig load_matrix_config(const fs::path& file) {
  return parse_matrix_config(load_json_file(file), file.string(), file.parent_path());
}

MatrixConfig default_matrix_config(const fs::path& scenes_folder) {
  // Sized to finish in about four minutes on the 2-core machine with a cold reference store:
  // every algorithm, on the Cornell box, its spheres variant, the furnace and a point-light
  // caustic (where photon mapping shines and the path tracer cannot go), at two equal-sample
  // and two equal-time budgets, two seeds each. References use 512 samples (passes for
  // sppm): their noise floor is recorded and errors below it are flagged.
  const json config = {
      {"format", 1},
      {"name", "default"},
      {"scenes",
       {"cornell-box.json", "cornell-spheres.json", "furnace.json", "caustic-point.json"}},
      {"resolution", {64, 64}},
      {"algorithms", "all"},
      {"budgets", {{{"samples", 4}}, {{"samples", 16}}, {{"seconds", 0.5}}, {{"seconds", 2.0}}}},
      {"seeds", {1, 2}},
      {"reference", {{"samples", 512}, {"seed", 0}}},
      {"target_rel_mse", 1e-2}};
  return parse_matrix_config(config, "(embedded default matrix)", scenes_folder);
}

std::vector<CellSpec> enumerate_cells(const MatrixConfig& config) {
  std::vector<CellSpec> cells;
  for (size_t s = 0; s < config.scenes.size(); ++s)
    for (size_t v = 0; v < config.variants.size(); ++v)
      for (size_t b = 0; b < config.budgets.size(); ++b)
        for (uint64_t seed : config.seeds) {
          CellSpec cell;
          cell.index = cells.size();
          cell.scene = s;
          cell.variant = v;
          cell.budget = b;
          cell.seed = seed;
          cell.id = fmt::format("{}__{}__{}__seed{}", config.scenes[s].stem().string(),
                                config.variants[v].label, config.budgets[b].label(), seed);
          cells.push_back(cell);
        }
  return cells;
}

}  // namespace gibench
