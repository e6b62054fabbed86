// Counter-based random numbers: every (seed, pixel, sample) triple seeds its own PCG32
// stream, so a pixel's samples do not depend on which thread renders it or in what order.
// This is what makes an image bit-identical for any thread count.
#pragma once

#include <pcg_random.hpp>

#include <cstdint>

#include "common/math.h"

namespace gibench {

// SplitMix64 finaliser (Steele, Lea & Flood, "Fast splittable pseudorandom number
// generators", OOPSLA 2014): a bijective 64-bit mix used to decorrelate seeds.
inline uint64_t mix64(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

class Sampler {
 public:
  // `stream` distinguishes independent uses under one seed (camera samples, photon passes).
  Sampler(uint64_t seed, uint64_t index, uint64_t sample, uint64_t stream = 0)
      : rng_(mix64(seed ^ mix64(index ^ mix64(sample ^ mix64(stream + 0x9e3779b97f4a7c15ULL)))),
             mix64(stream)) {}

  // Uniform in [0, 1 - 2^-24]: 24 random bits, so the result is exactly representable and
  // never rounds up to 1.
  float next_1d() { return static_cast<float>(rng_() >> 8) * 0x1p-24f; }
  vec2 next_2d() {
    const float a = next_1d();
    return vec2(a, next_1d());
  }
  uint32_t next_u32() { return rng_(); }

 private:
  pcg32 rng_;
};

}  // namespace gibench
