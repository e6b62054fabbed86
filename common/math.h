// Small vector-math layer over GLM shared by every layer of gibench.
//
// Geometry is single precision (Embree works in float); film accumulation is double
// (see film.h). Colours are linear RGB stored as vec3.
#pragma once

#include <glm/glm.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace gibench {

using vec2 = glm::vec2;
using vec3 = glm::vec3;
using vec4 = glm::vec4;
using dvec3 = glm::dvec3;
using mat3 = glm::mat3;
using mat4 = glm::mat4;
using Color = glm::vec3;

inline constexpr float kPi = 3.14159265358979323846f;
inline constexpr float kInvPi = 1.0f / kPi;
inline constexpr float kTwoPi = 2.0f * kPi;
inline constexpr float kInfinity = std::numeric_limits<float>::infinity();
// Largest float below 1: what a [0,1) uniform variate can reach at most (1 - 2^-24).
inline constexpr float kOneMinusEpsilon = 0x1.fffffep-1f;

// std::max rather than std::fmax: fmax's NaN rules make it a library call on the hot path.
inline float max_component(const vec3& v) {
  return std::max(v.x, std::max(v.y, v.z));
}

// Rec. 709 / sRGB luminance of a linear RGB colour.
inline float luminance(const Color& c) {
  return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b;
}

// The float adjacent to v on the side that `side`'s sign points to (v itself when side is
// zero or NaN; the smallest subnormal of that sign when v is ±0): std::nextafter(v, ±∞)
// without the library call. Away from zero adds one to v's bits, towards it subtracts one:
// the two signs agree or they do not. Written on the bits: the two rare cases (v = ±0, no
// side) become predictable integer tests, where float comparisons feeding a `?:` cost more
// (blending with all-ones masks instead measured no faster, with more instructions).
inline float next_float_towards(float v, float side) {
  const uint32_t b = std::bit_cast<uint32_t>(v);
  const uint32_t side_bits = std::bit_cast<uint32_t>(side);
  const uint32_t towards_zero = (b ^ side_bits) >> 31;
  const uint32_t stepped = b + 1u - 2u * towards_zero;
  const uint32_t from_zero = (side_bits & 0x80000000u) | 1u;
  const uint32_t moved = (b << 1) == 0u ? from_zero : stepped;
  // side is neither ±0 nor NaN: its magnitude's bits lie in [1, +∞'s].
  const bool has_side = (side_bits & 0x7fffffffu) - 1u < 0x7f800000u;
  return std::bit_cast<float>(has_side ? moved : b);
}

// `&` rather than `&&`: one test of three comparisons, not three branches, which a path's
// throughputs and BSDF values make unpredictable.
inline bool is_black(const Color& c) {
  return (c.r == 0.0f) & (c.g == 0.0f) & (c.b == 0.0f);
}

inline bool is_finite(const vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

inline float safe_sqrt(float x) {
  return std::sqrt(std::max(0.0f, x));  // NaN → 0 as well
}

}  // namespace gibench
