// Metropolis light transport in primary sample space (Kelemen, Szirmay-Kalos, Antal & Csonka
// 2002, "A Simple and Robust Mutation Strategy for the Metropolis Light Transport Algorithm";
// Veach & Guibas 1997 for the Metropolis framework), over the bidirectional estimator.
//
// | setting                | default | meaning                                             |
// |------------------------|---------|-----------------------------------------------------|
// | max_bounces            | 64      | scattering events per path (the shared convention)  |
// | russian_roulette       | true    | unbiased subpath termination, as in bdpt            |
// | rr_start_bounce        | 3       | first scattering at which roulette may end a path   |
// | chains_per_pass        | 16      | independent Markov chains per pass                  |
// | large_step_probability | 0.3     | chance that a mutation draws a fresh state          |
// | sigma                  | 0.01    | standard deviation of a small step per coordinate   |
//
// The state is a vector u of uniform numbers; the bidirectional sample it maps to
// (algorithms/bdpt/bidirectional_sample.h: raster position, camera and light subpaths, every
// strategy MIS-weighted) contributes F(u) — one or more pixel contributions — whose total
// luminance y(u) is the target density up to its normalisation b = ∫ y(u) du. Mutations
// (common/primary_samples.h) are symmetric, so a proposal u' is accepted with probability
// a = min(1, y(u') / y(u)); both states are recorded with the expected-value weights
// a / y(u') and (1 − a) / y(u) (Veach 1997, §11.5), and a pixel's estimate is
//   I_j = (N_pixels / M) · b · Σ_mutations weight · F_j,
// with M the pass's mutations.
//
// One pass (pass_unit: "mutation per pixel") is independent of every other: it estimates b
// from a fresh bootstrap of N_pixels states (one bidirectional sample per pixel, by the
// chains' own mapping), starts `chains_per_pass` chains at bootstrap states chosen in
// proportion to y, scaled by that bootstrap's b — E[b̂ · h(u_J)] = ∫ y h du for any function
// h of the chain, so there is no start-up bias and nothing is discarded (docs/algorithms.md,
// "mlt") — and runs them for N_pixels mutations in all. The film gets each
// pixel's pass estimate as one sample, so its per-pixel variance is the variance of a batch
// mean over independent passes (each a batch of chains with their own b): honest, unlike the
// variance of one chain's correlated states. Chains run in parallel and their splats are
// added in chain order, so the image does not depend on the thread count.
#pragma once

#include <memory>
#include <optional>

#include "algorithms/bdpt/bidirectional_sample.h"
#include "common/algorithm.h"
#include "common/camera.h"
#include "common/lights.h"

namespace gibench {

class MetropolisLightTransport final : public Algorithm {
 public:
  static AlgorithmInfo info();

  void prepare(const SceneView& view, const Settings& settings, uint64_t seed) override;
  void advance(Film& film, int passes) override;
  nlohmann::json stats() const override;

 private:
  struct Counters {
    uint64_t bootstrap_samples = 0, mutations = 0, accepted = 0, large_steps = 0;
    uint64_t large_steps_accepted = 0;
    double b_sum = 0.0;  // over passes
    uint64_t passes_without_light = 0;
  };
  void run_pass(Film& film, uint64_t pass);

  const SceneView* view_ = nullptr;
  std::optional<Camera> camera_;
  std::unique_ptr<LightSampler> lights_;
  std::optional<bdpt::SubpathSampler> subpaths_;
  bdpt::StrategySelection selection_;
  uint64_t seed_ = 0;
  int chains_per_pass_ = 16;
  float large_step_probability_ = 0.3f, sigma_ = 0.01f;
  uint64_t passes_done_ = 0;
  Counters totals_;
  bdpt::WalkCounters rays_;
  // The bootstrap's cumulative weights, the splat lists and the per-thread path buffers and
  // primary-sample vectors, largest pass.
  size_t peak_bytes_ = 0;
};

}  // namespace gibench
