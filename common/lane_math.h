// The arithmetic that gibench's generic math is written in, for one lane (float, vec3,
// bool) and for four or eight (simd.h's F4, V3, I4 and F8, V8, I8), so that one template
// body serves the scalar code and the lane kernels and gives all of them the same bits
// (docs/performance.md, "Four lanes, one source").
//
// A template body brings these names in with `using namespace lane;` and is written in the
// scalar code's order of operations. It may not branch on a number: a condition becomes a
// mask (bool or I4/I8, combined with &&, || and !, which GCC defines lane by lane for vector
// masks), and `select(mask, a, b)` takes mask ? a : b. Both sides of a select are computed,
// so a scalar instance computes what its old early return skipped; where that cost matters,
// the scalar caller tests the mask first.
//
// The scalar overloads are the library functions the scalar code always called (std::max is
// `a < b ? b : a`, whose NaN and signed-zero cases simd.h's max copies), so instantiating a
// template for float changes no bit of the scalar code. One exception: abs of a vec3 is
// std::fabs per component, not glm::abs (`x >= 0 ? x : -x`, a branch per component that
// keeps −0); the two differ only in the sign of a zero, where fabs agrees with simd::abs.
#pragma once

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <utility>

#include "common/math.h"
#include "common/simd.h"

namespace gibench::lane {

// The vector and mask types that go with a number type.
template <class F>
struct Types;
template <>
struct Types<float> {
  using Vec3 = vec3;
  using Mask = bool;
  using Double = double;
  using DVec3 = dvec3;
  using DMask = bool;
};
template <simd::FloatLanes F>
struct Types<F> {
  using Vec3 = simd::Lanes3<F>;
  using Mask = typename simd::LanesFor<F>::Mask;
  using Double = typename simd::LanesFor<F>::Double;
  using DVec3 = simd::Lanes3<Double>;
  using DMask = typename simd::LanesFor<F>::DMask;
};
template <class F>
using Vec3Of = typename Types<F>::Vec3;
template <class F>
using MaskOf = typename Types<F>::Mask;
template <class F>
using DoubleOf = typename Types<F>::Double;
template <class F>
using DVec3Of = typename Types<F>::DVec3;
template <class F>
using DMaskOf = typename Types<F>::DMask;

// A constant in every lane (exact: every constant passed is a float or a double already).
template <class T>
inline T splat(double v) {
  if constexpr (std::is_floating_point_v<T>) {
    return static_cast<T>(v);
  } else {
    using Element = std::remove_reference_t<decltype(std::declval<T>()[0])>;
    return simd::splat<T>(static_cast<Element>(v));
  }
}

// ---- One lane.
inline float select(bool mask, float a, float b) {
  return mask ? a : b;
}
inline double select(bool mask, double a, double b) {
  return mask ? a : b;
}
// Lane by lane: `mask ? a : b` on whole vectors compiles to a select of their addresses
// through memory.
inline vec3 select(bool mask, const vec3& a, const vec3& b) {
  return vec3(mask ? a.x : b.x, mask ? a.y : b.y, mask ? a.z : b.z);
}
inline dvec3 select(bool mask, const dvec3& a, const dvec3& b) {
  return mask ? a : b;
}
inline float sqrt(float v) {
  return std::sqrt(v);
}
inline double sqrt(double v) {
  return std::sqrt(v);
}
inline float abs(float v) {
  return std::fabs(v);
}
// Not glm::abs (the header's note): its branches follow a normal's signs and mispredict.
inline vec3 abs(const vec3& v) {
  return vec3(std::fabs(v.x), std::fabs(v.y), std::fabs(v.z));
}
inline float max(float a, float b) {
  return std::max(a, b);
}
inline float min(float a, float b) {
  return std::min(a, b);
}
inline float fmax(float a, float b) {
  return std::fmax(a, b);
}
inline float fmin(float a, float b) {
  return std::fmin(a, b);
}
inline float cos(float v) {
  return std::cos(v);
}
inline float sin(float v) {
  return std::sin(v);
}
inline float copysign_one(float v) {
  return std::copysign(1.0f, v);
}
inline double copysign(double magnitude, double sign) {
  return std::copysign(magnitude, sign);
}
inline bool is_finite(float v) {
  return std::isfinite(v);
}
inline double widen(float v) {
  return v;
}
inline dvec3 widen(const vec3& v) {
  return dvec3(v);
}
inline float narrow(double v) {
  return static_cast<float>(v);
}
inline bool narrow(bool mask) {
  return mask;
}
using gibench::max_component;
using gibench::next_float_towards;
using gibench::safe_sqrt;
using glm::dot;

// ---- Four or eight lanes.
using simd::abs;
using simd::copysign;
using simd::copysign_one;
using simd::cos;
using simd::dot;
using simd::fmax;
using simd::fmin;
using simd::is_finite;
using simd::max;
using simd::max_component;
using simd::min;
using simd::narrow;
using simd::next_float_towards;
using simd::safe_sqrt;
using simd::select;
using simd::sin;
using simd::sqrt;
using simd::widen;

// ---- Written once for both.
// glm::normalize's v · (1/√(v·v)); for vec3, glm's own (found by argument-dependent lookup,
// and more specialised) is called, with the same operations.
template <class V>
inline V normalize(const V& v) {
  using F = decltype(v.x);
  return v * (splat<F>(1.0f) / sqrt(dot(v, v)));
}

}  // namespace gibench::lane
