// Standard normal variates N(0, 1) by the ziggurat method (Marsaglia & Tsang 2000, "The
// Ziggurat Method for Generating Random Variables", J. Stat. Softw. 5(8)): the density's
// right half is covered by 128 layers of equal area v — 127 rectangles and a base strip
// that is a rectangle plus the tail x > r. A layer is picked uniformly and a point in it
// drawn; it lies under the density without any test 98.8 % of the time, so a normal costs
// one 32-bit random number, a table lookup and a multiply (inline here). Only the wedges
// beside the curve (an exp) and the tail (Marsaglia's 1964 tail method, two logs) cost more
// (standard_normal.cpp). The result is exact: every branch either returns a point under the
// density or draws again.
//
// Unlike the paper's RNOR, the layer, the sign and the magnitude come from disjoint bits of
// the random number (Doornik 2005, "An Improved Ziggurat Method to Generate Normal Random
// Samples", shows the correlation when the layer's bits are also the abscissa's).
#pragma once

#include <array>
#include <cstdint>

#include "common/rng.h"

namespace gibench {

namespace ziggurat {

inline constexpr uint32_t kLayers = 128;

// Layer i ≥ 1 is the rectangle [0, x_i] × [f(x_i), f(x_{i−1})], with f(x_0) = f(0) = 1 at
// the top (i = 1); its points with x < x_{i−1} lie under the curve for certain. Layer 0 is
// the base strip [0, r] × [0, f(r)] with the tail beyond r, drawn as one rectangle of width
// v / f(r) (the paper's "q"). x_127 = r.
struct Table {
  std::array<float, kLayers> width{};      // x_i / 2²⁴ (layer 0: v / f(r) / 2²⁴)
  std::array<float, kLayers> height{};     // f(x_i) (layer 0: f(0) = 1)
  std::array<uint32_t, kLayers> accept{};  // 2²⁴ x_{i−1} / x_i: magnitudes below it are inside
};
extern const Table kTable;

// One point of a uniformly chosen layer: bits 0–6 pick the layer, bit 7 the sign, bits
// 8–31 the magnitude m ∈ [0, 2²⁴), so the three are independent and the result is exactly
// symmetric about 0.
struct Draw {
  uint32_t layer;
  bool negative;
  bool in_core;  // below the layer's accept: under the curve for certain
  float x;       // |x|
  float value() const { return negative ? -x : x; }
};
inline Draw draw(Sampler& random) {
  const uint32_t bits = random.next_u32();
  const uint32_t layer = bits & (kLayers - 1);
  const uint32_t magnitude = bits >> 8;
  return {layer, (bits & 0x80u) != 0, magnitude < kTable.accept[layer],
          static_cast<float>(magnitude) * kTable.width[layer]};
}

// A draw that fell outside its layer's core: the wedge's test, the tail, or new draws.
float beyond_the_core(Sampler& random, Draw d);

}  // namespace ziggurat

// One N(0, 1) variate from `random`'s next_u32 (and next_1d on the rare slow paths).
inline float standard_normal(Sampler& random) {
  const ziggurat::Draw d = ziggurat::draw(random);
  return d.in_core ? d.value() : ziggurat::beyond_the_core(random, d);
}

}  // namespace gibench
