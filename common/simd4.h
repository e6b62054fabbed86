// Four floats at a time in SSE registers, for kernels that must give, lane by lane, the same
// bits as the scalar code they stand in for.
//
// Every operation here is one IEEE-754 operation per lane, rounded as its scalar twin is
// (+, −, ×, ÷ and √ are correctly rounded in SSE as in scalar SSE code, and x86-64's baseline
// has no FMA to contract them). The helpers that mirror a library function copy its exact
// definition, NaN and signed-zero cases included: `max` is std::max's `a < b ? b : a`, not
// SSE's maxps, which returns its second operand on ties, so max(+0, −0) would differ.
// A kernel written with these in the scalar code's order of operations therefore matches it
// bit for bit, which tests/test_path_tracer.cpp checks for the path tracer.
//
// The types are GCC/Clang vector extensions, so the arithmetic compiles for any target; on
// x86-64 (SSE2 is its baseline) they are SSE registers, and only `sqrt` needs an intrinsic.
#pragma once

#if defined(__SSE2__)
#include <immintrin.h>
#endif

#include <cmath>
#include <cstdint>

// D4's functions pass 32-byte vectors by value, which GCC notes would change the ABI between
// builds with and without AVX; they are all inline, so no such call crosses a library
// boundary.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

namespace gibench::simd4 {

typedef float F4 __attribute__((vector_size(16)));        // four floats
typedef int32_t I4 __attribute__((vector_size(16)));      // four lane masks (0 or −1) or ints
typedef uint32_t Bits4 __attribute__((vector_size(16)));  // four floats' bit patterns
// Four doubles and their lane masks, for the steps the scalar code takes in double (the
// ray-sphere quadratic). 32 bytes: without AVX, GCC splits each operation into two SSE2
// halves, which round exactly as scalar double code does.
typedef double D4 __attribute__((vector_size(32)));
typedef int64_t L4 __attribute__((vector_size(32)));

inline F4 splat(float v) {
  return F4{v, v, v, v};
}
inline Bits4 bits(F4 v) {
  return reinterpret_cast<Bits4>(v);
}
inline F4 from_bits(Bits4 b) {
  return reinterpret_cast<F4>(b);
}

// Lane by lane mask ? a : b.
inline F4 select(I4 mask, F4 a, F4 b) {
  const Bits4 m = reinterpret_cast<Bits4>(mask);
  return from_bits((m & bits(a)) | (~m & bits(b)));
}
inline I4 select(I4 mask, I4 a, I4 b) {
  return (mask & a) | (~mask & b);
}

inline D4 select(L4 mask, D4 a, D4 b) {
  return mask ? a : b;
}

inline F4 sqrt(F4 v) {  // correctly rounded, as std::sqrt
#if defined(__SSE2__)
  return reinterpret_cast<F4>(_mm_sqrt_ps(reinterpret_cast<__m128>(v)));
#else
  return F4{std::sqrt(v[0]), std::sqrt(v[1]), std::sqrt(v[2]), std::sqrt(v[3])};
#endif
}
inline F4 abs(F4 v) {  // std::fabs: clears the sign bit
  return from_bits(bits(v) & Bits4{0x7fffffffu, 0x7fffffffu, 0x7fffffffu, 0x7fffffffu});
}
inline F4 max(F4 a, F4 b) {  // std::max
  return select(a < b, b, a);
}
inline F4 min(F4 a, F4 b) {  // std::min: b < a ? b : a
  return select(b < a, b, a);
}
inline F4 copysign_one(F4 v) {  // std::copysign(1.0f, v)
  return from_bits((bits(v) & Bits4{0x80000000u, 0x80000000u, 0x80000000u, 0x80000000u}) |
                   bits(splat(1.0f)));
}
inline F4 safe_sqrt(F4 v) {  // math.h's safe_sqrt: √max(0, v)
  return sqrt(max(splat(0.0f), v));
}
inline I4 is_finite(F4 v) {
  const Bits4 exponent = bits(v) & Bits4{0x7f800000u, 0x7f800000u, 0x7f800000u, 0x7f800000u};
  return reinterpret_cast<I4>(exponent !=
                              Bits4{0x7f800000u, 0x7f800000u, 0x7f800000u, 0x7f800000u});
}

// math.h's next_float_towards, lane by lane.
inline F4 next_float_towards(F4 v, F4 side) {
  const Bits4 b = bits(v);
  const Bits4 towards_zero = (b ^ bits(side)) >> 31u;
  const F4 stepped = from_bits(b + 1u - 2u * towards_zero);
  const Bits4 sign = Bits4{0x80000000u, 0x80000000u, 0x80000000u, 0x80000000u};
  const F4 from_zero = from_bits((bits(side) & sign) | bits(splat(0x1p-149f)));
  const F4 moved = select(v == splat(0.0f), from_zero, stepped);
  return select((side > splat(0.0f)) | (side < splat(0.0f)), moved, v);
}

inline D4 sqrt(D4 v) {  // correctly rounded, lane by lane
  return D4{std::sqrt(v[0]), std::sqrt(v[1]), std::sqrt(v[2]), std::sqrt(v[3])};
}
inline D4 copysign(D4 magnitude, D4 sign) {  // std::copysign
  const uint64_t s = 0x8000000000000000u;
  typedef uint64_t Bits4d __attribute__((vector_size(32)));
  const Bits4d sign_bits = Bits4d{s, s, s, s};
  return reinterpret_cast<D4>((reinterpret_cast<Bits4d>(magnitude) & ~sign_bits) |
                              (reinterpret_cast<Bits4d>(sign) & sign_bits));
}
// Exact float → double, and double → float rounded to nearest, as static_cast.
inline D4 widen(F4 v) {
  return __builtin_convertvector(v, D4);
}
inline F4 narrow(D4 v) {
  return __builtin_convertvector(v, F4);
}
inline I4 narrow(L4 mask) {
  return __builtin_convertvector(mask, I4);
}

// std::fmax / std::fmin: the other operand where one is NaN. Used only for clamps against
// ±1, so the sign of a zero result (which the C standard leaves open) never arises.
inline F4 fmax(F4 a, F4 b) {
  return select(a != a, b, select(b != b, a, select(a < b, b, a)));
}
inline F4 fmin(F4 a, F4 b) {
  return select(a != a, b, select(b != b, a, select(b < a, b, a)));
}

// std::cos / std::sin lane by lane: the library's own results, so no polynomial of ours has
// to match its bits.
inline F4 cos(F4 v) {
  return F4{std::cos(v[0]), std::cos(v[1]), std::cos(v[2]), std::cos(v[3])};
}
inline F4 sin(F4 v) {
  return F4{std::sin(v[0]), std::sin(v[1]), std::sin(v[2]), std::sin(v[3])};
}

// Three lane vectors: four 3-vectors, one per lane, with glm's component-wise rounding: a
// dot product is (x·x' + y·y') + z·z', as glm evaluates it.
template <class T>
struct Lanes3 {
  T x, y, z;
};
using V3 = Lanes3<F4>;  // four vec3
using D3 = Lanes3<D4>;  // four dvec3

template <class T>
inline Lanes3<T> operator+(const Lanes3<T>& a, const Lanes3<T>& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class T>
inline Lanes3<T> operator-(const Lanes3<T>& a, const Lanes3<T>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class T>
inline Lanes3<T> operator-(const Lanes3<T>& a) {
  return {-a.x, -a.y, -a.z};
}
template <class T>
inline Lanes3<T> operator*(const Lanes3<T>& a, const Lanes3<T>& b) {
  return {a.x * b.x, a.y * b.y, a.z * b.z};
}
template <class T>
inline Lanes3<T> operator*(T s, const Lanes3<T>& a) {
  return {s * a.x, s * a.y, s * a.z};
}
template <class T>
inline Lanes3<T> operator*(const Lanes3<T>& a, T s) {
  return {a.x * s, a.y * s, a.z * s};
}
template <class T>
inline Lanes3<T> operator/(const Lanes3<T>& a, T s) {
  return {a.x / s, a.y / s, a.z / s};
}
template <class T>
inline T dot(const Lanes3<T>& a, const Lanes3<T>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline V3 abs(const V3& a) {
  return {abs(a.x), abs(a.y), abs(a.z)};
}
inline V3 select(I4 mask, const V3& a, const V3& b) {
  return {select(mask, a.x, b.x), select(mask, a.y, b.y), select(mask, a.z, b.z)};
}
inline D3 select(L4 mask, const D3& a, const D3& b) {
  return {select(mask, a.x, b.x), select(mask, a.y, b.y), select(mask, a.z, b.z)};
}
inline F4 max_component(const V3& v) {  // math.h's max_component
  return max(v.x, max(v.y, v.z));
}
inline D3 widen(const V3& v) {
  return {widen(v.x), widen(v.y), widen(v.z)};
}

}  // namespace gibench::simd4

#pragma GCC diagnostic pop
