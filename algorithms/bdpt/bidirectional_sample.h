// One bidirectional sample: a camera subpath through raster position (x, y), a light
// subpath, and every strategy (s, t) joining them with s + t − 2 ≤ max_bounces
// (connection.h), handed to `sink` one contribution at a time. The bidirectional path tracer
// draws its random numbers from Samplers; Metropolis light transport from the streams of a
// mutated primary-sample vector (common/primary_samples.h), so both run this same code.
#pragma once

#include <cstdint>
#include <vector>

#include "algorithms/bdpt/connection.h"
#include "algorithms/bdpt/subpath_sampler.h"

namespace gibench::bdpt {

struct StrategySelection {
  int64_t max_bounces = 64;      // -1: no limit
  int only_s = -1, only_t = -1;  // both ≥ 0: that strategy alone, unweighted
  bool mis = true;               // false: every strategy with weight 1 (deliberately wrong)
};

// The subpaths' storage, reused from sample to sample by one thread.
struct SampleScratch {
  std::vector<PathVertex> camera, light;
  WalkCounters counters;
  uint64_t connections = 0;
  size_t bytes() const { return (camera.capacity() + light.capacity()) * sizeof(PathVertex); }
};

// `sink(const Contribution&, bool splat)`: splat contributions (t = 1) land on c.raster, the
// others on the sample's own pixel.
template <class Random, class Sink>
void bidirectional_sample(const SubpathSampler& paths, float x, float y, Random& camera_random,
                          Random& light_random, Random& connection_random,
                          const StrategySelection& selection, SampleScratch& scratch, Sink&& sink) {
  const int64_t max_bounces = selection.max_bounces;
  // A path of max_bounces scatterings has max_bounces + 2 vertices, all but the light's on
  // the camera subpath at most, all but the camera's on the light subpath.
  const int64_t max_camera = max_bounces < 0 ? -1 : max_bounces + 2;
  const int64_t max_light = max_bounces < 0 ? -1 : max_bounces + 1;
  paths.camera_subpath(x, y, camera_random, scratch.camera, max_camera, scratch.counters);
  paths.light_subpath(light_random, scratch.light, max_light, scratch.counters);
  const bool single = selection.only_s >= 0;
  const int camera_count = static_cast<int>(scratch.camera.size());
  const int light_count = static_cast<int>(scratch.light.size());
  for (int t = 1; t <= camera_count; ++t) {
    for (int s = 0; s <= light_count; ++s) {
      const int64_t bounces = static_cast<int64_t>(s) + t - 2;
      if (bounces < 0 || (max_bounces >= 0 && bounces > max_bounces)) continue;
      if (single && (s != selection.only_s || t != selection.only_t)) continue;
      Contribution c;
      ++scratch.connections;
      if (!connect(paths, scratch.light.data(), s, scratch.camera.data(), t, connection_random,
                   selection.mis && !single, c, scratch.counters))
        continue;
      c.s = s;
      c.t = t;
      sink(c, t == 1);
    }
  }
}

}  // namespace gibench::bdpt
