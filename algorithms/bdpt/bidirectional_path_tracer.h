// Bidirectional path tracing (Veach & Guibas 1994; Veach 1997, ch. 10; Lafortune & Willems
// 1993).
//
// | setting          | default | meaning                                                   |
// |------------------|---------|-----------------------------------------------------------|
// | max_bounces      | 64      | scattering events per path (the shared convention); -1 =  |
// |                  |         | unlimited, roulette alone ends subpaths                   |
// | russian_roulette | true    | unbiased subpath termination (subpath_sampler.h)          |
// | rr_start_bounce  | 3       | first scattering at which roulette may end a subpath      |
// | strategy_s       | -1      | with strategy_t: render only strategy (s, t), unweighted  |
// | strategy_t       | -1      | (a debugging view); -1 = every strategy, MIS-weighted     |
// | mis              | true    | false: every strategy weighted 1, deliberately wrong      |
//
// Per pixel sample: one camera subpath through the pixel and one light subpath from a light
// chosen by power (subpath_sampler.h). Every strategy (s, t) with s light and t camera
// vertices, s + t − 2 ≤ max_bounces, is evaluated (connection.h): hitting a light (s = 0),
// next-event estimation (s = 1), joins of two subpath vertices, and light tracing (t = 1),
// whose contributions land on the pixel the light vertex projects to. They are combined by
// the power heuristic (mis_weight.h), which makes the sum unbiased for every path any
// strategy can sample. So BDPT renders what a path tracer cannot: caustics from point
// lights (light → specular → diffuse → camera) come from light tracing and s ≥ 2 joins.
// Scenes with directional lights or a lit background are refused (their emission from
// infinity is not modelled here).
//
// One pass adds one sample to every pixel: its own strategies plus the light-tracing splats
// that reached it during the pass (common/splat_pass.h), so the per-pixel variance is over
// independent passes. Random numbers: Sampler(seed, pixel, pass, stream) with stream 0 for
// the camera subpath, 1 for the light subpath and 2 for the connections' light samples, so
// the image does not depend on the thread count.
#pragma once

#include <memory>
#include <optional>

#include "algorithms/bdpt/subpath_sampler.h"
#include "common/algorithm.h"
#include "common/camera.h"
#include "common/lights.h"

namespace gibench {

class BidirectionalPathTracer final : public Algorithm {
 public:
  static AlgorithmInfo info();

  void prepare(const SceneView& view, const Settings& settings, uint64_t seed) override;
  void advance(Film& film, int passes) override;
  nlohmann::json stats() const override;

 private:
  const SceneView* view_ = nullptr;
  std::optional<Camera> camera_;
  std::unique_ptr<LightSampler> lights_;
  std::optional<bdpt::SubpathSampler> subpaths_;
  uint64_t seed_ = 0;
  int64_t max_bounces_ = 64;
  int strategy_s_ = -1, strategy_t_ = -1;
  bool mis_ = true;
  uint64_t passes_done_ = 0;
  bdpt::WalkCounters totals_;
  uint64_t splats_ = 0, connections_ = 0;
  size_t peak_bytes_ = 0;  // splat lists and per-thread subpath buffers, largest advance
};

}  // namespace gibench
