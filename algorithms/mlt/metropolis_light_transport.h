// Metropolis light transport in primary sample space (Kelemen, Szirmay-Kalos, Antal & Csonka
// 2002, "A Simple and Robust Mutation Strategy for the Metropolis Light Transport Algorithm";
// Veach & Guibas 1997 for the Metropolis framework), over the bidirectional estimator: each
// state evaluates every strategy of a bidirectional sample or, multiplexed (Hachisuka,
// Kaplanyan & Dachsbacher 2014, "Multiplexed Metropolis Light Transport"), one strategy of
// one path depth.
//
// | setting                 | default | meaning                                            |
// |-------------------------|---------|----------------------------------------------------|
// | max_bounces             | 64      | scattering events per path (the shared convention) |
// | russian_roulette        | true    | unbiased subpath termination, as in bdpt           |
// | rr_start_bounce         | 3       | first scattering at which roulette may end a path  |
// | strategies_per_mutation | all     | all: every strategy of the sample; one: multiplexed|
// | chains                  | 16      | independent Markov chains, kept for the whole run  |
// | large_step_probability  | 0.3     | chance that a mutation draws a fresh state         |
// | sigma                   | 0.01    | standard deviation of a small step per coordinate  |
//
// The state is a vector u of uniform numbers and F(u) its contribution to the image — one or
// more pixel contributions — whose total luminance y(u) is the target density up to its
// normalisation b = ∫ y(u) du, the image's mean luminance (the same for both kernels, which
// estimate the same image):
//   all: u maps to one bidirectional sample (algorithms/bdpt/bidirectional_sample.h: raster
//     position, camera and light subpaths, every strategy MIS-weighted);
//   one: u's selection stream picks a depth d with probability p(d)
//     (path_depth_distribution.h) and a strategy s of its d + 2 uniformly, and
//     F(u) = w_{s,t} C*_{s,t} · (d + 2) / p(d) (one_strategy_sample.h, t = d + 2 − s): one
//     connection instead of all of them, and subpaths only as long as the strategy needs.
// Mutations (common/primary_samples.h) are symmetric, so a proposal u' is accepted with
// probability a = min(1, y(u') / y(u)); both states are recorded with the expected-value
// weights a / y(u') and (1 − a) / y(u) (Veach 1997, §11.5), and chain c's estimate of pixel j
// is
//   I_cj = b̂_c · (N_pixels / M_c) · Σ_mutations weight · F_j,
// with M_c the chain's mutations so far.
//
// The chains live for the whole run (docs/algorithms.md, "mlt"). On the first advance the
// multiplexed kernel runs a short pilot of bidirectional samples whose per-depth luminance
// sets p(d), shared by every chain; then each chain draws its own bootstrap of states,
// starts at one of them chosen in proportion to y, and takes b̂_c from them; from then on
// every large step's proposal is one more independent sample of y, so b̂_c = (Σ bootstrap y
// + Σ large-step y) / (their count) keeps improving (Kelemen et al. 2002, §4). A pass
// (pass_unit: "mutation per pixel") makes N_pixels mutations in all, split between the
// chains. Chains share nothing but p(d) — seeds, bootstrap states, b̂, histogram are their
// own, and for every fixed p the estimate is the same image — so the film holds, per pixel,
// the chains' estimates I_cj as its samples, and the film's variance of the mean is the
// variance of a batch mean over independent chains: honest, unlike the variance of one
// chain's correlated states. That holds per pixel; a chain's pixels are correlated, and the
// image mean's error is the chains' spread of b̂ (stats.b_standard_error). Each chain writes only
// its own histogram, and the film sums the chains in chain order, so the image does not depend on
// the thread count or on how passes are split between advances.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "algorithms/bdpt/bidirectional_sample.h"
#include "algorithms/mlt/path_depth_distribution.h"
#include "common/algorithm.h"
#include "common/camera.h"
#include "common/lights.h"
#include "common/primary_samples.h"
#include "common/rng.h"

namespace gibench {

class MetropolisLightTransport final : public Algorithm {
 public:
  static AlgorithmInfo info();

  void prepare(const SceneView& view, const Settings& settings, uint64_t seed) override;
  void advance(Film& film, int passes) override;
  nlohmann::json stats() const override;

  // What a state u maps to: its pixel contributions and their total luminance y(u).
  struct State {
    std::vector<std::pair<uint32_t, Color>> contributions;
    float y = 0.0f;
    size_t bytes() const { return contributions.capacity() * sizeof(contributions[0]); }
  };

 private:
  struct Counters {
    uint64_t mutations = 0, accepted = 0, large_steps = 0, large_steps_accepted = 0;
  };
  // One Markov chain and everything its estimate needs.
  struct Chain {
    std::optional<PrimarySamples> u;
    Sampler acceptance{0, 0, 0};
    State current, proposed;
    std::vector<dvec3> histogram;  // Σ weight · F per pixel
    double y_sum = 0.0;            // bootstrap and large-step samples of y, for b̂
    uint64_t y_count = 0;
    uint64_t bootstrap_samples = 0;
    bool found_light = false;  // its bootstrap had a state with y > 0
    Counters counters;
    double b() const;  // b̂, the mean of the samples of y
  };
  // The pilot of the multiplexed kernel: p(d) from the bidirectional samples' per-depth
  // luminance.
  void estimate_depth_distribution(int width, int height);
  void start_chains(int width, int height);
  // The state u maps to; `histogram`, the chain's, only to prefetch the state's pixel.
  void evaluate(int width, int height, PrimarySamples& u, bdpt::SampleScratch& scratch, State& out,
                const dvec3* histogram = nullptr) const;
  void run_chain(Chain& chain, uint64_t mutations, int width, int height,
                 bdpt::SampleScratch& scratch);
  void write_film(Film& film) const;

  const SceneView* view_ = nullptr;
  std::optional<Camera> camera_;
  std::unique_ptr<LightSampler> lights_;
  std::optional<bdpt::SubpathSampler> subpaths_;
  bdpt::StrategySelection selection_;
  bool multiplexed_ = false;  // strategies_per_mutation = one
  PathDepthDistribution depths_;
  uint64_t pilot_samples_ = 0;
  uint64_t seed_ = 0;
  int chain_count_ = 16;
  float large_step_probability_ = 0.3f, sigma_ = 0.01f;
  uint64_t passes_done_ = 0;
  std::vector<Chain> chains_;
  bdpt::WalkCounters rays_;
  // The bootstrap's cumulative weights (while it lasts), the chains' histograms, primary
  // samples and states, and the per-thread path buffers.
  size_t peak_bytes_ = 0;
};

}  // namespace gibench
