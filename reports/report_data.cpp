#include "reports/report_data.h"

#include <fmt/format.h>

#include <algorithm>
#include <set>

#include "common/input_error.h"
#include "common/json_reader.h"

namespace gibench {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr int kSupportedSchemaVersion = 1;

std::optional<double> optional_number(JsonObject& object, std::string_view key) {
  const auto value = object.optional(key);
  if (!value || value->json().is_null()) return std::nullopt;
  return value->as_double();
}

// The algorithm's own memory: `peak_bytes` (photon maps, SPPM state) or the sum of the
// members of `bytes` (radiosity's mesh, locator, solver…), whichever the algorithm reports.
std::optional<double> algorithm_bytes(const json& stats) {
  if (!stats.is_object()) return std::nullopt;
  if (auto it = stats.find("peak_bytes"); it != stats.end() && it->is_number())
    return it->get<double>();
  if (auto it = stats.find("bytes"); it != stats.end() && it->is_object()) {
    double sum = 0.0;
    bool any = false;
    for (const auto& [key, value] : it->items())
      if (value.is_number()) {
        sum += value.get<double>();
        any = true;
      }
    if (any) return sum;
  }
  return std::nullopt;
}

ReportCheckpoint read_checkpoint(const JsonValue& value) {
  JsonObject o = value.as_object();
  ReportCheckpoint c;
  c.passes = static_cast<uint64_t>(o.required("passes").as_int64(Range::at_least(0)));
  c.render_seconds = o.get_double("render_seconds", Range::at_least(0));
  c.total_seconds = o.get_double("total_seconds", Range::at_least(0));
  JsonObject metrics = o.required("metrics", "an object of metrics").as_object();
  c.rel_mse = metrics.get_double("rel_mse", Range::at_least(0));
  c.below_noise_floor = o.get_bool_or("below_reference_noise_floor", false);
  return c;
}

ReportCell read_cell(const JsonValue& value) {
  JsonObject o = value.as_object();
  ReportCell cell;
  cell.id = o.get_nonempty_string("id");
  cell.algorithm = o.get_nonempty_string("algorithm");
  cell.label = o.get_nonempty_string("label");
  cell.budget_label = o.get_nonempty_string("budget_label");
  cell.scene_index = static_cast<size_t>(o.required("scene_index").as_int64(Range::at_least(0)));
  cell.budget_index = static_cast<size_t>(o.required("budget_index").as_int64(Range::at_least(0)));
  cell.seed = static_cast<uint64_t>(o.required("seed").as_int64(Range::at_least(0)));
  cell.status = o.get_nonempty_string("status");
  if (cell.status != "ok" && cell.status != "failed" && cell.status != "not_applicable")
    o.required("status").fail_expected("one of ok, failed, not_applicable");
  cell.reason = o.get_string_or("reason", "");
  if (const auto missing = o.optional("missing_features"))
    for (const JsonValue& feature : missing->as_array())
      cell.missing_features.push_back(feature.as_string());

  // A cell ran when it has checkpoints; an ok cell must have them.
  const auto checkpoints = o.optional("checkpoints");
  if (!checkpoints) {
    if (cell.status == "ok") o.required("checkpoints", "the checkpoints of an ok cell");
    return cell;
  }
  cell.ran = true;
  for (const JsonValue& c : checkpoints->as_array(1))
    cell.checkpoints.push_back(read_checkpoint(c));
  cell.prepare_seconds = o.get_double("prepare_seconds", Range::at_least(0));
  cell.render_seconds = o.get_double("render_seconds", Range::at_least(0));
  cell.passes = static_cast<uint64_t>(o.required("passes").as_int64(Range::at_least(0)));
  cell.pass_unit = o.get_string_or("pass_unit", "pass");
  cell.nonfinite_samples =
      static_cast<uint64_t>(o.required("nonfinite_samples").as_int64(Range::at_least(0)));
  cell.process_peak_rss_bytes = optional_number(o, "process_peak_rss_bytes");
  if (const auto stats = o.optional("stats")) {
    const json& s = stats->json();
    if (s.is_object() && s.contains("rays_cast") && s["rays_cast"].is_number())
      cell.rays_cast = s["rays_cast"].get<double>();
    cell.algorithm_bytes = algorithm_bytes(s);
  }
  const JsonValue final_metrics = o.required("final_metrics", "an object of metrics");
  final_metrics.as_object().get_double("rel_mse", Range::at_least(0));
  cell.final_metrics = final_metrics.json();
  if (const auto settings = o.optional("settings")) {
    settings->as_object();
    cell.settings = settings->json();
  }
  JsonObject reference = o.required("reference", "the reference used").as_object();
  cell.reference_folder = reference.get_nonempty_string("folder");
  cell.noise_floor_rel_mse =
      reference.get_double_or("noise_floor_rel_mse", 0.0, Range::at_least(0));
  if (const auto images = o.optional("images"))
    cell.exr = images->as_object().get_string_or("exr", "");
  if (const auto peer = o.optional("peer")) {
    peer->as_object();
    cell.peer = peer->json();
  }
  return cell;
}

// provenance.json beside the reference EXR; a missing or unreadable one is reported in the
// page, not an error (a reference store can be cleaned after the run).
ReportReference read_reference(const fs::path& folder, double noise_floor) {
  ReportReference r;
  r.folder = folder;
  r.noise_floor_rel_mse = noise_floor;
  std::string why;
  const auto text = try_read_text_file(folder / "provenance.json", &why);
  if (!text) {
    r.problem = "cannot read " + (folder / "provenance.json").string() + ": " + why;
    return r;
  }
  try {
    r.provenance = parse_json_text(*text, (folder / "provenance.json").string());
  } catch (const InputError& e) {
    r.problem = e.what();
    return r;
  }
  if (!fs::is_regular_file(folder / "reference.exr")) {
    r.problem = (folder / "reference.exr").string() + " is missing";
    return r;
  }
  r.found = true;
  return r;
}

}  // namespace

