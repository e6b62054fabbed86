// The stored baselines of `gibench check` (tests/baselines/<suite>.json): per case, the error
// at the budget and the image-mean bias measured over the case's seeds, with what they were
// measured for (the identity: scene content, algorithm, settings, budget, seed count,
// reference) and the provenance of the run that wrote them (code version, date, machine).
// A baseline whose identity differs from the case's is stale: its gates fail until
// `gibench check --update-baselines` rewrites it.
#pragma once

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace gibench {

// A statistic measured once per seed.
struct SeedStatistic {
  std::vector<double> values;
  double mean() const;
  double stddev() const;  // sample standard deviation (n − 1)
  nlohmann::json to_json() const;
  static SeedStatistic from_json(const nlohmann::json& j);
};

struct CaseBaseline {
  nlohmann::json identity;
  std::vector<uint64_t> seeds;
  std::optional<SeedStatistic> error_at_budget;             // relMSE after the gate's budget
  std::optional<SeedStatistic> bias;                        // image-mean relative bias
  nlohmann::json informational = nlohmann::json::object();  // slope, bias², ... (not gated)
};

struct Baselines {
  nlohmann::json provenance = nlohmann::json::object();
  std::map<std::string, CaseBaseline> cases;
};

// An absent file gives empty baselines (every baseline gate then fails, asking for
// --update-baselines); a malformed one is an InputError naming the file.
Baselines load_baselines(const std::filesystem::path& file);
void write_baselines(const std::filesystem::path& file, const Baselines& baselines);

// Standard error of the difference of the means of two seed statistics.
double difference_standard_error(const SeedStatistic& a, const SeedStatistic& b);

// Human-readable lines saying what moved from `old` to `now` (new, removed and changed
// cases; each statistic's old and new mean and the change in standard errors).
std::vector<std::string> describe_baseline_changes(const Baselines& old, const Baselines& now);

}  // namespace gibench
