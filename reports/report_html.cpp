#include "reports/report_html.h"

#include <fmt/format.h>

#include <cmath>

#include "common/metrics.h"
#include "common/reference_noise.h"
#include "reports/convergence.h"
#include "reports/html_escape.h"
#include "reports/report_assets.h"
#include "reports/report_robustness.h"
#include "reports/report_tables.h"

namespace gibench {

using nlohmann::json;

namespace {

json finite_or_null(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

std::string slope_text(double slope) {
  return std::isfinite(slope) ? fmt::format("{:+.2f}", slope) : "—";
}

json scene_page_data(const ReportData& data, size_t s, const SceneImages& images) {
  const ReportScene& scene = data.scenes[s];
  json out = {{"key", scene.key},
              {"name", scene.display_name},
              {"width", images.width},
              {"height", images.height},
              {"noise_floor", scene.reference.noise_floor_rel_mse},
              {"noise_tie_below", kReferenceNoiseFactor * scene.reference.noise_floor_rel_mse},
              {"problem", images.problem}};
  out["reference"] = {{"rgb", images.reference_rgb_packed},
                      {"variance", images.reference_variance_packed},
                      {"exr", images.reference_exr_href}};
  json variants = json::array();
  for (size_t v = 0; v < data.variants.size(); ++v)
    variants.push_back({{"label", data.variants[v]}, {"colour", variant_colour(v)}});
  out["variants"] = variants;

  json budgets = json::array();
  for (size_t b = 0; b < data.budgets.size(); ++b) {
    json list = json::array();
    if (b < images.by_budget.size())
      for (const ViewerImage& image : images.by_budget[b])
        list.push_back({{"variant", image.variant},
                        {"seed", image.seed},
                        {"rgb", image.rgb_packed},
                        {"exr", image.exr_href},
                        {"saturated", image.saturated_values},
                        {"rel_mse", finite_or_null(image.rel_mse)},
                        {"problem", image.problem},
                        {"sigma", image.sigma_packed},
                        {"sigma_seeds", image.sigma_seeds},
                        {"sigma_problem", image.sigma_problem}});
    budgets.push_back({{"label", data.budgets[b].label},
                       {"equal_time", data.budgets[b].equal_time},
                       {"images", list}});
  }
  out["budgets"] = budgets;

  json curves = json::array();
  std::vector<SpeedAccuracyPoint> speed_points;
  json speed = json::array();
  for (size_t v = 0; v < data.variants.size(); ++v) {
    std::vector<const ReportCell*> cells;
    for (const ReportCell* cell : data.scene_cells(s))
      if (cell->label == data.variants[v]) cells.push_back(cell);
    const ConvergenceCurve curve = convergence_curve(cells);
    if (!curve.points.empty()) {
      json points = json::array();
      for (const ConvergencePoint& p : curve.points)
        points.push_back({p.passes, p.mean_total_seconds, p.mean_rel_mse, p.min_rel_mse,
                          p.max_rel_mse, p.below_noise_floor});
      curves.push_back({{"variant", v},
                        {"seeds", curve.seeds},
                        {"slope_samples", finite_or_null(curve.slope_per_sample)},
                        {"slope_time", finite_or_null(curve.slope_per_second)},
                        {"points", points}});
    }
    for (size_t b = 0; b < data.budgets.size(); ++b) {
      double seconds = 0.0, error = 0.0;
      size_t n = 0;
      for (const ReportCell* cell : data.group(s, data.variants[v], b))
        if (cell->status == "ok") {
          seconds += cell->prepare_seconds + cell->render_seconds;
          error += cell->checkpoints.back().rel_mse;
          ++n;
        }
      if (n == 0) continue;
      speed_points.push_back({seconds / static_cast<double>(n), error / static_cast<double>(n)});
      speed.push_back({{"variant", v},
                       {"budget", data.budgets[b].label},
                       {"seconds", speed_points.back().seconds},
                       {"rel_mse", speed_points.back().rel_mse},
                       {"seeds", n},
                       {"pareto", false}});
    }
  }
  for (size_t i : pareto_front(speed_points)) speed[i]["pareto"] = true;
  json front = json::array();
  for (size_t i : pareto_front(speed_points)) front.push_back(i);
  out["convergence"] = curves;
  out["speed"] = {{"points", speed}, {"front", front}};
  return out;
}

// The legend under the plots, as HTML so labels are escaped here and readable without the
// script: colour, label, and the slopes fitted to the plotted curves.
std::string legend_html(const json& scene_data) {
  std::string out =
      "<ul class=\"legend\"><li class=\"legend-title\">Colours in all three plots:</li>";
  for (const json& curve : scene_data["convergence"]) {
    const size_t v = curve["variant"].get<size_t>();
    const json& variant = scene_data["variants"][v];
    auto slope = [&](const char* key) {
      return curve[key].is_number() ? slope_text(curve[key].get<double>()) : std::string("—");
    };
    out += "<li><span class=\"swatch\" style=\"background:" +
           escape_html(variant["colour"].get<std::string>()) + "\"></span>" +
           escape_html(variant["label"].get<std::string>()) + " <span class=\"slope\">slope " +
           slope("slope_samples") + " per sample, " + slope("slope_time") +
           " per second (fit over " + std::to_string(curve["points"].size()) + " checkpoints, " +
           std::to_string(curve["seeds"].get<size_t>()) + " seeds)</span></li>";
  }
  out += "<li><span class=\"swatch floor\"></span>reference noise floor</li>";
  out +=
      "<li><span class=\"swatch tie\"></span>10× the noise floor: below it errors tie (hollow "
      "points)</li>";
  return out + "</ul>";
}

std::string scene_section(const ReportData& data, size_t s, const json& scene_data) {
  const ReportScene& scene = data.scenes[s];
  const std::string n = std::to_string(s);
  std::string out = "<section class=\"scene\" id=\"scene-" + n + "\">";
  out += "<h2>Scene: " + escape_html(scene.display_name) + "</h2>";
  out += "<p class=\"file\">" + escape_html(scene.file) + "</p>";
  out += "<h3>Images</h3>";
  out += "<div class=\"viewer\" data-scene=\"" + n + "\"></div>";
  out +=
      "<noscript><p>The image viewer and plots need JavaScript; the EXR files are in "
      "report-files/ and cells/.</p></noscript>";
  // The legend first, across the width: it names the colours of all three plots.
  out +=
      "<h3>Convergence and speed–accuracy</h3>" + legend_html(scene_data) + "<div class=\"plots\">";
  const char* plots[][2] = {
      {"samples",
       "relMSE against passes (log–log; a pass is one sample per pixel only for path, Whitted "
       "and photon mapping); band: min–max over seeds"},
      {"time", "relMSE against prepare + render time (log–log); band: min–max over seeds"},
      {"speed",
       "Speed–accuracy: prepare + render time against final relMSE, one point per variant and "
       "budget (mean over seeds); ringed points form the Pareto front"}};
  for (const auto& [kind, caption] : plots)
    out += "<figure><canvas class=\"plot\" width=\"440\" height=\"320\" data-scene=\"" + n +
           "\" data-plot=\"" + kind + "\"></canvas><figcaption>" + caption +
           "</figcaption></figure>";
  out += "</div>";
  out += "<h3>Rankings</h3>" + ranking_tables(data, s);
  out += "<h3>Time to target</h3>" + time_to_target_table(data, s);
  out += "<h3>Cost and counters</h3>" + cost_table(data, s);
  out += unfinished_cells_table(data, s);
  out += "<h3>Reference</h3>" + reference_table(data, s);
  return out + "</section>";
}

}  // namespace

std::string variant_colour(size_t variant_index) {
  // Tableau 10: distinguishable, and readable in greyscale print by lightness.
  static constexpr const char* kPalette[] = {"#4e79a7", "#f28e2b", "#e15759", "#76b7b2", "#59a14f",
                                             "#edc948", "#b07aa1", "#ff9da7", "#9c755f", "#bab0ac"};
  return kPalette[variant_index % std::size(kPalette)];
}

json report_page_data(const ReportData& data, const std::vector<SceneImages>& images) {
  json scenes = json::array();
  for (size_t s = 0; s < data.scenes.size(); ++s)
    scenes.push_back(scene_page_data(data, s, images.at(s)));
  return {{"epsilon", kRelativeErrorEpsilon}, {"scenes", scenes}};
}

std::string render_report_html(const ReportData& data, const std::vector<SceneImages>& images,
                               const ReportPageInfo& info) {
  const json page = report_page_data(data, images);
  const std::string title = "gibench report: " + data.matrix_name;
  std::string out =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
      // Offline by construction: nothing may be fetched, whatever a results string holds.
      "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; "
      "img-src data:; style-src 'unsafe-inline'; script-src 'unsafe-inline'\">"
      "<title>" +
      escape_html(title) + "</title><style>";
  out += report_assets::report_css;
  out += "</style></head><body><header><h1>" + escape_html(title) + "</h1><p>Written " +
         escape_html(info.generated_at) + " by gibench " + escape_html(info.generator_version) +
         " from " + escape_html(data.folder.string()) + "; results from code version " +
         escape_html(data.machine.value("code_version", std::string("unknown"))) + ".</p>";
  out += "<nav><a href=\"#summary\">Summary</a>";
  for (size_t s = 0; s < data.scenes.size(); ++s)
    out += " · <a href=\"#scene-" + std::to_string(s) + "\">" +
           escape_html(data.scenes[s].display_name) + "</a>";
  if (!data.stress.is_null()) out += " · <a href=\"#robustness\">Robustness</a>";
  out +=
      " · <a href=\"#machine\">Machine</a> · <a href=\"#configuration\">Configuration</a>"
      "</nav><p class=\"keys\">Viewer keys (on the viewer last clicked): 1–9 choose image A "
      "(1 = reference), Shift + 1–9 image B; s splits A | B (drag the divider), hold f to flip "
      "A and B; + and − zoom, 0 fits; e and Shift + E raise and lower the exposure by half a "
      "stop; m switches the error map (relMSE, signed difference, Z-score); c the crop tool "
      "(or Shift + drag), Esc removes the crop. Drag to pan, wheel to zoom, hover for the "
      "pixel's values (docs/report.md, \"Image viewer\").</p></header>";
  out += robustness_banner(data, info.stress_docs_href);
  out += "<section id=\"summary\"><h2>Summary</h2>" + summary_tables(data) + peer_table(data) +
         "</section>";
  for (size_t s = 0; s < data.scenes.size(); ++s) out += scene_section(data, s, page["scenes"][s]);
  out += robustness_section(data);
  out += "<section id=\"machine\"><h2>Machine and code version</h2>" + machine_table(data) +
         "</section>";
  out += "<section id=\"configuration\"><h2>Matrix configuration</h2><pre>" +
         escape_html(data.config.dump(2, ' ', false, json::error_handler_t::replace)) +
         "</pre></section>";
  out += "<pre id=\"selftest-result\" hidden></pre>";
  out += "<script type=\"application/json\" id=\"gibench-data\">" + json_for_script(page) +
         "</script><script>";
  // One function scope around the script's files (see reports/CMakeLists.txt): they share
  // declarations and leave no globals.
  out += "(function () {\n'use strict';\n";
  for (const std::string_view part :
       {report_assets::dom_helpers_js, report_assets::hdr_image_js, report_assets::error_maps_js,
        report_assets::image_viewer_js, report_assets::viewer_crops_js, report_assets::plots_js,
        report_assets::self_test_js, report_assets::report_main_js})
    out += part;
  out += "})();\n</script></body></html>\n";
  return out;
}

}  // namespace gibench
