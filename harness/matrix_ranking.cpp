#include "harness/matrix_ranking.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/reference_noise.h"

namespace gibench {

using nlohmann::json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

json number_or_null(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

double number_in(const json& object, const char* key, double fallback = kNaN) {
  if (!object.is_object()) return fallback;
  const auto it = object.find(key);
  return it != object.end() && it->is_number() ? it->get<double>() : fallback;
}

std::string string_in(const json& object, const char* key) {
  if (!object.is_object()) return "";
  const auto it = object.find(key);
  return it != object.end() && it->is_string() ? it->get<std::string>() : "";
}

// How a cell's error at the budget was obtained (the cell's `budget_outcome.status`).
enum class Outcome { Exact, WithinTolerance, Interpolated, OverBudget, NotRecorded };

struct CellAtBudget {
  Outcome outcome = Outcome::Exact;
  const json* metrics = nullptr;  // the error at the budget; null when over budget
  const json* final_metrics = nullptr;
  double cost_seconds = 0.0;        // prepare + render of the whole run
  double final_passes = 0.0;        // passes the run did
  double passes_at_budget = kNaN;   // where the compared error holds (fractional if interpolated)
  double seconds_at_budget = kNaN;  // the cost at which it holds (the budget if interpolated)
  double minimum_cost_seconds = kNaN;  // over budget: prepare + the first pass
  bool pass_is_sample_per_pixel = false;
  std::string pass_unit;
};

// The cell's at-budget error, from its `at_budget` and `budget_outcome`
// (docs/results-schema.md). Cells written before those fields existed have a render-only
// time budget: their final error is used, and at a time budget the outcome is NotRecorded.
CellAtBudget at_budget_of(const json& cell, const Budget& budget) {
  CellAtBudget out;
  out.final_metrics = &cell.at("final_metrics");
  out.cost_seconds =
      number_in(cell, "cost_seconds",
                number_in(cell, "prepare_seconds", 0.0) + number_in(cell, "render_seconds", 0.0));
  out.final_passes = number_in(cell, "passes", 0.0);
  out.pass_unit = cell.contains("pass_unit") ? string_in(cell, "pass_unit") : "pass";
  const auto spp = cell.find("pass_is_sample_per_pixel");
  out.pass_is_sample_per_pixel = spp != cell.end() && spp->is_boolean()
                                     ? spp->get<bool>()
                                     : out.pass_unit == "sample per pixel";
  const bool samples = budget.kind == Budget::Kind::Samples;
  const auto at = cell.find("at_budget");
  if (at == cell.end()) {
    out.outcome = samples ? Outcome::Exact : Outcome::NotRecorded;
    out.metrics = out.final_metrics;
    out.passes_at_budget = out.final_passes;
    out.seconds_at_budget = out.cost_seconds;
    return out;
  }
  const auto recorded = cell.find("budget_outcome");
  const json outcome = recorded != cell.end() && recorded->is_object() ? *recorded : json::object();
  const std::string status = string_in(outcome, "status");
  if (at->is_null() || status == "over_budget") {
    out.outcome = Outcome::OverBudget;
    out.minimum_cost_seconds = number_in(outcome, "minimum_cost_seconds", out.cost_seconds);
    return out;
  }
  out.metrics = &at->at("metrics");
  out.passes_at_budget = number_in(*at, "passes", out.final_passes);
  out.seconds_at_budget = number_in(*at, "seconds", out.cost_seconds);
  if (status == "interpolated" || string_in(*at, "method") == "interpolated")
    out.outcome = Outcome::Interpolated;
  else if (status == "within_tolerance" || (status.empty() && !samples))
    out.outcome = Outcome::WithinTolerance;
  else
    out.outcome = Outcome::Exact;
  return out;
}

struct Spread {
  double sum = 0.0, min = kNaN, max = kNaN;
  size_t n = 0;
  void add(double v) {
    if (!std::isfinite(v)) return;
    sum += v;
    min = n ? std::min(min, v) : v;
    max = n ? std::max(max, v) : v;
    ++n;
  }
  double mean() const { return n ? sum / static_cast<double>(n) : kNaN; }
  json to_json() const {
    return {{"mean", number_or_null(mean())},
            {"min", number_or_null(min)},
            {"max", number_or_null(max)}};
  }
};

// One variant's numbers at the budget, ranked or not.
struct VariantSummary {
  std::string label;
  size_t seeds = 0;
  Spread rel_mse, rel_mse_trimmed, mape, cost, passes, passes_at_budget, seconds_at_budget;
  Spread minimum_cost;  // over-budget seeds only
  size_t exact = 0, within_tolerance = 0, interpolated = 0, not_recorded = 0, over_budget = 0;
  bool all_sample_per_pixel = true;
  std::string pass_unit;
  json bias_variance;

  // At a sample budget the entry holds no times: it stays deterministic (the same renders
  // give the same conclusions on any machine, as a distributed run is checked against a
  // local one), and the cost table has the times.
  json to_json(bool timed) const {
    json at_budget = {{"passes", passes_at_budget.to_json()},
                      {"exact_seeds", exact},
                      {"within_tolerance_seeds", within_tolerance},
                      {"interpolated_seeds", interpolated},
                      {"not_recorded_seeds", not_recorded}};
    json out = {{"label", label},
                {"seeds", seeds},
                {"mean_rel_mse", number_or_null(rel_mse.mean())},
                {"min_rel_mse", number_or_null(rel_mse.min)},
                {"max_rel_mse", number_or_null(rel_mse.max)},
                {"mean_rel_mse_trimmed", number_or_null(rel_mse_trimmed.mean())},
                {"mean_mape", number_or_null(mape.mean())},
                {"passes", passes.to_json()},
                {"pass_unit", pass_unit},
                {"bias_variance", bias_variance}};
    if (timed) {
      out["cost_seconds"] = cost.to_json();
      at_budget["mean_seconds"] = number_or_null(seconds_at_budget.mean());
    }
    out["at_budget"] = at_budget;
    return out;
  }
};

VariantSummary summarise(const VariantCells& variant, const Budget& budget,
                         const MatrixImageLoader& load) {
  VariantSummary s;
  s.label = variant.label;
  s.seeds = variant.cells.size();
  std::vector<CellAtBudget> at;
  for (const json* cell : variant.cells) at.push_back(at_budget_of(*cell, budget));
  for (const CellAtBudget& c : at) {
    s.over_budget += c.outcome == Outcome::OverBudget;
    s.all_sample_per_pixel = s.all_sample_per_pixel && c.pass_is_sample_per_pixel;
    if (s.pass_unit.empty() || !c.pass_is_sample_per_pixel) s.pass_unit = c.pass_unit;
  }
  // A variant that cannot fit the budget in some seed is not ranked; its errors are then
  // the final ones, at its own cost, for every seed alike.
  const bool use_final = s.over_budget > 0;
  for (const CellAtBudget& c : at) {
    const json& metrics = use_final ? *c.final_metrics : *c.metrics;
    s.rel_mse.add(number_in(metrics, "rel_mse"));
    s.rel_mse_trimmed.add(number_in(metrics, "rel_mse_trimmed"));
    s.mape.add(number_in(metrics, "mape"));
    s.cost.add(c.cost_seconds);
    s.passes.add(c.final_passes);
    switch (c.outcome) {
      case Outcome::Exact:
        ++s.exact;
        break;
      case Outcome::WithinTolerance:
        ++s.within_tolerance;
        break;
      case Outcome::Interpolated:
        ++s.interpolated;
        break;
      case Outcome::NotRecorded:
        ++s.not_recorded;
        break;
      case Outcome::OverBudget:
        s.minimum_cost.add(c.minimum_cost_seconds);
        break;
    }
    if (c.outcome != Outcome::OverBudget) {
      s.passes_at_budget.add(c.passes_at_budget);
      s.seconds_at_budget.add(c.seconds_at_budget);
    }
  }
  s.bias_variance = bias_variance_over_seeds(variant.cells, load);
  return s;
}

bool by_error(const VariantSummary* a, const VariantSummary* b) {
  const double ea = a->rel_mse.mean(), eb = b->rel_mse.mean();
  return ea < eb || (ea == eb && a->label < b->label);
}

}  // namespace

json rank_at_budget(const Budget& budget, const std::vector<VariantCells>& variants,
                    double noise_floor_rel_mse, const MatrixImageLoader& load) {
  const bool samples = budget.kind == Budget::Kind::Samples;
  std::vector<VariantSummary> summaries;
  for (const VariantCells& variant : variants)
    if (!variant.cells.empty()) summaries.push_back(summarise(variant, budget, load));

  std::vector<const VariantSummary*> compared;
  json not_ranked = json::array();
  for (const VariantSummary& s : summaries) {
    json entry = s.to_json(!samples);
    if (samples && !s.all_sample_per_pixel) {
      entry["not_ranked_because"] = "pass_is_not_sample_per_pixel";
      not_ranked.push_back(entry);
    } else if (s.over_budget > 0) {
      entry["not_ranked_because"] = "over_budget";
      entry["over_budget_seeds"] = s.over_budget;
      entry["minimum_cost_seconds"] = {{"min", number_or_null(s.minimum_cost.min)},
                                       {"max", number_or_null(s.minimum_cost.max)}};
      entry["errors_at"] = "final";  // at the run's own cost, past the budget
      not_ranked.push_back(entry);
    } else if (!std::isfinite(s.rel_mse.mean())) {
      entry["not_ranked_because"] = "no_error";
      not_ranked.push_back(entry);
    } else {
      compared.push_back(&s);
    }
  }
  std::sort(compared.begin(), compared.end(), by_error);

  json ranking = json::array();
  json tie = json::array();
  const VariantSummary* previous = nullptr;
  int previous_rank = 0, position = 0;
  std::vector<std::string> first_rank;
  for (const VariantSummary* s : compared) {
    json entry = s->to_json(!samples);
    if (within_reference_noise(s->rel_mse.mean(), noise_floor_rel_mse)) {
      entry["standing"] = "tie_within_reference_noise";
      entry["rank"] = nullptr;
      entry["separation_from_previous"] = nullptr;
      tie.push_back(s->label);
      ranking.push_back(entry);
      continue;
    }
    ++position;
    int rank = position;
    if (!previous) {
      entry["separation_from_previous"] = nullptr;
    } else if (previous->rel_mse.n < 2 || s->rel_mse.n < 2) {
      entry["separation_from_previous"] = "one_seed";
      rank = previous_rank;
    } else if (previous->rel_mse.max < s->rel_mse.min) {
      entry["separation_from_previous"] = "separated";
    } else {
      entry["separation_from_previous"] = "overlapping";
      rank = previous_rank;
    }
    entry["standing"] = "ranked";
    entry["rank"] = rank;
    if (rank == 1) first_rank.push_back(s->label);
    ranking.push_back(entry);
    previous = s;
    previous_rank = rank;
  }

  // The summary's winner: a real win only for one variant alone at rank 1 whose error is
  // measured (above the reference's noise) and separated from the next over seeds.
  json winner;
  if (!tie.empty())
    winner = {{"kind", "tie_within_reference_noise"}, {"labels", tie}};
  else if (first_rank.empty())
    winner = {{"kind", "none"}, {"labels", json::array()}};
  else if (first_rank.size() > 1)
    winner = {{"kind", "not_separated"}, {"labels", first_rank}};
  else if (position == 1)
    winner = {{"kind", "only_variant_ranked"}, {"labels", first_rank}};
  else
    winner = {{"kind", "win"}, {"labels", first_rank}};

  json out = {{"kind", samples ? "samples" : "seconds"},
              {"metric", "rel_mse"},
              {"noise_floor_rel_mse", noise_floor_rel_mse},
              {"tie_below_rel_mse", kReferenceNoiseFactor * noise_floor_rel_mse},
              {"ranking", ranking},
              {"not_ranked", not_ranked},
              {"winner", winner}};
  if (samples)
    out["samples"] = budget.samples;
  else
    out["seconds"] = budget.seconds;
  return out;
}

}  // namespace gibench
