// One stress case of `gibench stress` (docs/testing.md, "Numerical robustness"):
// a named extreme input, the criterion it must meet, and the figure that measures it.
//
// A case runs once per algorithm that can model it (its scene's required features ⊆ the
// algorithm's supported ones), or once in all when it checks something before any algorithm
// runs (the loader's refusal of far-away geometry). Every criterion has a mutation: a
// deliberately broken input (a wrong scale, a leaking shell, a scene inside the limit) under
// which it must fail; `gibench stress --mutate` runs those instead, and the test suite checks
// that every case then fails (docs/stress.md).
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/film.h"
#include "common/scene.h"

namespace gibench {

enum class StressStatus {
  Pass,
  Fail,
  KnownLimit,     // fails for a documented reason (a limit of the algorithm or of Embree 3)
  NotApplicable,  // the algorithm cannot model the case's scene
};

std::string_view stress_status_name(StressStatus status);

struct StressOutcome {
  StressStatus status = StressStatus::Fail;
  std::string figure_name;  // what `figure` measures ("pixel tests passing")
  double figure = 0.0;
  std::string threshold;  // the pass criterion on the figure ("≥ 0.9975")
  std::string detail;     // worst sub-case, the reason for a known limit, an error message
  nlohmann::json parts = nlohmann::json::array();  // per sub-case figures (the scale sweep)
};

struct StressContext {
  std::filesystem::path scenes_folder;  // holds stress/*.json
  bool mutate = false;                  // run the case's broken input instead
  uint64_t seed = 1;
  // Renders shared between cases of one run (the scale-1 image of the base scene), by key.
  std::shared_ptr<std::map<std::string, Film>> shared_films =
      std::make_shared<std::map<std::string, Film>>();
};

struct StressCase {
  std::string name;
  std::string family;     // "scale", "geometry", "transport", "solver", "loader"
  std::string criterion;  // one line: what must hold
  // The scene whose features decide which algorithms run the case; null for a case that runs
  // once, before any algorithm (then `run` gets the algorithm name "").
  std::function<Scene(const StressContext&)> scene;
  // Where non-empty, only these algorithms run the case (e.g. radiosity's solver limits).
  std::vector<std::string> only_algorithms;
  std::function<StressOutcome(const StressContext&, const std::string& algorithm)> run;
  // Algorithms expected to fail the case for a documented reason (algorithm → reason): a
  // failure is then reported as known_limit with its figure; a pass is still a pass.
  std::map<std::string, std::string> known_limits = {};
};

// Every case, in the order `gibench stress` runs them (stress_registry.cpp).
const std::vector<StressCase>& stress_cases();

}  // namespace gibench
