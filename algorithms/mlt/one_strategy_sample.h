// One strategy (s, t) of the bidirectional estimator, alone and MIS-weighted: the sample that
// a state of multiplexed Metropolis light transport maps to (Hachisuka, Kaplanyan &
// Dachsbacher 2014, §4). The camera subpath is traced to exactly t vertices and the light
// subpath to exactly s, and the two are joined by one connection (algorithms/bdpt/
// connection.h), with the same power-heuristic weight w_{s,t} the bidirectional path tracer
// gives that strategy. Summed over the d + 2 strategies of each depth d = s + t − 2 and over the
// depths, w_{s,t} C*_{s,t} is the bidirectional sample's value (bidirectional_sample.h), so
// one strategy chosen with probability p and divided by p estimates the same image.
#pragma once

#include "algorithms/bdpt/bidirectional_sample.h"
#include "algorithms/bdpt/connection.h"
#include "algorithms/bdpt/subpath_sampler.h"

namespace gibench::mlt {

// False when the strategy contributes nothing: a subpath ended before its length, or the
// connection carries nothing. Strategy s = 1 with t ≥ 2 samples its light vertex in the
// connection (next-event estimation), so it traces no light subpath.
template <class Random>
bool one_strategy_sample(const bdpt::SubpathSampler& paths, float x, float y, int s, int t,
                         Random& camera_random, Random& light_random, Random& connection_random,
                         bdpt::SampleScratch& scratch, bdpt::Contribution& out) {
  paths.camera_subpath(x, y, camera_random, scratch.camera, t, scratch.counters);
  if (static_cast<int>(scratch.camera.size()) != t) return false;
  const int light_vertices = s == 1 && t >= 2 ? 0 : s;
  paths.light_subpath(light_random, scratch.light, light_vertices, scratch.counters);
  if (static_cast<int>(scratch.light.size()) != light_vertices) return false;
  ++scratch.connections;
  return bdpt::connect(paths, scratch.light.data(), s, scratch.camera.data(), t, connection_random,
                       true, out, scratch.counters);
}

}  // namespace gibench::mlt
