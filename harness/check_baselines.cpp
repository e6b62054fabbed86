#include "harness/check_baselines.h"

#include <fmt/format.h>

#include <cmath>

#include "common/image_io.h"
#include "common/input_error.h"
#include "common/json_reader.h"

namespace gibench {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {
constexpr int kBaselineFormat = 1;
}

double SeedStatistic::mean() const {
  if (values.empty()) return 0.0;
  double sum = 0.0;
  for (double v : values) sum += v;
  return sum / static_cast<double>(values.size());
}

double SeedStatistic::stddev() const {
  if (values.size() < 2) return 0.0;
  const double m = mean();
  double sum = 0.0;
  for (double v : values) sum += (v - m) * (v - m);
  return std::sqrt(sum / static_cast<double>(values.size() - 1));
}

json SeedStatistic::to_json() const {
  return {{"mean", mean()}, {"stddev", stddev()}, {"seeds", values.size()}, {"values", values}};
}

SeedStatistic SeedStatistic::from_json(const json& j) {
  SeedStatistic s;
  s.values = j.at("values").get<std::vector<double>>();
  return s;
}

double difference_standard_error(const SeedStatistic& a, const SeedStatistic& b) {
  const double na = static_cast<double>(std::max<size_t>(a.values.size(), 1));
  const double nb = static_cast<double>(std::max<size_t>(b.values.size(), 1));
  return std::sqrt(a.stddev() * a.stddev() / na + b.stddev() * b.stddev() / nb);
}

Baselines load_baselines(const fs::path& file) {
  Baselines out;
  if (!fs::exists(file)) return out;
  const json root = load_json_file(file);
  try {
    if (root.at("format").get<int>() != kBaselineFormat)
      throw InputError(file.string(), "format", "expected format 1");
    out.provenance = root.value("provenance", json::object());
    for (const auto& [name, c] : root.at("cases").items()) {
      CaseBaseline b;
      b.identity = c.at("identity");
      b.seeds = c.at("seeds").get<std::vector<uint64_t>>();
      if (c.contains("error_at_budget"))
        b.error_at_budget = SeedStatistic::from_json(c["error_at_budget"]);
      if (c.contains("bias")) b.bias = SeedStatistic::from_json(c["bias"]);
      b.informational = c.value("informational", json::object());
      out.cases[name] = std::move(b);
    }
  } catch (const json::exception& e) {
    throw InputError(file.string(), "", std::string("not a baseline file: ") + e.what());
  }
  return out;
}

void write_baselines(const fs::path& file, const Baselines& baselines) {
  json cases = json::object();
  for (const auto& [name, b] : baselines.cases) {
    json c = {{"identity", b.identity}, {"seeds", b.seeds}, {"informational", b.informational}};
    if (b.error_at_budget) c["error_at_budget"] = b.error_at_budget->to_json();
    if (b.bias) c["bias"] = b.bias->to_json();
    cases[name] = c;
  }
  const json root = {
      {"format", kBaselineFormat}, {"provenance", baselines.provenance}, {"cases", cases}};
  if (file.has_parent_path()) fs::create_directories(file.parent_path());
  write_text_file_atomically(file, root.dump(2) + "\n");
}

std::vector<std::string> describe_baseline_changes(const Baselines& old, const Baselines& now) {
  std::vector<std::string> lines;
  auto statistic = [&](const std::string& name, const char* label,
                       const std::optional<SeedStatistic>& a,
                       const std::optional<SeedStatistic>& b) {
    if (!a && !b) return;
    if (!a) {
      lines.push_back(fmt::format("{} {}: new, {:.6g}", name, label, b->mean()));
    } else if (!b) {
      lines.push_back(fmt::format("{} {}: removed (was {:.6g})", name, label, a->mean()));
    } else {
      const double se = difference_standard_error(*a, *b);
      const double delta = b->mean() - a->mean();
      lines.push_back(fmt::format("{} {}: {:.6g} -> {:.6g} ({:+.3g}%, {})", name, label, a->mean(),
                                  b->mean(),
                                  a->mean() != 0.0 ? 100.0 * delta / std::fabs(a->mean()) : 0.0,
                                  se > 0.0 ? fmt::format("{:+.2f} standard errors", delta / se)
                                  : delta == 0.0 ? std::string("unchanged")
                                                 : std::string("no spread to compare")));
    }
  };
  for (const auto& [name, b] : now.cases) {
    const auto it = old.cases.find(name);
    if (it == old.cases.end()) {
      lines.push_back(fmt::format("{}: new case", name));
      statistic(name, "error_at_budget", std::nullopt, b.error_at_budget);
      statistic(name, "bias", std::nullopt, b.bias);
      continue;
    }
    if (it->second.identity != b.identity)
      lines.push_back(fmt::format("{}: configuration changed (identity was {}, now {})", name,
                                  it->second.identity.dump(), b.identity.dump()));
    statistic(name, "error_at_budget", it->second.error_at_budget, b.error_at_budget);
    statistic(name, "bias", it->second.bias, b.bias);
  }
  for (const auto& [name, b] : old.cases)
    if (!now.cases.count(name)) lines.push_back(fmt::format("{}: removed", name));
  return lines;
}

}  // namespace gibench
