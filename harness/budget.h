// What a render may spend: a number of progressive passes, or seconds of its whole cost
// (prepare + render; harness/time_budget.h says how a time budget is kept).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

namespace gibench {

struct Budget {
  enum class Kind { Samples, Seconds } kind = Kind::Samples;
  uint64_t samples = 0;  // passes (samples per pixel for most algorithms)
  double seconds = 0.0;
  static Budget of_samples(uint64_t samples) { return {Kind::Samples, samples, 0.0}; }
  static Budget of_seconds(double seconds) { return {Kind::Seconds, 0, seconds}; }
  std::string label() const;  // "64spp", "0.5s"
  nlohmann::json to_json() const;
};

}  // namespace gibench
