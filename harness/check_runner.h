// Runs a `gibench check` suite (docs/check.md): every case's seeds as progressive renders, every
// gate on them, failure artefacts, check.json, and (on request) new baselines.
//
// The algorithms come from a factory so that tests can run the suite against a deliberately
// broken copy of an algorithm (tests/faults/) without any fault reaching production code:
// the command line always uses the registry.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/algorithm.h"
#include "harness/check_gate.h"
#include "harness/check_suite.h"

namespace gibench {

// Makes a fresh instance of the named algorithm (whose info and settings are the registry's).
using AlgorithmFactory = std::function<std::unique_ptr<Algorithm>(const std::string& name)>;
AlgorithmFactory registry_algorithm_factory();

struct CheckOptions {
  std::filesystem::path out;    // check.json, and per failing case its EXR maps
  std::filesystem::path store;  // reference store
  bool update_baselines = false;
  uint64_t seed_offset = 0;  // added to every case seed (not to the references')
  int threads = 0;           // 0: every hardware thread
  AlgorithmFactory factory;  // empty: the registry
  bool progress = true;      // a progress meter over the cases on stderr
  // `--case`: run only these cases of the suite (empty: all); see select_check_cases.
  std::vector<std::string> cases;
};

struct CaseReport {
  std::string name, algorithm;
  std::vector<GateResult> gates;
  std::string error;  // the case could not run (an exception); it fails
  double seconds = 0.0;
  std::optional<std::filesystem::path> artefacts;  // folder of EXR maps, when it failed
  bool passed() const;
  const GateResult* gate(const std::string& gate_name) const;
};

struct CheckReport {
  std::string suite;
  std::vector<CaseReport> cases;
  double seconds = 0.0;
  bool baselines_written = false;
  std::string baselines_refused;  // why --update-baselines did not write
  std::vector<std::string> baseline_changes;
  // Ctrl-C stopped the run (harness/interrupt.h) during this case: `cases` holds those before
  // it, and nothing was written (check.json and baselines come only from a whole run).
  std::optional<std::string> interrupted_case;
  bool passed() const;
};

// InputError for a suite that cannot run at all (a scene that does not load, an algorithm
// that cannot model its scene); anything that goes wrong inside a case fails that case.
// Ctrl-C returns the report so far, with `interrupted_case` set and nothing written.
CheckReport run_check(const CheckSuite& suite, const CheckOptions& options);

// The table of every gate of every case.
std::string format_check_table(const CheckReport& report);

}  // namespace gibench
