#include "harness/matrix_config.h"

#include <fmt/format.h>

#include <algorithm>
#include <set>

#include "algorithms/registry.h"
#include "common/input_error.h"
#include "common/json_reader.h"
#include "harness/peer_renderer.h"
#include "harness/reference_config.h"

namespace gibench {

namespace fs = std::filesystem;
using nlohmann::json;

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
  config.file = file;
  JsonObject top = JsonValue(root, file).as_object();
  top.get_int("format", Range::closed(1, 1));
  config.name = top.get_string_or("name", "matrix");

  json resolved_scenes = json::array();
  std::set<std::string> scene_stems;
  for (const JsonValue& scene : top.required("scenes", "an array of scene files").as_array(1)) {
    fs::path path = scene.as_nonempty_string();
    if (path.is_relative()) path = base_folder / path;
    // Cell ids and result keys are named after the file stem, so two scenes may not share it.
    if (!scene_stems.insert(path.stem().string()).second)
      scene.fail("a second scene named '" + path.stem().string() +
                 "' (scenes are told apart by their file name without its folder and extension)");
    config.scenes.push_back(path);
    config.scene_paths.push_back(scene.path());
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
      // An algorithm, or a peer renderer ("mitsuba:path", harness/peer_renderer.h).
      std::string owner;
      std::vector<SettingSpec> specs;
      try {
        if (names_peer_renderer(v.algorithm)) {
          const PeerRendererInfo& peer = find_peer_renderer(v.algorithm);
          owner = peer.name;
          specs = peer.settings;
        } else {
          const AlgorithmInfo info = find_algorithm(v.algorithm).info();
          owner = info.name;
          specs = info.settings;
        }
      } catch (const InputError& e) {
        name.fail(e.detail());
      }
      // A peer's name holds a colon, which a label (a folder name's part) may not.
      std::string default_label = v.algorithm;
      std::replace(default_label.begin(), default_label.end(), ':', '-');
      v.label = variant.get_string_or("label", default_label);
      if (!is_safe_label(v.label))
        variant.required("label").fail("labels may hold letters, digits, '-', '_' and '.' only");
      if (!labels.insert(v.label).second)
        item.fail("label '" + v.label + "' is used twice; give each variant its own label");
      if (auto settings = variant.optional("settings")) {
        // Validated now, so a misspelled setting stops the matrix before it starts.
        Settings::resolve_json(specs, settings->json(), owner, file, settings->path());
        v.settings = settings->json();
      }
      variant.finish();
      config.variants.push_back(v);
    }
  }

  std::set<std::string> budget_labels;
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
    if (!budget_labels.insert(budget.label()).second)
      item.fail("budget " + budget.label() + " is given twice");
    config.budgets.push_back(budget);
  }

  std::set<uint64_t> seeds;
  for (const JsonValue& seed : top.required("seeds", "an array of seeds").as_array(1)) {
    const auto value = static_cast<uint64_t>(seed.as_int64(Range::at_least(0.0)));
    // A repeated seed would render the same image twice and count it as two independent runs.
    if (!seeds.insert(value).second)
      seed.fail("seed " + std::to_string(value) + " is given twice; seeds must differ");
    config.seeds.push_back(value);
  }

  if (auto reference = top.optional("reference")) {
    JsonObject r = reference->as_object();
    config.reference_pinned_folder = read_pinned_reference_folder(r, base_folder);
    if (!config.reference_pinned_folder) {
      config.reference_samples =
          static_cast<uint64_t>(r.get_int_or("samples", 1024, Range::closed(1, 1 << 24)));
      config.reference_seed = static_cast<uint64_t>(r.get_int_or("seed", 0, Range::at_least(0.0)));
    }
    r.finish();
  }
  config.target_rel_mse = top.get_double_or("target_rel_mse", 1e-2, Range::greater_than(0.0));
  top.finish();

  config.source = root;
  config.source["scenes"] = resolved_scenes;
  if (config.reference_pinned_folder)
    config.source["reference"]["pinned"] = config.reference_pinned_folder->string();
  return config;
}

MatrixConfig load_matrix_config(const fs::path& file) {
  return parse_matrix_config(load_json_file(file), file.string(), file.parent_path());
}

MatrixConfig default_matrix_config(const fs::path& scenes_folder) {
  // Sized to finish in about five minutes on a 2-core machine: every algorithm variant, on the
  // Cornell box, its spheres variant, the furnace, a point-light caustic (where photon
  // mapping shines and the path tracer cannot go) and Veach's glossy plates (the MIS test,
  // which only path, bdpt and mlt can model), at 128x128, at two equal-sample and two
  // equal-time budgets, two seeds each. A time budget covers prepare + render and ends within
  // 5% of its seconds only when one pass is finer than that, so the coarse-grained
  // algorithms run with finer passes than their defaults: SPPM traces 20,000 photons per pass
  // (about 25 ms here), progressive radiosity shoots 16 patches per pass, and photon mapping
  // gathers with one ray per camera sample (a pass of 1 sample per pixel with 8 gather rays
  // takes about 0.6 s at this resolution, longer than the shorter budget allows). The
  // references are the committed pins (docs/references.md), so no reference is rendered:
  // measured at 5 min 36 s on 2 cores (docs/performance.md, "The matrix harness"). The
  // scenes of hard light transport (door-ajar, glass-table) have their own shipped matrix,
  // scenes/matrices/light-transport.json, which would double this one's time.
  const json config = {
      {"format", 1},
      {"name", "default"},
      {"scenes",
       {"cornell-box.json", "cornell-spheres.json", "furnace.json", "caustic-point.json",
        "glossy-plates.json"}},
      {"resolution", {128, 128}},
      {"algorithms",
       {{{"name", "path"}},
        {{"name", "whitted"}},
        {{"name", "photon"}, {"settings", {{"gather_rays", 1}}}},
        {{"name", "sppm"}, {"settings", {{"photons_per_pass", 20000}}}},
        {{"name", "radiosity"}, {"settings", {{"shots_per_pass", 16}}}},
        {{"name", "radiosity"},
         {"label", "radiosity-hierarchical"},
         {"settings", {{"solver", "hierarchical"}}}},
        {{"name", "bdpt"}},
        {{"name", "mlt"}}}},
      {"budgets", {{{"samples", 4}}, {{"samples", 16}}, {{"seconds", 1.0}}, {{"seconds", 3.0}}}},
      {"seeds", {1, 2}},
      {"reference", {{"pinned", "references"}}},
      {"target_rel_mse", 1e-2}};
  return parse_matrix_config(config, "(embedded default matrix)", scenes_folder);
}

bool AlgorithmVariant::is_peer() const {
  return names_peer_renderer(algorithm);
}

FeatureSet AlgorithmVariant::supported_features() const {
  return is_peer() ? find_peer_renderer(algorithm).supported
                   : find_algorithm(algorithm).info().supported;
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
