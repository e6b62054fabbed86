#include "reports/report_tables.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "reports/html_escape.h"
#include "reports/table_cells.h"

namespace gibench {

using nlohmann::json;

std::string time_to_target_table(const ReportData& data, size_t scene_index) {
  const ReportScene& scene = data.scenes[scene_index];
  std::string out = "<table><caption>Time to relMSE " + format_number(data.target_rel_mse) +
                    " and convergence slope (log relMSE per log prepare + render time)</caption>" +
                    header_row({"variant", "mean prepare + render time to target",
                                "seeds reaching it", "slope", "95% CI ±", "seeds in fit"});
  const json empty = json::object();
  const json& times =
      scene.derived.contains("time_to_target") ? scene.derived["time_to_target"] : empty;
  const json& slopes =
      scene.derived.contains("convergence_slope") ? scene.derived["convergence_slope"] : empty;
  for (const std::string& variant : data.variants) {
    if (!times.contains(variant) && !slopes.contains(variant)) continue;
    const json& t = times.contains(variant) ? times[variant] : empty;
    const json& s = slopes.contains(variant) ? slopes[variant] : empty;
    out +=
        "<tr>" + text_cell(variant) + number_cell(format_seconds(json_number(t, "mean_seconds"))) +
        number_cell(t.is_object() ? fmt::format("{} of {}", t.value("seeds_reaching_target", 0),
                                                t.value("seeds", 0))
                                  : kMissingValue) +
        number_cell(format_number(json_number(s, "mean"))) +
        number_cell(format_number(json_number(s, "ci95_half_width"))) +
        number_cell(s.is_object() ? std::to_string(s.value("seeds", 0)) : kMissingValue) + "</tr>";
  }
  return out + "</table>" +
         rule_line(
             "Per seed, its largest-budget cell: the prepare + render time at which relMSE first "
             "reaches the target, interpolated log–log between the checkpoints around it, and "
             "the least-squares slope of log relMSE against log prepare + render time over its "
             "checkpoints; mean over seeds, 95% Student-t half-width.");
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
      ValueSpread passes, prepare, render, rays, memory, error, ssim;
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
      out += "<tr" + status_class + ">" + text_cell(variant) + text_cell(data.budgets[b].label) +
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
      out += number_cell(format_number(passes.mean())) +
             number_cell(format_seconds(prepare.mean())) +
             number_cell(format_seconds(render.mean())) +
             number_cell(total > 0.0 ? fmt::format("{:.0f}%", 100.0 * prepare.mean() / total)
                                     : kMissingValue) +
             number_cell(format_number(rays.mean())) +
             number_cell(render.mean() > 0.0 ? format_number(rays.mean() / render.mean())
                                             : kMissingValue) +
             number_cell(format_bytes(memory.mean())) + number_cell(format_bytes(peak_rss)) +
             "<td class=\"num" + std::string(nonfinite > 0 ? " bad" : "") + "\">" +
             format_number(nonfinite) + "</td>" + error_cell(error.mean(), floor) +
             number_cell(format_number(error.min) + " – " + format_number(error.max)) +
             number_cell(format_number(ssim.mean())) + "</tr>";
    }
  }
  return out + "</table>" +
         rule_line(
             "Means over the seeds that ran; errors over the ok ones, each the final image's at "
             "the run's own cost (prepare + render), which for a time budget may lie past the "
             "budget: the rankings compare the error at the budget.");
}

