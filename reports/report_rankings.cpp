// The per-scene ranking tables: one per budget, from results.json `derived` (the rules are
// harness/matrix_ranking.h's; docs/report.md describes the tables).
#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <string_view>
#include <vector>

#include "common/counted.h"
#include "reports/html_escape.h"
#include "reports/report_tables.h"
#include "reports/table_cells.h"

namespace gibench {

using nlohmann::json;

namespace {

constexpr const char* kEqualTimeRule =
    "Equal time: the error at exactly the budget (prepare + render; interpolated log–log "
    "between the checkpoints around it where one pass overshoots); variants within 10× the "
    "reference's noise floor share one tie, never a win; “=” shares a rank where the "
    "per-seed relMSE ranges (min – max) overlap; cells that cannot fit the budget are listed, "
    "not ranked.";
constexpr const char* kEqualSamplesRule =
    "Equal samples: the final error after exactly the budget's passes, ranked only among "
    "variants whose pass is one sample per pixel (the others are listed, not ranked); "
    "variants within 10× the reference's noise floor share one tie, never a win; “=” shares "
    "a rank where the per-seed relMSE ranges (min – max) overlap.";

// A ranking entry's `rank`: a whole number that fits an int, else none. results.json is input,
// and converting a double outside int's range (1e30) to int is undefined behaviour.
std::optional<int> rank_of(const json& entry) {
  const double rank = json_number(entry, "rank");
  if (!(rank >= std::numeric_limits<int>::min() && rank <= std::numeric_limits<int>::max()) ||
      rank != std::floor(rank))
    return std::nullopt;
  return static_cast<int>(rank);
}

std::string plain_seconds(double seconds) {
  return std::isfinite(seconds) ? fmt::format("{:.3g} s", seconds) : kMissingValue;
}

// An equal-time ranking compares times; when its cells ran on different CPU models (a
// distributed run, docs/distributed.md) they are not comparable, and the table says so with
// the models (derived.equal_time_machines).
std::string mixed_cpu_warning(const ReportScene& scene, const ReportBudget& budget, int columns) {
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
  return fmt::format("<tr class=\"warning\"><td colspan=\"{}\">", columns) +
         "Not comparable: these cells ran on different CPU models (" + escape_html(models) +
         "); pin the scene to one node type (gibench slurm --constraint)</td></tr>";
}

std::string label_of(const json& entry) {
  return json_string(entry, "label");
}

// bias² / variance over seeds (MSE), with the bias share; "—" with the reason as a tooltip
// when the split is not available (one seed, no images).
std::string bias_variance_cell(const json& entry) {
  const json split = entry.is_object() ? entry.value("bias_variance", json()) : json();
  const double bias = json_number(split, "bias_squared"), variance = json_number(split, "variance");
  const double mse = json_number(split, "mean_mse");
  if (!std::isfinite(bias) || !std::isfinite(variance)) {
    const std::string why =
        split.is_object() ? json_string(split, "problem") : "not in these results";
    return "<td class=\"num\" title=\"" + escape_html(why) + "\">" + kMissingValue + "</td>";
  }
  const std::string share = mse > 0.0 ? fmt::format(" ({:.0f}% bias)", 100.0 * bias / mse) : "";
  return "<td class=\"num\" title=\"mean MSE " + format_number(mse) + " over " +
         std::to_string(split.value("seeds", 0)) + " seeds = bias² + variance\">" +
         format_number(bias) + " / " + format_number(variance) + share + "</td>";
}

std::string spread_cell(const json& entry, const char* key,
                        std::string (*format)(double) = format_number) {
  const json spread = entry.value(key, json::object());
  return number_cell(format_spread(json_number(spread, "mean"), json_number(spread, "min"),
                                   json_number(spread, "max"), format));
}

// Every number of a variant at the budget, from the mean relMSE to the passes; the cost only
// at a time budget (an equal-samples entry holds no times: the cost table has them).
std::string number_cells(const json& entry, double floor, bool equal_time) {
  return error_cell(json_number(entry, "mean_rel_mse"), floor) +
         number_cell(format_number(json_number(entry, "min_rel_mse")) + " – " +
                     format_number(json_number(entry, "max_rel_mse"))) +
         number_cell(format_number(json_number(entry, "mean_rel_mse_trimmed"))) +
         number_cell(format_number(json_number(entry, "mean_mape"))) + bias_variance_cell(entry) +
         (equal_time ? spread_cell(entry, "cost_seconds", plain_seconds) : "") +
         spread_cell(entry, "passes");
}

std::string joined(const std::vector<std::string>& notes) {
  std::string out;
  for (const std::string& note : notes) out += (out.empty() ? "" : "; ") + note;
  return out;
}

// How the compared error of an equal-time variant was obtained, when not measured at the
// budget itself.
std::vector<std::string> at_budget_notes(const json& entry, const json& conclusions) {
  std::vector<std::string> notes;
  const json at = entry.value("at_budget", json::object());
  const size_t seeds = entry.value("seeds", size_t{0});
  const size_t interpolated = at.is_object() ? at.value("interpolated_seeds", size_t{0}) : 0;
  const size_t not_recorded = at.is_object() ? at.value("not_recorded_seeds", size_t{0}) : 0;
  if (interpolated > 0) {
    const json passes = at.value("passes", json::object());
    notes.push_back(
        fmt::format("error interpolated at {:g} s in {} of {}; {} passes at the "
                    "budget (mean over seeds)",
                    json_number(conclusions, "seconds"), interpolated, counted(seeds, "seed"),
                    format_number(json_number(passes, "mean"))));
  }
  if (not_recorded > 0)
    notes.push_back(
        fmt::format("budget outcome not recorded in {} of {} (older results): final error, at the "
                    "run's own cost",
                    not_recorded, counted(seeds, "seed")));
  return notes;
}

std::string ranked_row(const json& entry, const json& conclusions, bool equal_time,
                       const std::string& previous, const std::map<int, int>& rank_counts,
                       double floor) {
  std::vector<std::string> notes;
  std::string rank_text = "tie", row_class = " class=\"noise-tie\"";
  if (json_string(entry, "standing") == "tie_within_reference_noise") {
    notes.push_back("tie within reference noise: mean relMSE below 10× the floor (" +
                    format_number(floor) + "), not a win");
  } else {
    row_class.clear();
    const int rank = rank_of(entry).value_or(0);
    const auto count = rank_counts.find(rank);
    rank_text = (count != rank_counts.end() && count->second > 1 ? "=" : "") + std::to_string(rank);
    const std::string separation = json_string(entry, "separation_from_previous");
    if (separation == "overlapping")
      notes.push_back("not separated from " + escape_html(previous) +
                      ": per-seed relMSE ranges overlap");
    else if (separation == "one_seed")
      notes.push_back("not separated from " + escape_html(previous) +
                      ": one seed, no spread over seeds to compare");
  }
  if (equal_time)
    for (const std::string& note : at_budget_notes(entry, conclusions)) notes.push_back(note);
  return "<tr" + row_class + ">" + number_cell(rank_text) + text_cell(label_of(entry)) +
         number_cells(entry, floor, equal_time) + "<td>" + joined(notes) + "</td></tr>";
}

std::string not_ranked_row(const json& entry, const json& conclusions, bool equal_time,
                           double floor) {
  const std::string because = json_string(entry, "not_ranked_because");
  std::string note;
  if (because == "pass_is_not_sample_per_pixel") {
    note = "not ranked: one pass is " + escape_html(json_string(entry, "pass_unit"));
  } else if (because == "over_budget") {
    const json cost = entry.value("minimum_cost_seconds", json::object());
    const std::string low = plain_seconds(json_number(cost, "min")),
                      high = plain_seconds(json_number(cost, "max"));
    note = fmt::format("cannot fit {:g} s: minimum cost {}", json_number(conclusions, "seconds"),
                       low == high ? low : low + " – " + high);
    const size_t over = entry.value("over_budget_seeds", size_t{0}),
                 seeds = entry.value("seeds", size_t{0});
    if (over < seeds) note += fmt::format(" in {} of {} seeds", over, seeds);
    note += "; errors at the run's own cost, past the budget";
  } else {
    note = "not ranked: no error recorded";
  }
  return "<tr class=\"not-ranked\">" + number_cell(kMissingValue) + text_cell(label_of(entry)) +
         number_cells(entry, floor, equal_time) + "<td>" + note + "</td></tr>";
}

std::string ranking_table(const ReportScene& scene, const ReportBudget& budget) {
  const json& conclusions = scene.conclusions_at(budget);
  const bool equal_time = budget.equal_time;
  const int columns = equal_time ? 10 : 9;
  std::string out = "<div class=\"ranking-block\"><table class=\"ranking\"><caption>" +
                    std::string(equal_time ? "Equal time: " : "Equal samples: ") +
                    escape_html(budget.label) + "</caption><tr>";
  for (const char* name :
       {"rank", "variant", "mean relMSE", "relMSE min – max over seeds", "trimmed relMSE", "MAPE",
        "bias² / variance (MSE)", "cost (prepare + render)", "passes", "note"})
    if (equal_time || std::string_view(name) != "cost (prepare + render)")
      out += std::string("<th>") + name + "</th>";
  out += "</tr>";
  const std::string colspan = fmt::format("<tr><td colspan=\"{}\">", columns);
  if (equal_time) out += mixed_cpu_warning(scene, budget, columns);
  if (conclusions.is_array()) {
    out += colspan +
           "These conclusions were derived by an older gibench; re-derive them with "
           "<code>gibench merge DIR --out DIR</code> on this folder.</td></tr>";
  } else if (!conclusions.is_object()) {
    out += colspan + "no ok cells</td></tr>";
  } else {
    const double floor = json_number(conclusions, "noise_floor_rel_mse");
    const json ranking = conclusions.value("ranking", json::array());
    const json not_ranked = conclusions.value("not_ranked", json::array());
    if (ranking.empty()) out += colspan + "nothing ranked</td></tr>";
    std::map<int, int> rank_counts;
    for (const json& entry : ranking)
      if (entry.is_object() && entry.value("rank", json()).is_number_integer() && rank_of(entry))
        ++rank_counts[*rank_of(entry)];
    std::string previous;
    for (const json& entry : ranking) {
      if (!entry.is_object()) continue;
      out += ranked_row(entry, conclusions, equal_time, previous, rank_counts, floor);
      previous = label_of(entry);
    }
    if (!not_ranked.empty())
      out += fmt::format("<tr class=\"not-ranked-head\"><th colspan=\"{}\">", columns) +
             "Listed, not ranked</th></tr>";
    for (const json& entry : not_ranked)
      if (entry.is_object()) out += not_ranked_row(entry, conclusions, equal_time, floor);
  }
  return out + "</table>" + rule_line(equal_time ? kEqualTimeRule : kEqualSamplesRule) + "</div>";
}

}  // namespace

std::string ranking_tables(const ReportData& data, size_t scene_index) {
  const ReportScene& scene = data.scenes[scene_index];
  std::string out = "<div class=\"rankings\">";
  for (bool equal_time : {true, false})
    for (const ReportBudget& budget : data.budgets)
      if (budget.equal_time == equal_time) out += ranking_table(scene, budget);
  return out + "</div>";
}

}  // namespace gibench
