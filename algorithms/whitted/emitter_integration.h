// Numerical integration over the points of one area light (CPSC 314, "Integrating over light
// source" and "Numerical integration"): the lecture rewrites the integral over light
// directions as one over points p = F(s, t) on the light,
//
//   I_reflected(q) = ∫_{s,t} ρ(p − q) V(p − q) I_light(p) ds dt,
//
// and approximates it by a set of point lights. Here (s, t) is the unit square, F is an
// area-preserving warp onto the emitter, so with N points u_k in the square
//
//   ∫_A L cosθ_q cosθ_p / |p − q|² V dA  ≈  (A / N) Σ_k L cosθ_q cosθ_p / |p_k − q|² V(p_k).
//
// Three rules for the u_k (setting `light_sampling`):
//   grid        cell centres of a k×k grid, N = k², the same at every pass: a deterministic
//               midpoint rule whose error is structured (the lecture's "4 hard shadows");
//   random      N independent uniform points: Monte Carlo, unbiased, RMSE ∝ N^−1/2;
//   stratified  one uniform point in each cell of the k×k grid, fresh at every pass
//               (jittered sampling): unbiased, and for smooth integrands RMSE ∝ N^−1.
// The warp is area-preserving, so equal cells of the square are equal areas of the light and
// the grid and strata stay grids and strata on the emitter.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "common/accel.h"
#include "common/frame.h"
#include "common/rng.h"

namespace gibench::whitted {

enum class LightSampling { Grid, Random, Stratified };

std::optional<LightSampling> light_sampling_from_name(std::string_view name);
std::string_view light_sampling_name(LightSampling sampling);
// Grid and stratified arrange their N points as k×k cells.
inline bool uses_square_grid(LightSampling sampling) {
  return sampling != LightSampling::Random;
}
// k with k² = n, or nullopt when n is not a perfect square (n ≥ 0).
std::optional<int64_t> exact_square_root(int64_t n);

// The N points u_k in the unit square for one emitter at one shading point.
class UnitSquareRule {
 public:
  // `count` must be a perfect square for grid and stratified (the caller checks it).
  UnitSquareRule(LightSampling sampling, int count);

  LightSampling sampling() const { return sampling_; }
  int count() const { return count_; }
  // k: points per row of the grid (1 for random).
  int side() const { return side_; }

  // The point of cell (column, row) for grid and stratified, a fresh uniform point for
  // random: two numbers from `sampler` for random and stratified, none for grid. A loop
  // over the N points steps column 0 … k − 1 within each row, as point(index) does.
  vec2 cell_point(int column, int row, Sampler& sampler) const {
    const vec2 cell(static_cast<float>(column), static_cast<float>(row));
    switch (sampling_) {
      case LightSampling::Grid:
        return (cell + 0.5f) * inverse_side_;
      case LightSampling::Stratified:
        // (i + ξ)/k < 1 for ξ ≤ 1 − 2^−24 in exact arithmetic; the clamp keeps float
        // rounding from producing the excluded edge u = 1.
        return glm::min((cell + sampler.next_2d()) * inverse_side_, vec2(kOneMinusEpsilon));
      case LightSampling::Random:
        break;
    }
    return sampler.next_2d();
  }
  // Point `index` in [0, count): cell (index mod k, index div k).
  vec2 point(int index, Sampler& sampler) const {
    return cell_point(index % side_, index / side_, sampler);
  }

 private:
  LightSampling sampling_;
  int count_;
  int side_;  // k (1 for random)
  float inverse_side_;
};

// A point on an emitter with what a shadow ray towards it needs.
struct EmitterPoint {
  vec3 position{0.0f};
  vec3 normal{0.0f};  // unit, outward (triangles: the emitter's front normal)
  vec3 error{0.0f};   // rounding bound of position (common/ray_spawn.h)
};

// The part of an emitter integrated over from shading point `from`, and the area-preserving
// warp from the unit square onto it.
//   triangle: the whole triangle, by the square-root warp (Osada et al. 2002, eq. 1);
//   sphere, `from` outside: only the cap of points whose tangent plane faces `from`
//     (n·(from − c) ≥ r, area 2πr²(1 − r/d) at distance d from the centre). The rest of the
//     sphere faces away and is hidden by the sphere itself, so its integrand is zero and
//     leaving it out changes nothing but the number of wasted shadow rays. The map is
//     Archimedes' (z uniform, φ uniform) restricted to the cap, which preserves area;
//   sphere, `from` inside or on it: the whole sphere, 4πr².
class EmitterDomain {
 public:
  EmitterDomain(const Emitter& emitter, const vec3& from);
  float area() const { return area_; }
  EmitterPoint point(vec2 u) const;

 private:
  const Emitter& emitter_;
  enum class Shape { Triangle, SphereCap, WholeSphere } shape_;
  Frame cap_frame_{vec3(0.0f, 0.0f, 1.0f)};  // z along centre → `from`
  float cap_cos_ = -1.0f;                    // r/d: the cap's cosine bound around the axis
  float area_ = 0.0f;
};

}  // namespace gibench::whitted
