// Results data the report tests share: an injection string that every escaped path must
// neutralise, and ranking objects as results.json `derived` holds them
// (docs/results-schema.md, harness/matrix_ranking.h).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace gibench::report_test {

using nlohmann::json;

inline constexpr const char* kInjection = "<script>alert(1)</script>";

inline size_t count_of(const std::string& text, const std::string& needle) {
  size_t n = 0;
  for (size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

// A ranking entry as results.json `derived` holds it (harness/matrix_ranking.h).
inline json ranked(const std::string& label, json rank, double mean, double min, double max,
                   const std::string& separation = "") {
  json entry = {{"label", label},
                {"seeds", 2},
                {"standing", rank.is_null() ? "tie_within_reference_noise" : "ranked"},
                {"rank", rank},
                {"separation_from_previous", separation.empty() ? json() : json(separation)},
                {"mean_rel_mse", mean},
                {"min_rel_mse", min},
                {"max_rel_mse", max},
                {"mean_rel_mse_trimmed", 0.5 * mean},
                {"mean_mape", 0.25},
                {"cost_seconds", {{"mean", 0.5}, {"min", 0.49}, {"max", 0.51}}},
                {"passes", {{"mean", 8}, {"min", 8}, {"max", 8}}},
                {"at_budget", {{"passes", {{"mean", 8}}}, {"interpolated_seeds", 0}}},
                {"bias_variance",
                 {{"seeds", 2}, {"bias_squared", 0.03}, {"variance", 0.01}, {"mean_mse", 0.04}}}};
  return entry;
}

// The ranking object of one budget: `kind` "samples" or "seconds", the budget, the noise floor.
inline json conclusions(const char* kind, double budget, double floor, json ranking,
                        json not_ranked = json::array(), json winner = json::object()) {
  return {{"kind", kind},
          {kind == std::string("samples") ? "samples" : "seconds", budget},
          {"noise_floor_rel_mse", floor},
          {"ranking", ranking},
          {"not_ranked", not_ranked},
          {"winner", winner}};
}

}  // namespace gibench::report_test