std::vector<const ReportCell*> ReportData::group(size_t scene, const std::string& variant,
                                                 size_t budget) const {
  std::vector<const ReportCell*> out;
  for (size_t i : scenes[scene].cells)
    if (cells[i].label == variant && cells[i].budget_index == budget) out.push_back(&cells[i]);
  std::sort(out.begin(), out.end(),
            [](const ReportCell* a, const ReportCell* b) { return a->seed < b->seed; });
  return out;
}

const json& ReportScene::conclusions_at(const ReportBudget& budget) const {
  static const json absent;
  const char* kind = budget.equal_time ? "equal_time" : "equal_samples";
  const auto by_budget = derived.find(kind);
  if (by_budget == derived.end() || !by_budget->is_object()) return absent;
  const auto it = by_budget->find(budget.label);
  return it != by_budget->end() && (it->is_object() || it->is_array()) ? *it : absent;
}

std::vector<const ReportCell*> ReportData::scene_cells(size_t scene) const {
  std::vector<const ReportCell*> out;
  for (size_t i : scenes[scene].cells) out.push_back(&cells[i]);
  return out;
}

namespace {

// `gibench stress` results (docs/stress.md), checked for what the robustness section reads.
json load_stress_results(const fs::path& file) {
  if (!fs::exists(file)) return nullptr;
  const json root = load_json_file(file);
  const JsonValue root_value(root, file.string());
  JsonObject top = root_value.as_object();
  if (top.get_string("schema") != "gibench-stress/1")
    top.required("schema").fail("is not gibench-stress/1 (a `gibench stress` stress.json)");
  top.required("summary", "an object").as_object();
  for (const JsonValue& entry : top.required("cases", "an array").as_array()) {
    JsonObject c = entry.as_object();
    c.get_string("case");
    const std::string status = c.get_string("status");
    if (status != "pass" && status != "fail" && status != "known_limit" &&
        status != "not_applicable")
      c.required("status").fail("is '" + status +
                                "' (expected pass, fail, known_limit or not_applicable)");
  }
  return root;
}

}  // namespace

