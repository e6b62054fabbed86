// Primary sample space (Kelemen, Szirmay-Kalos, Antal & Csonka 2002, "A Simple and Robust
// Mutation Strategy for the Metropolis Light Transport Algorithm"): a path is the image of a
// vector of uniform numbers u ∈ [0, 1)^∞ under the renderer's own sampling routines, and
// Metropolis light transport mutates u instead of the path.
//
// PrimarySamples holds such a vector for the current state of a Markov chain and hands its
// numbers out in request order, like Sampler (rng.h), to as many independent streams as the
// renderer draws from (camera subpath, light subpath, connections), so each stream's i-th
// number stays the same coordinate of u whatever the other streams draw. Mutations are lazy,
// as in pbrt-v4's MLTSampler: a coordinate is brought up to the current iteration only when
// it is requested —
//   large step (probability `large_step_probability`): a fresh uniform number;
//   small step: u + N(0, σ²) per iteration missed since its last update (σ√n for n of them;
//     the normals from standard_normal.h), wrapped into [0, 1) — symmetric, so the proposal
//     density cancels in the acceptance ratio.
// reject() restores every coordinate the iteration changed; accept() keeps them.
//
// Iteration 0 draws every coordinate uniformly from `initial`, in request order: a chain
// started with the same `initial` as a bootstrap evaluation reproduces that evaluation's
// path exactly. Mutation randomness comes from `mutations`.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "common/math.h"
#include "common/rng.h"

namespace gibench {

class PrimarySamples {
 public:
  PrimarySamples(int streams, const Sampler& initial, const Sampler& mutations, float sigma,
                 float large_step_probability);

  // One stream's view: next_1d/next_2d as on Sampler.
  class Stream {
   public:
    float next_1d() { return owner_->value(stream_, next_index_++); }
    vec2 next_2d() {
      const float a = next_1d();
      return vec2(a, next_1d());
    }

   private:
    friend class PrimarySamples;
    Stream(PrimarySamples* owner, int stream) : owner_(owner), stream_(stream) {}
    PrimarySamples* owner_;
    int stream_;
    size_t next_index_ = 0;
  };
  Stream stream(int index) { return Stream(this, index); }

  // Begins the next proposal: decides large or small step; streams created after this start
  // from their first coordinate.
  void start_iteration();
  void accept();
  void reject();

  bool large_step() const { return large_step_; }
  uint64_t iteration() const { return iteration_; }
  // Heap bytes held by the coordinates drawn so far.
  size_t bytes() const;

 private:
  struct Coordinate {
    float value = 0.0f;
    uint64_t modified = 0;  // iteration of the last update
    float backup_value = 0.0f;
    uint64_t backup_modified = 0;
  };
  float value(int stream, size_t index);

  std::vector<std::vector<Coordinate>> coordinates_;  // per stream
  // (stream, index) of every coordinate this iteration updated, which reject() restores:
  // a rejection costs the coordinates the proposal used, not all the chain ever used.
  std::vector<std::pair<uint32_t, uint32_t>> changed_;
  Sampler initial_, mutations_;
  float sigma_, large_step_probability_;
  uint64_t iteration_ = 0, last_large_step_ = 0;
  bool large_step_ = true;  // iteration 0 draws every coordinate afresh
};

}  // namespace gibench
