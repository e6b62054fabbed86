// The summary across scenes: status counts, the winner per scene and budget, and each
// variant's mean rank per budget (from results.json `derived`, docs/report.md).
#include <fmt/format.h>

#include <map>

#include "common/counted.h"
#include "reports/html_escape.h"
#include "reports/report_tables.h"
#include "reports/table_cells.h"

namespace gibench {

using nlohmann::json;

namespace {

constexpr const char* kWinnerRule =
    "A win is one variant alone at rank 1: its mean relMSE at least 10× the reference's noise "
    "floor and its per-seed range clear of the next variant's; otherwise the cell names the "
    "tie. Variants listed but not ranked at a budget (docs/report.md) never win it.";
constexpr const char* kMeanRankRule =
    "Mean rank per budget over the scenes that ranked the variant (a shared “=” rank counts as "
    "its number); never averaged across budgets, so equal-time and equal-sample ranks stay "
    "apart. Scenes where the variant was in the tie within reference noise, or listed but not "
    "ranked, are counted beside the mean, not in it.";

std::string budget_header(const ReportBudget& b) {
  return "<th>" + std::string(b.equal_time ? "time " : "samples ") + escape_html(b.label) + "</th>";
}

std::string label_list(const json& labels, const char* separator) {
  std::string out;
  if (labels.is_array())
    for (const json& label : labels)
      if (label.is_string()) out += (out.empty() ? "" : separator) + label.get<std::string>();
  return out;
}

double error_of(const json& conclusions, const std::string& label) {
  for (const json& entry : conclusions.value("ranking", json::array()))
    if (entry.is_object() && json_string(entry, "label") == label)
      return json_number(entry, "mean_rel_mse");
  return std::nan("");
}

// The winner cell of one scene and budget, as derived (harness/matrix_ranking.h).
std::string winner_cell(const json& conclusions) {
  if (conclusions.is_array()) return "<td>older conclusions: re-derive (see the scene)</td>";
  if (!conclusions.is_object()) return "<td>" + std::string(kMissingValue) + "</td>";
  const json winner = conclusions.value("winner", json::object());
  const std::string kind = winner.is_object() ? json_string(winner, "kind") : "";
  const json labels = winner.is_object() ? winner.value("labels", json::array()) : json::array();
  if (kind == "tie_within_reference_noise")
    return "<td class=\"below-floor\">tie within reference noise (" +
           escape_html(label_list(labels, ", ")) + ")</td>";
  if (kind == "not_separated")
    return "<td class=\"not-separated\">not separated: " + escape_html(label_list(labels, " = ")) +
           "</td>";
  if (kind == "win" || kind == "only_variant_ranked") {
    const std::string label = label_list(labels, ", ");
    return "<td>" + escape_html(label) + " (" + format_number(error_of(conclusions, label)) +
           (kind == "win" ? "" : "; the only variant ranked") + ")</td>";
  }
  return "<td>nothing ranked</td>";
}

// One variant's standing at one budget over the scenes.
struct Standing {
  ValueSpread rank;
  size_t noise_ties = 0, not_ranked = 0;
};

std::string standing_cell(const Standing& s) {
  std::string text = s.rank.n
                         ? fmt::format("{:.2f} ({})", s.rank.mean(), counted(s.rank.n, "scene"))
                         : std::string(kMissingValue);
  if (s.noise_ties) text += fmt::format("; tie within reference noise in {}", s.noise_ties);
  if (s.not_ranked) text += fmt::format("; not ranked in {}", s.not_ranked);
  return number_cell(text);
}

}  // namespace

std::string summary_tables(const ReportData& data) {
  std::string out =
      "<p>" +
      fmt::format("{} of {} cells finished{}", data.cells_finished, data.cells_expected,
                  data.complete ? "" : " — the run is incomplete") +
      ": " +
      fmt::format("{} ok, {} failed, {} not applicable.", data.summary.value("ok", 0),
                  data.summary.value("failed", 0), data.summary.value("not_applicable", 0)) +
      "</p>";
  out +=
      "<table class=\"summary\"><caption>Winner per scene and budget (lowest mean relMSE at "
      "the budget)</caption><tr><th>scene</th>";
  for (const ReportBudget& b : data.budgets) out += budget_header(b);
  out += "</tr>";
  std::map<std::string, std::map<size_t, Standing>> standings;  // variant → budget → …
  for (size_t s = 0; s < data.scenes.size(); ++s) {
    const ReportScene& scene = data.scenes[s];
    out += "<tr><td><a href=\"#scene-" + std::to_string(s) + "\">" +
           escape_html(scene.display_name) + "</a></td>";
    for (size_t b = 0; b < data.budgets.size(); ++b) {
      const json& conclusions = scene.conclusions_at(data.budgets[b]);
      out += winner_cell(conclusions);
      if (!conclusions.is_object()) continue;
      for (const json& entry : conclusions.value("ranking", json::array())) {
        if (!entry.is_object()) continue;
        Standing& standing = standings[json_string(entry, "label")][b];
        if (entry.value("rank", json()).is_number())
          standing.rank.add(entry["rank"].get<double>());
        else
          ++standing.noise_ties;
      }
      for (const json& entry : conclusions.value("not_ranked", json::array()))
        if (entry.is_object()) ++standings[json_string(entry, "label")][b].not_ranked;
    }
    out += "</tr>";
  }
  out += "</table>" + rule_line(kWinnerRule);
  out +=
      "<table class=\"summary\"><caption>Mean rank per budget over scenes (1 = lowest "
      "error)</caption><tr><th>variant</th>";
  for (const ReportBudget& b : data.budgets) out += budget_header(b);
  out += "</tr>";
  for (const std::string& variant : data.variants) {
    out += "<tr>" + text_cell(variant);
    for (size_t b = 0; b < data.budgets.size(); ++b) out += standing_cell(standings[variant][b]);
    out += "</tr>";
  }
  return out + "</table>" + rule_line(kMeanRankRule);
}

}  // namespace gibench
