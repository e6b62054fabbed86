#include "harness/stress_runner.h"

#include <cstdio>

#include "algorithms/registry.h"
#include "common/input_error.h"
#include "common/nearest_name.h"
#include "common/stopwatch.h"
#include "harness/interrupt.h"
#include "harness/progress_meter.h"

namespace gibench {

namespace {

void check_case_names(const std::vector<std::string>& wanted) {
  std::vector<std::string> names;
  for (const StressCase& c : stress_cases()) names.push_back(c.name);
  for (const std::string& name : wanted) {
    if (std::find(names.begin(), names.end(), name) != names.end()) continue;
    std::string listed;
    for (const auto& n : names) listed += (listed.empty() ? "" : ", ") + n;
    throw InputError("--case", name,
                     "unknown stress case" + did_you_mean(name, names) + "; cases: " + listed);
  }
}

StressRow run_one(const StressCase& c, const StressContext& context, const std::string& algorithm,
                  bool mutate) {
  StressRow row{c.name, c.family, c.criterion, algorithm, {}, 0.0};
  const Stopwatch stopwatch;
  try {
    row.outcome = c.run(context, algorithm);
  } catch (const std::exception& e) {
    // A case that throws where it should have rendered has failed, with the reason.
    row.outcome.status = StressStatus::Fail;
    row.outcome.figure_name = "run";
    row.outcome.detail = std::string("run failed: ") + e.what();
  }
  row.seconds = stopwatch.seconds();
  if (!mutate && row.outcome.status == StressStatus::Fail) {
    const auto limit = c.known_limits.find(algorithm);
    if (limit != c.known_limits.end()) {
      row.outcome.status = StressStatus::KnownLimit;
      row.outcome.detail = limit->second + " [" + row.outcome.detail + "]";
    }
  }
  return row;
}

}  // namespace

void check_stress_selection(const StressOptions& options) {
  check_case_names(options.cases);
  if (options.algorithm) find_algorithm(*options.algorithm);
}

std::vector<StressRow> run_stress_cases(const StressOptions& options,
                                        std::optional<std::string>* interrupted) {
  check_stress_selection(options);
  std::vector<std::string> algorithms;
  if (options.algorithm) {
    algorithms.push_back(find_algorithm(*options.algorithm).info().name);
  } else {
    for (const AlgorithmEntry& entry : algorithm_table()) algorithms.push_back(entry.info().name);
  }
  StressContext context;
  context.scenes_folder = options.scenes_folder;
  context.mutate = options.mutate;
  context.seed = options.seed;

  // What runs, in order: a case without a scene once, one with a scene once per algorithm
  // that can model it; the others are rows of their own that run nothing.
  struct Planned {
    const StressCase* stress_case;
    std::string algorithm;
    std::optional<StressRow> not_applicable;
  };
  std::vector<Planned> plan;
  size_t runs = 0;
  for (const StressCase& c : stress_cases()) {
    if (!options.cases.empty() &&
        std::find(options.cases.begin(), options.cases.end(), c.name) == options.cases.end())
      continue;
    if (!c.scene) {
      plan.push_back({&c, "", std::nullopt});
      ++runs;
      continue;
    }
    // The scene decides who can model the case; a broken stress scene is a bad install.
    const FeatureSet required = required_features(c.scene(context));
    for (const std::string& algorithm : algorithms) {
      if (!c.only_algorithms.empty() &&
          std::find(c.only_algorithms.begin(), c.only_algorithms.end(), algorithm) ==
              c.only_algorithms.end())
        continue;
      const FeatureSet missing = required.missing_from(find_algorithm(algorithm).info().supported);
      if (!missing.empty()) {
        StressRow row{c.name, c.family, c.criterion, algorithm, {}, 0.0};
        row.outcome.status = StressStatus::NotApplicable;
        row.outcome.detail = "lacks " + join_feature_names(missing);
        plan.push_back({&c, algorithm, row});
        continue;
      }
      plan.push_back({&c, algorithm, std::nullopt});
      ++runs;
    }
  }

  // One step per case run (harness/progress_meter.h).
  ProgressMeter meter("stress", "case", "cases");
  const Stopwatch stopwatch;
  size_t done = 0;
  std::vector<StressRow> rows;
  for (const Planned& p : plan) {
    if (p.not_applicable) {
      rows.push_back(*p.not_applicable);
      continue;
    }
    const std::string name = p.stress_case->name + (p.algorithm.empty() ? "" : " / " + p.algorithm);
    meter.update(static_cast<double>(done) / static_cast<double>(runs), done, stopwatch.seconds(),
                 stopwatch.seconds(), name);
    try {
      rows.push_back(run_one(*p.stress_case, context, p.algorithm, options.mutate));
    } catch (const Interrupted&) {
      if (!interrupted) throw;
      *interrupted = name;
      return rows;
    }
    ++done;
  }
  meter.finish(done, stopwatch.seconds(), stopwatch.seconds());
  return rows;
}

}  // namespace gibench