std::string unfinished_cells_table(const ReportData& data, size_t scene_index) {
  std::string rows;
  for (const ReportCell* cell : data.scene_cells(scene_index)) {
    if (cell->status == "ok") continue;
    std::string features;
    for (const std::string& f : cell->missing_features)
      features += (features.empty() ? "" : ", ") + f;
    rows += "<tr class=\"" + std::string(cell->status == "failed" ? "failed" : "not-applicable") +
            "\">" + text_cell(cell->label) + text_cell(cell->budget_label) +
            number_cell(std::to_string(cell->seed)) +
            text_cell(cell->status == "failed" ? "failed" : "not applicable") +
            text_cell(cell->reason) + text_cell(features) + "</tr>";
  }
  if (rows.empty()) return "";
  return "<table class=\"unfinished\"><caption>Cells that are not applicable or failed</caption>" +
         header_row({"variant", "budget", "seed", "status", "reason", "missing features"}) + rows +
         "</table>" +
         rule_line("Every cell that gave no result, with its reason; none of them is ranked.");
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
  // A pinned reference is committed to the repository (docs/references.md); the others
  // live in the reference store.
  out += row("origin", at({"pinned"}) == json(true)
                           ? "pinned: committed to the repository (docs/references.md)"
                           : "reference store");
  out += row("algorithm", text(at({"algorithm", "name"})));
  if (at({"algorithm", "formula"}).is_string())
    out += row("closed form", text(at({"algorithm", "formula"})));
  out += row("settings", text(at({"algorithm", "settings"})));
  out += row("samples per pixel", text(at({"passes"})));
  out += row("seed", text(at({"seed"})));
  out += row("resolution", text(at({"resolution"})));
  out += row("time (scene build + prepare + render)", format_seconds(seconds));
  out += row("code version", text(at({"provenance", "code_version"})));
  out += row("built on", text(at({"provenance", "host"})) + ", " + text(at({"provenance", "cpu"})) +
                             ", " + text(at({"provenance", "started_at"})));
  out += row("scene content hash (xxh3)", text(at({"scene", "content_hash_xxh3"})));
  out += row(at({"pinned"}) == json(true) ? "pin key" : "store key", text(at({"key"})));
  out += row("mean relative standard error",
             format_number(json_number(p, "noise_mean_relative_standard_error")));
  out += "<tr><th>noise floor (relMSE)</th><td class=\"num\">" +
         format_number(r.noise_floor_rel_mse) +
         " — errors below 10× it cannot be told apart from the reference's own noise: they are "
         "marked <span class=\"floor-mark\">" +
         kReferenceNoiseMark + "</span> and tie, never win</td></tr>";
  out += row("folder", r.folder.string());
  return out + "</table>" +
         rule_line(
             "The reference every cell of this scene was measured against, as its "
             "provenance.json records it; its noise floor is the square of its mean "
             "relative standard error.");
}

std::string peer_table(const ReportData& data) {
  struct PeerRow {
    json first;
    size_t cells = 0;
    double load = 0.0, warmup = 0.0;
  };
  std::map<std::string, PeerRow> rows;  // by label
  for (const ReportCell& cell : data.cells) {
    if (!cell.peer.is_object()) continue;
    PeerRow& row = rows[cell.label];
    if (row.cells == 0) row.first = cell.peer;
    ++row.cells;
    row.load += json_number(cell.peer, "load_seconds");
    row.warmup += json_number(cell.peer, "warmup_seconds");
  }
  if (rows.empty()) return "";
  std::string body;
  for (const auto& [label, row] : rows) {
    const json& p = row.first;
    const double n = static_cast<double>(row.cells);
    body += "<tr>" + text_cell(label) + text_cell(json_text(p.value("name", json()))) +
            text_cell(json_text(p.value("version", json())) + " (Dr.Jit " +
                      json_text(p.value("drjit_version", json())) + ")") +
            text_cell(json_text(p.value("variant", json()))) +
            number_cell(format_seconds(row.load / n)) +
            number_cell(format_seconds(row.warmup / n)) + "</tr>";
  }
  return "<table class=\"peers\"><caption>Peer renderers</caption>" +
         header_row({"variant", "peer", "version", "Mitsuba variant", "mean scene load",
                     "mean warm-up render"}) +
         body + "</table>" +
         rule_line(
             "Another renderer on the same exported scene, budgets and references "
             "(docs/peers.md). Its cost is its renders alone: its scene load and one "
             "warm-up render (kernel compilation) come before its clock and are shown here, "
             "whereas gibench's algorithms include their prepare. Its film holds only "
             "means, so its per-pixel variance is not estimated.");
}

std::string machine_table(const ReportData& data) {
  std::string out = "<table class=\"machine\">";
  for (const auto& [key, value] : data.machine.items()) {
    if (value.is_object()) {
      for (const auto& [inner, v] : value.items())
        out += "<tr><th>" + escape_html(key + " / " + inner) + "</th>" + text_cell(json_text(v)) +
               "</tr>";
    } else {
      out += "<tr><th>" + escape_html(key) + "</th>" + text_cell(json_text(value)) + "</tr>";
    }
  }
  return out + "</table>" +
         rule_line(
             "As results.json <code>machine</code> records it: the machine that assembled "
             "the results; each cell names its own host and CPU.");
}

}  // namespace gibench
