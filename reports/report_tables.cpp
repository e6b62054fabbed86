#include "reports/report_tables.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "reports/html_escape.h"

namespace gibench {

using nlohmann::json;

namespace {

constexpr const char* kMissing = "—";

std::string cell_text(const std::string& text) {
  return "<td>" + escape_html(text) + "</td>";
}
std::string number_cell(const std::string& formatted) {
  return "<td class=\"num\">" + formatted + "</td>";
}
std::string header_row(std::initializer_list<const char*> names) {
  std::string out = "<tr>";
  for (const char* name : names) out += std::string("<th>") + name + "</th>";
  return out + "</tr>";
}

// A JSON value as table text: strings as they are, anything else as compact JSON (invalid
// UTF-8 replaced rather than thrown on: a report must not fail on a machine string).
std::string json_text(const json& value) {
  if (value.is_string()) return value.get<std::string>();
  if (value.is_null()) return kMissing;
  return value.dump(-1, ' ', false, json::error_handler_t::replace);
}

double json_number(const json& object, const char* key) {
  if (!object.is_object()) return std::nan("");
  const auto it = object.find(key);
  return it != object.end() && it->is_number() ? it->get<double>() : std::nan("");
}

// An error with its noise-floor mark: below the floor, the reference cannot tell it apart
// from zero, so the value is not a measured win.
std::string error_cell(double rel_mse, double noise_floor) {
  if (!std::isfinite(rel_mse)) return number_cell(kMissing);
  if (rel_mse < noise_floor)
    return "<td class=\"num below-floor\" title=\"below the reference's noise floor (" +
           format_number(noise_floor) + "): not distinguishable from the reference\">" +
           format_number(rel_mse) + " <span class=\"floor-mark\">≤ floor</span></td>";
  return number_cell(format_number(rel_mse));
}

struct Mean {
  double sum = 0.0, min = INFINITY, max = -INFINITY;
  size_t n = 0;
  void add(double v) {
    sum += v;
    min = std::min(min, v);
    max = std::max(max, v);
    ++n;
  }
  double mean() const { return n ? sum / static_cast<double>(n) : std::nan(""); }
};

const json& ranking_of(const ReportScene& scene, const ReportBudget& budget) {
  static const json empty = json::array();
  const char* kind = budget.equal_time ? "equal_time" : "equal_samples";
  if (!scene.derived.contains(kind) || !scene.derived[kind].is_object()) return empty;
  const json& by_budget = scene.derived[kind];
  const auto it = by_budget.find(budget.label);
  return it != by_budget.end() && it->is_array() ? *it : empty;
}

// An equal-time ranking compares render times; when its cells ran on different CPU models
// (a distributed run, docs/distributed.md) the times are not comparable, and the table says
// so with the models (derived.equal_time_machines, written by the matrix runner).
std::string mixed_cpu_warning(const ReportScene& scene, const ReportBudget& budget) {
  if (!scene.derived.contains("equal_time_machines")) return "";
  const json& machines = scene.derived["equal_time_machines"];
  if (!machines.is_object() || !machines.contains(budget.label)) return "";
  const json& entry = machines[budget.label];
  if (!entry.is_object() || !entry.value("mixed_cpus", false)) return "";
  std::string models;
  if (entry.contains("cpus") && entry["cpus"].is_array())
    for (const json& cpu : entry["cpus"])
      if (cpu.is_string()) {
        if (!models.empty()) models.append("; ");
        models.append(cpu.get<std::string>());
      }
  return "<tr class=\"warning\"><td colspan=\"3\">Not comparable: these cells ran on "
         "different CPU models (" +
         escape_html(models) +
         "); pin the scene to one node type (gibench slurm --constraint)</td></tr>";
}

}  // namespace

std::string format_number(double value) {
  if (!std::isfinite(value)) return kMissing;
  return fmt::format("{:.3g}", value);
}

std::string format_seconds(double seconds) {
  if (!std::isfinite(seconds)) return kMissing;
  if (seconds < 1e-3) return fmt::format("{:.3g} µs", seconds * 1e6);
  if (seconds < 1.0) return fmt::format("{:.3g} ms", seconds * 1e3);
  return fmt::format("{:.3g} s", seconds);
}

std::string format_bytes(double bytes) {
  if (!std::isfinite(bytes)) return kMissing;
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB"};
  size_t unit = 0;
  while (bytes >= 1024.0 && unit + 1 < std::size(units)) {
    bytes /= 1024.0;
    ++unit;
  }
  return unit == 0 ? fmt::format("{:.0f} B", bytes) : fmt::format("{:.3g} {}", bytes, units[unit]);
}

std::string ranking_tables(const ReportData& data, size_t scene_index) {
  const ReportScene& scene = data.scenes[scene_index];
  const double floor = scene.reference.noise_floor_rel_mse;
  std::string out = "<div class=\"rankings\">";
  for (bool equal_time : {true, false}) {
    for (const ReportBudget& budget : data.budgets) {
      if (budget.equal_time != equal_time) continue;
      out += "<table class=\"ranking\"><caption>" +
             std::string(equal_time ? "Equal time: " : "Equal samples: ") +
             escape_html(budget.label) + "</caption>" +
             header_row({"rank", "variant", "mean relMSE"});
      const json& ranking = ranking_of(scene, budget);
      if (ranking.empty()) out += "<tr><td colspan=\"3\">no ok cells</td></tr>";
      if (equal_time) out += mixed_cpu_warning(scene, budget);
      size_t rank = 0;
      for (const json& entry : ranking) {
        ++rank;
        out += "<tr>" + number_cell(std::to_string(rank)) +
               cell_text(entry.value("label", std::string())) +
               error_cell(json_number(entry, "mean_rel_mse"), floor) + "</tr>";
      }
      out += "</table>";
    }
  }
  return out + "</div>";
}

std::string time_to_target_table(const ReportData& data, size_t scene_index) {
  const ReportScene& scene = data.scenes[scene_index];
  std::string out = "<table><caption>Time to relMSE " + format_number(data.target_rel_mse) +
                    " and convergence slope (log relMSE per log render time)</caption>" +
                    header_row({"variant", "mean render time to target", "seeds reaching it",
                                "slope", "95% CI ±", "seeds in fit"});
  const json empty = json::object();
  const json& times =
      scene.derived.contains("time_to_target") ? scene.derived["time_to_target"] : empty;
  const json& slopes =
      scene.derived.contains("convergence_slope") ? scene.derived["convergence_slope"] : empty;
  for (const std::string& variant : data.variants) {
    if (!times.contains(variant) && !slopes.contains(variant)) continue;
    const json& t = times.contains(variant) ? times[variant] : empty;
    const json& s = slopes.contains(variant) ? slopes[variant] : empty;
    out += "<tr>" + cell_text(variant) +
           number_cell(format_seconds(json_number(t, "mean_seconds"))) +
           number_cell(t.is_object() ? fmt::format("{} of {}", t.value("seeds_reaching_target", 0),
                                                   t.value("seeds", 0))
                                     : kMissing) +
           number_cell(format_number(json_number(s, "mean"))) +
           number_cell(format_number(json_number(s, "ci95_half_width"))) +
           number_cell(s.is_object() ? std::to_string(s.value("seeds", 0)) : kMissing) + "</tr>";
  }
  return out + "</table>";
}

std::string cost_table(const ReportData& data, size_t scene_index) {
  const double floor = data.scenes[scene_index].reference.noise_floor_rel_mse;
  std::string out =
      "<table class=\"costs\"><caption>Cost and counters per variant and budget (means over "
      "the seeds that ran, errors over the ok ones; process peak RSS is the whole process's "
      "high-water mark)</caption>" +
      header_row({"variant", "budget", "ok / cells", "passes", "prepare", "render", "prepare share",
                  "rays", "rays / s", "algorithm memory", "process peak RSS", "NaN/Inf samples",
                  "final relMSE", "min – max", "SSIM"});
  for (const std::string& variant : data.variants) {
    for (size_t b = 0; b < data.budgets.size(); ++b) {
      const auto cells = data.group(scene_index, variant, b);
      if (cells.empty()) continue;
      size_t ok = 0;
      Mean passes, prepare, render, rays, memory, error, ssim;
      double peak_rss = std::nan(""), nonfinite = 0.0;
      bool any_ran = false;
      for (const ReportCell* cell : cells) {
        ok += cell->status == "ok";
        if (!cell->ran) continue;
        any_ran = true;
        passes.add(static_cast<double>(cell->passes));
        prepare.add(cell->prepare_seconds);
        render.add(cell->render_seconds);
        if (cell->rays_cast) rays.add(*cell->rays_cast);
        if (cell->algorithm_bytes) memory.add(*cell->algorithm_bytes);
        if (cell->process_peak_rss_bytes)
          peak_rss = std::isfinite(peak_rss) ? std::max(peak_rss, *cell->process_peak_rss_bytes)
                                             : *cell->process_peak_rss_bytes;
        nonfinite += static_cast<double>(cell->nonfinite_samples);
        // Errors of ok cells only, as the rankings: a failed cell's image is not a result.
        if (cell->status != "ok") continue;
        error.add(json_number(cell->final_metrics, "rel_mse"));
        const double s = json_number(cell->final_metrics, "ssim");
        if (std::isfinite(s)) ssim.add(s);
      }
      const std::string status_class = ok == cells.size() ? "" : " class=\"not-ok\"";
      out += "<tr" + status_class + ">" + cell_text(variant) + cell_text(data.budgets[b].label) +
             number_cell(fmt::format("{} / {}", ok, cells.size()));
      if (!any_ran) {
        out += "<td colspan=\"12\">" +
               escape_html(cells.front()->status == "not_applicable"
                               ? "not applicable: " + cells.front()->reason
                               : "did not run: " + cells.front()->reason) +
               "</td></tr>";
        continue;
      }
      const double total = prepare.mean() + render.mean();
      out +=
          number_cell(format_number(passes.mean())) + number_cell(format_seconds(prepare.mean())) +
          number_cell(format_seconds(render.mean())) +
          number_cell(total > 0.0 ? fmt::format("{:.0f}%", 100.0 * prepare.mean() / total)
                                  : kMissing) +
          number_cell(format_number(rays.mean())) +
          number_cell(render.mean() > 0.0 ? format_number(rays.mean() / render.mean()) : kMissing) +
          number_cell(format_bytes(memory.mean())) + number_cell(format_bytes(peak_rss)) +
          "<td class=\"num" + std::string(nonfinite > 0 ? " bad" : "") + "\">" +
          format_number(nonfinite) + "</td>" + error_cell(error.mean(), floor) +
          number_cell(format_number(error.min) + " – " + format_number(error.max)) +
          number_cell(format_number(ssim.mean())) + "</tr>";
    }
  }
  return out + "</table>";
}

std::string unfinished_cells_table(const ReportData& data, size_t scene_index) {
  std::string rows;
  for (const ReportCell* cell : data.scene_cells(scene_index)) {
    if (cell->status == "ok") continue;
    std::string features;
    for (const std::string& f : cell->missing_features)
      features += (features.empty() ? "" : ", ") + f;
    rows += "<tr class=\"" + std::string(cell->status == "failed" ? "failed" : "not-applicable") +
            "\">" + cell_text(cell->label) + cell_text(cell->budget_label) +
            number_cell(std::to_string(cell->seed)) +
            cell_text(cell->status == "failed" ? "failed" : "not applicable") +
            cell_text(cell->reason) + cell_text(features) + "</tr>";
  }
  if (rows.empty()) return "";
  return "<table class=\"unfinished\"><caption>Cells that are not applicable or failed</caption>" +
         header_row({"variant", "budget", "seed", "status", "reason", "missing features"}) + rows +
         "</table>";
}

std::string reference_table(const ReportData& data, size_t scene_index) {
  const ReportReference& r = data.scenes[scene_index].reference;
  if (!r.found) return "<p class=\"bad\">Reference unavailable: " + escape_html(r.problem) + "</p>";
  const json& p = r.provenance;
  auto row = [](const char* name, const std::string& value) {
    return std::string("<tr><th>") + name + "</th><td>" + escape_html(value) + "</td></tr>";
  };
  const auto text = json_text;
  auto at = [&](std::initializer_list<const char*> path) -> json {
    const json* v = &p;
    for (const char* key : path) {
      if (!v->is_object() || !v->contains(key)) return nullptr;
      v = &(*v)[key];
    }
    return *v;
  };
  const json time = at({"time_seconds"});
  double seconds = 0.0;
  if (time.is_object())
    for (const auto& [key, value] : time.items())
      if (value.is_number()) seconds += value.get<double>();
  std::string out = "<table class=\"provenance\"><caption>Reference provenance</caption>";
  out += row("algorithm", text(at({"algorithm", "name"})));
  out += row("settings", text(at({"algorithm", "settings"})));
  out += row("samples per pixel", text(at({"passes"})));
  out += row("seed", text(at({"seed"})));
  out += row("resolution", text(at({"resolution"})));
  out += row("time (scene build + prepare + render)", format_seconds(seconds));
  out += row("code version", text(at({"provenance", "code_version"})));
  out += row("built on", text(at({"provenance", "host"})) + ", " + text(at({"provenance", "cpu"})) +
                             ", " + text(at({"provenance", "started_at"})));
  out += row("scene content hash (xxh3)", text(at({"scene", "content_hash_xxh3"})));
  out += row("store key", text(at({"key"})));
  out += row("mean relative standard error",
             format_number(json_number(p, "noise_mean_relative_standard_error")));
  out += "<tr><th>noise floor (relMSE)</th><td class=\"num\">" +
         format_number(r.noise_floor_rel_mse) +
         " — errors below it cannot be told apart from the reference's own noise and are marked "
         "<span class=\"floor-mark\">≤ floor</span></td></tr>";
  out += row("folder", r.folder.string());
  return out + "</table>";
}

std::string summary_tables(const ReportData& data) {
  std::string out =
      "<p>" +
      fmt::format("{} of {} cells finished{}", data.cells_finished, data.cells_expected,
                  data.complete ? "" : " — the run is incomplete") +
      ": " +
      fmt::format("{} ok, {} failed, {} not applicable.", data.summary.value("ok", 0),
                  data.summary.value("failed", 0), data.summary.value("not_applicable", 0)) +
      "</p>";
  // Winner per scene and budget.
  out +=
      "<table class=\"summary\"><caption>Lowest mean final relMSE per scene and budget "
      "(equal samples / equal time)</caption><tr><th>scene</th>";
  for (const ReportBudget& b : data.budgets)
    out +=
        "<th>" + std::string(b.equal_time ? "time " : "samples ") + escape_html(b.label) + "</th>";
  out += "</tr>";
  std::map<std::string, std::map<size_t, Mean>> ranks;  // variant → budget → rank over scenes
  for (size_t s = 0; s < data.scenes.size(); ++s) {
    const ReportScene& scene = data.scenes[s];
    out += "<tr><td><a href=\"#scene-" + std::to_string(s) + "\">" +
           escape_html(scene.display_name) + "</a></td>";
    for (size_t b = 0; b < data.budgets.size(); ++b) {
      const json& ranking = ranking_of(scene, data.budgets[b]);
      for (size_t r = 0; r < ranking.size(); ++r)
        ranks[ranking[r].value("label", std::string())][b].add(static_cast<double>(r + 1));
      if (ranking.empty()) {
        out += "<td>" + std::string(kMissing) + "</td>";
        continue;
      }
      const double error = json_number(ranking[0], "mean_rel_mse");
      const bool below = error < scene.reference.noise_floor_rel_mse;
      out += "<td" + std::string(below ? " class=\"below-floor\"" : "") + ">" +
             escape_html(ranking[0].value("label", std::string())) + " (" + format_number(error) +
             (below ? " ≤ floor" : "") + ")</td>";
    }
    out += "</tr>";
  }
  out += "</table>";
  // Mean rank over the scenes that ranked the variant.
  out +=
      "<table class=\"summary\"><caption>Mean rank over scenes (1 = lowest error; scenes a "
      "variant did not run are left out)</caption><tr><th>variant</th>";
  for (const ReportBudget& b : data.budgets)
    out +=
        "<th>" + std::string(b.equal_time ? "time " : "samples ") + escape_html(b.label) + "</th>";
  out += "<th>all budgets</th></tr>";
  for (const std::string& variant : data.variants) {
    out += "<tr>" + cell_text(variant);
    Mean all;
    for (size_t b = 0; b < data.budgets.size(); ++b) {
      const Mean& m = ranks[variant][b];
      if (m.n > 0) all.add(m.mean());
      out += number_cell(m.n ? fmt::format("{:.2f} ({} scenes)", m.mean(), m.n) : kMissing);
    }
    out += number_cell(all.n ? fmt::format("{:.2f}", all.mean()) : kMissing) + "</tr>";
  }
  return out + "</table>";
}

std::string machine_table(const ReportData& data) {
  std::string out = "<table class=\"machine\">";
  for (const auto& [key, value] : data.machine.items()) {
    if (value.is_object()) {
      for (const auto& [inner, v] : value.items())
        out += "<tr><th>" + escape_html(key + " / " + inner) + "</th>" + cell_text(json_text(v)) +
               "</tr>";
    } else {
      out += "<tr><th>" + escape_html(key) + "</th>" + cell_text(json_text(value)) + "</tr>";
    }
  }
  return out + "</table>";
}

}  // namespace gibench