ReportData parse_report_results(const json& root, const std::string& file, const fs::path& folder) {
  const JsonValue root_value(root, file);
  JsonObject top = root_value.as_object();

  ReportData data;
  data.folder = folder;
  const int version = top.get_int("schema_version");
  if (version != kSupportedSchemaVersion)
    top.required("schema_version")
        .fail(fmt::format("schema version {} is not supported (this gibench reads {})", version,
                          kSupportedSchemaVersion));
  data.machine = top.required("machine", "an object").as_object().value().json();
  JsonObject config = top.required("config", "the matrix configuration").as_object();
  data.config = config.value().json();
  data.matrix_name = config.get_string_or("name", "matrix");
  data.target_rel_mse = config.get_double_or("target_rel_mse", 0.01, Range::greater_than(0));
  for (const JsonValue& seed : config.required("seeds").as_array())
    data.seeds.push_back(static_cast<uint64_t>(seed.as_int64(Range::at_least(0))));
  for (const JsonValue& budget : config.required("budgets").as_array()) {
    JsonObject b = budget.as_object();
    ReportBudget entry;
    entry.definition = budget.json();
    const std::string kind = b.exactly_one_of({"samples", "seconds"});
    entry.equal_time = kind == "seconds";
    // A sample budget is a whole number of passes, as in the configuration it came from.
    entry.label = entry.equal_time
                      ? fmt::format("{:g}s", b.get_double(kind, Range::greater_than(0)))
                      : fmt::format("{}spp", b.required(kind).as_int64(Range::at_least(1)));
    data.budgets.push_back(entry);
  }
  std::vector<std::string> scene_files;
  for (const JsonValue& scene : config.required("scenes").as_array())
    scene_files.push_back(scene.as_nonempty_string());
  data.cells_expected =
      static_cast<size_t>(top.required("cells_expected").as_int64(Range::at_least(0)));
  data.cells_finished =
      static_cast<size_t>(top.required("cells_finished").as_int64(Range::at_least(0)));
  data.complete = top.get_bool("complete");
  data.summary = top.required("summary", "an object").as_object().value().json();

  const JsonValue cells = top.required("cells", "an array of cell records");
  const auto cell_values = cells.as_array();
  for (size_t i = 0; i < cell_values.size(); ++i) {
    ReportCell cell = read_cell(cell_values[i]);
    if (cell.scene_index >= scene_files.size())
      JsonValue(cell_values[i].json()["scene_index"], file,
                json_child_path(cell_values[i].path(), "scene_index"))
          .fail_expected(
              fmt::format("an index below the {} configured scenes", scene_files.size()));
    if (cell.budget_index >= data.budgets.size())
      JsonValue(cell_values[i].json()["budget_index"], file,
                json_child_path(cell_values[i].path(), "budget_index"))
          .fail_expected(
              fmt::format("an index below the {} configured budgets", data.budgets.size()));
    // The harness's own label wins over the one rebuilt from the configuration.
    data.budgets[cell.budget_index].label = cell.budget_label;
    data.cells.push_back(std::move(cell));
  }

  // Variants in configuration order: the configured labels, or (for "all") first appearance.
  const JsonValue algorithms = config.required("algorithms");
  if (algorithms.json().is_array()) {
    for (const JsonValue& variant : algorithms.as_array()) {
      JsonObject v = variant.as_object();
      const std::string name = v.get_nonempty_string("name");
      data.variants.push_back(v.get_string_or("label", name));
    }
  }
  for (const ReportCell& cell : data.cells)
    if (std::find(data.variants.begin(), data.variants.end(), cell.label) == data.variants.end())
      data.variants.push_back(cell.label);

  const json derived =
      root.contains("derived") && root["derived"].is_object() ? root["derived"] : json::object();
  for (size_t s = 0; s < scene_files.size(); ++s) {
    ReportScene scene;
    scene.file = scene_files[s];
    scene.key = fs::path(scene.file).stem().string();
    scene.display_name = scene.key;
    scene.derived = derived.contains(scene.key) && derived[scene.key].is_object()
                        ? derived[scene.key]
                        : json::object();
    for (size_t i = 0; i < data.cells.size(); ++i)
      if (data.cells[i].scene_index == s) scene.cells.push_back(i);
    data.scenes.push_back(std::move(scene));
  }
  return data;
}

ReportData load_report_data(const fs::path& folder) {
  if (!fs::is_directory(folder))
    throw InputError(folder.string(), "",
                     "is not a folder (give a `gibench matrix` output folder)");
  const fs::path results_file = folder / "results.json";
  if (!fs::is_regular_file(results_file))
    throw InputError(results_file.string(), "",
                     "is missing: the folder is not a `gibench matrix` output");
  ReportData data =
      parse_report_results(load_json_file(results_file), results_file.string(), folder);

  // The files results.json names: each scene's reference (from its first cell that used one)
  // and the stress results beside it.
  for (ReportScene& scene : data.scenes) {
    for (size_t i : scene.cells)
      if (!data.cells[i].reference_folder.empty()) {
        scene.reference =
            read_reference(data.cells[i].reference_folder, data.cells[i].noise_floor_rel_mse);
        break;
      }
    if (scene.reference.found) {
      const json& p = scene.reference.provenance;
      if (p.contains("scene") && p["scene"].is_object() && p["scene"].contains("name") &&
          p["scene"]["name"].is_string() && !p["scene"]["name"].get<std::string>().empty())
        scene.display_name = p["scene"]["name"].get<std::string>();
    } else if (scene.reference.problem.empty()) {
      scene.reference.problem = "no cell of this scene ran, so no reference was used";
    }
  }
  data.stress = load_stress_results(folder / "stress.json");
  return data;
}

}  // namespace gibench
