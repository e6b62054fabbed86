// Deliberately broken algorithms for the tests of `gibench check` (docs/check.md): each fault is a
// copy or a wrapper of a registered algorithm, built only into the tests, so no fault can
// reach a real run. The check runner takes them through its AlgorithmFactory.
//
// | fault                 | how it is injected                                           |
// |-----------------------|--------------------------------------------------------------|
// | AlbedoScaled          | wrapper: every material's albedo × 0.97 before prepare       |
// | LightPowerHalved      | wrapper: every emission, point and directional light × 0.5   |
// | SamplesCountedTwice   | wrapper: every second pass repeats the previous pass's film  |
// |                       | contribution instead of rendering new samples (for           |
// |                       | algorithms whose passes add samples: not sppm, which         |
// |                       | rewrites its film every pass)                                |
// | RouletteWeight        | a copy of algorithms/path/path_tracer.cpp generated at       |
// |                       | configure time (tests/faults/CMakeLists.txt) whose Russian   |
// |                       | roulette survivors are weighted factor/q instead of 1/q      |
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "harness/check_runner.h"

namespace gibench::faults {

enum class Fault { AlbedoScaled, LightPowerHalved, SamplesCountedTwice, RouletteWeight };

const char* fault_name(Fault fault);

// The survivor weight factor of the RouletteWeight copy (1 = the production estimator).
inline constexpr float kRouletteWeightFactor = 0.9f;

// Wraps `inner` with the fault (RouletteWeight ignores `inner`: it is a different class and
// only exists for "path").
std::unique_ptr<Algorithm> make_faulty(Fault fault, std::unique_ptr<Algorithm> inner);

// A factory for run_check in which the `targets` carry the fault and every other algorithm
// is the registry's.
AlgorithmFactory faulty_factory(Fault fault, const std::vector<std::string>& targets);

}  // namespace gibench::faults
