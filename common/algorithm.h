// The interface every light-transport algorithm implements (docs/design.md, "The algorithm
// interface"): declare what it can model, prepare once, then advance progressively.
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/accel.h"
#include "common/features.h"
#include "common/film.h"
#include "common/settings.h"

namespace gibench {

struct AlgorithmInfo {
  std::string name;
  std::string description;
  FeatureSet supported;               // scene features it models faithfully
  std::vector<SettingSpec> settings;  // with defaults and ranges
  std::string pass_unit;              // what one `advance` pass adds ("sample per pixel")
  // True when one pass adds exactly one camera sample per pixel: only such algorithms are
  // compared with each other at equal sample counts (docs/results-schema.md).
  bool pass_is_sample_per_pixel = false;
  // A small budget for quick robustness renders (`gibench stress`, docs/stress.md): settings
  // that replace the defaults and a pass count, sized so that every stress case against every
  // algorithm fits in a few minutes on two cores, yet far above what a case's criterion needs
  // to resolve its failure.
  struct QuickBudget {
    std::map<std::string, std::string> settings;
    int passes = 64;
  } stress_budget;
};

class Algorithm {
 public:
  virtual ~Algorithm() = default;

  // Everything before the first pixel (photon maps, patch meshes, form factors). The harness
  // times it as its own phase. `view` outlives the algorithm.
  virtual void prepare(const SceneView& view, const Settings& settings, uint64_t seed) = 0;

  // `passes` more progressive passes into `film`, which has the camera's resolution and
  // holds exactly what earlier calls wrote. Deterministic for a given seed whatever the
  // thread count.
  virtual void advance(Film& film, int passes) = 0;

  // Counters the harness records: rays cast, photons stored, bytes of its own data, ...
  virtual nlohmann::json stats() const = 0;
};

}  // namespace gibench
