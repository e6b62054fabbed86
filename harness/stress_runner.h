// Runs stress cases against algorithms and reports them: DIR/stress.json (docs/stress.md
// gives its schema; the HTML report reads it) and a table on stdout.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "harness/stress_case.h"

namespace gibench {

struct StressOptions {
  std::optional<std::string> algorithm;  // only this one (InputError when unknown)
  std::vector<std::string> cases;        // only these (InputError when unknown); empty: all
  std::filesystem::path out = "out/stress";
  bool mutate = false;  // run every case's broken input: each must fail
  std::filesystem::path scenes_folder;
  uint64_t seed = 1;
};

struct StressRow {
  std::string case_name, family, criterion, algorithm;  // algorithm "" for loader cases
  StressOutcome outcome;
  double seconds = 0.0;
};

// InputError when --algorithm or a --case names nothing.
void check_stress_selection(const StressOptions& options);

// Every selected case against every selected algorithm that can model it (and a
// not_applicable row, naming the missing features, for those that cannot).
// With `interrupted` given, Ctrl-C (harness/interrupt.h) ends the run early: the rows so far
// are returned and `interrupted` names the case that was running; without it, Interrupted
// propagates.
std::vector<StressRow> run_stress_cases(const StressOptions& options,
                                        std::optional<std::string>* interrupted = nullptr);

}  // namespace gibench
