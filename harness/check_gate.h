// What one gate of `gibench check` concluded about one case (docs/check.md).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace gibench {

struct GateResult {
  std::string gate;  // consistency, convergence, error_at_budget, bias, finite
  bool passed = false;
  std::string measured;                              // what was measured, for the table
  std::string criterion;                             // what passing requires, for the table
  nlohmann::json record = nlohmann::json::object();  // the numbers behind it, for check.json
};

}  // namespace gibench
