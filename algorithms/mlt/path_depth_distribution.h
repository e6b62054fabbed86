// The probability p(d) with which a state of multiplexed Metropolis light transport selects
// its path depth d (the number of scattering events; Hachisuka, Kaplanyan & Dachsbacher 2014,
// "Multiplexed Metropolis Light Transport", §4; docs/algorithms.md, "mlt").
//
// The state's contribution is divided by p(d), so any p(d) > 0 on every depth that can carry
// light gives the same image; p only decides how often a fresh (large-step) proposal tries
// each depth, and so how noisy the chain's samples of y, and its b̂, are. The best p is the
// depth's share of the image, b_d / b (then y/p does not depend on the depth); it is
// estimated by a short pilot of the bidirectional estimator, which sees every depth at once.
// A fixed share of the choices ignores the pilot, so that a depth the pilot saw no light at
// keeps a positive probability and the image stays unbiased:
//   p(d) = (1 − ε) · b̂_d / Σ b̂ + ε · φ(d),
// with φ uniform over 0..max_bounces, or, for unlimited bounces, geometric:
// φ(d) = (1 − r) r^d.
#pragma once

#include <cstdint>
#include <vector>

namespace gibench {

class PathDepthDistribution {
 public:
  // The share ε of the choices that ignores the pilot, and the ratio r of the geometric
  // floor for unlimited bounces (a mean of three bounces).
  static constexpr double kFloorShare = 0.1, kUnlimitedRatio = 0.75;

  // `luminance[d]`: the pilot's estimate of the image luminance carried by paths of d
  // bounces (depths it did not reach may be left out); max_bounces ≥ 0, or −1 for no limit.
  PathDepthDistribution(std::vector<double> luminance, int64_t max_bounces);
  PathDepthDistribution() : PathDepthDistribution({}, 0) {}

  struct Choice {
    int64_t depth = 0;
    double probability = 1.0;  // p(depth)
  };
  // The depth whose share of [0, 1) holds u: the pilot's part first, then the floor's.
  Choice sample(float u) const;
  double probability(int64_t depth) const;
  // The depths up to the deepest the pilot saw light at (at least depth 0).
  int64_t pilot_depths() const { return static_cast<int64_t>(cdf_.size()); }

 private:
  double floor_probability(int64_t depth) const;

  int64_t max_bounces_;
  double pilot_share_;       // 1 − ε, or 0 when the pilot saw no light
  std::vector<double> cdf_;  // of b̂_d / Σ b̂
};

}  // namespace gibench
