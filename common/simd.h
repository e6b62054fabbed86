// Floats W at a time (W = 4 or 8), for kernels that must give, lane by lane, the same bits
// as the scalar code they stand in for.
//
// Every operation here is one IEEE-754 operation per lane, rounded as its scalar twin is
// (+, −, ×, ÷ and √ are correctly rounded in SSE and AVX as in scalar SSE code, and neither
// x86-64's baseline nor the AVX2 target the eight-lane kernel is compiled for enables FMA, so
// nothing is contracted). The helpers that mirror a library function copy its exact
// definition, NaN and signed-zero cases included: `max` is std::max's `a < b ? b : a`, not
// SSE's maxps, which returns its second operand on ties, so max(+0, −0) would differ.
// A kernel written with these in the scalar code's order of operations therefore matches it
// bit for bit, which tests/test_path_tracer.cpp checks for the path tracer.
//
// The types are GCC/Clang vector extensions, so the arithmetic compiles for any target: four
// floats are one SSE register; eight are one AVX register where the function is compiled for
// AVX, two SSE registers otherwise. Only `sqrt` needs an intrinsic.
//
// One width is one set of types, `Lanes<W>`; the functions are templates over the float
// vector type (constrained by `FloatLanes`), so one definition serves every width.
#pragma once

#if defined(__SSE2__)
#include <immintrin.h>
#endif

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>

// The double lanes are 32 or 64 bytes passed by value, which GCC notes would change the ABI
// between builds with and without AVX; the functions are all inline, so no such call crosses
// a library boundary.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

namespace gibench::simd {

template <size_t W>
struct Lanes {
  typedef float Float __attribute__((vector_size(4 * W)));    // W floats
  typedef int32_t Mask __attribute__((vector_size(4 * W)));   // W lane masks (0 or −1)
  typedef uint32_t Bits __attribute__((vector_size(4 * W)));  // W floats' bit patterns
  // W doubles, their masks and bits, for the steps the scalar code takes in double (the
  // ray-sphere quadratic). Wider than the target's registers, GCC splits each operation into
  // halves, which round exactly as scalar double code does.
  typedef double Double __attribute__((vector_size(8 * W)));
  typedef int64_t DMask __attribute__((vector_size(8 * W)));
  typedef uint64_t DBits __attribute__((vector_size(8 * W)));
};

// What a type that is not a lane vector maps to: no types at all, so that a helper's
// signature naming LanesFor<float>::Mask fails substitution quietly (SFINAE) when overload
// resolution tries it for a scalar, instead of declaring a zero-size vector.
template <>
struct Lanes<0> {};

// Which Lanes a vector type belongs to (W is not deducible from Lanes<W>::Float, so the
// widths are searched).
namespace detail {
template <class T, size_t... Ws>
struct FindLanes;
template <class T>
struct FindLanes<T> {
  static constexpr size_t width = 0;
};
template <class T, size_t W, size_t... Rest>
struct FindLanes<T, W, Rest...> {
  static constexpr size_t width = std::is_same_v<T, typename Lanes<W>::Float> ||
                                          std::is_same_v<T, typename Lanes<W>::Mask> ||
                                          std::is_same_v<T, typename Lanes<W>::Bits> ||
                                          std::is_same_v<T, typename Lanes<W>::Double> ||
                                          std::is_same_v<T, typename Lanes<W>::DMask>
                                      ? W
                                      : FindLanes<T, Rest...>::width;
};
}  // namespace detail

// The widths kernels use.
template <class T>
inline constexpr size_t width_of = detail::FindLanes<T, 4, 8>::width;
template <class T>
using LanesFor = Lanes<width_of<T>>;

template <class T>
concept FloatLanes = (width_of<T> != 0) && std::is_same_v<T, typename LanesFor<T>::Float>;
template <class T>
concept MaskLanes = (width_of<T> != 0) && std::is_same_v<T, typename LanesFor<T>::Mask>;
template <class T>
concept DoubleLanes = (width_of<T> != 0) && std::is_same_v<T, typename LanesFor<T>::Double>;
template <class T>
concept DoubleMaskLanes = (width_of<T> != 0) && std::is_same_v<T, typename LanesFor<T>::DMask>;

using F4 = Lanes<4>::Float;
using I4 = Lanes<4>::Mask;
using F8 = Lanes<8>::Float;
using I8 = Lanes<8>::Mask;

// A value in every lane (any vector type).
template <class T, class E>
inline T splat(E v) {
  T out;
  for (size_t l = 0; l < sizeof(T) / sizeof(out[0]); ++l) out[l] = v;
  return out;
}

template <FloatLanes F>
inline typename LanesFor<F>::Bits bits(F v) {
  return reinterpret_cast<typename LanesFor<F>::Bits>(v);
}
template <class B>
inline typename LanesFor<B>::Float from_bits(B b) {
  return reinterpret_cast<typename LanesFor<B>::Float>(b);
}

// Lane by lane mask ? a : b.
template <FloatLanes F>
inline F select(typename LanesFor<F>::Mask mask, F a, F b) {
  const auto m = reinterpret_cast<typename LanesFor<F>::Bits>(mask);
  return from_bits((m & bits(a)) | (~m & bits(b)));
}
template <MaskLanes I>
inline I select(I mask, I a, I b) {
  return (mask & a) | (~mask & b);
}
template <DoubleLanes D>
inline D select(typename LanesFor<D>::DMask mask, D a, D b) {
  return mask ? a : b;
}

template <FloatLanes F>
inline F sqrt(F v) {  // correctly rounded, as std::sqrt
#if defined(__AVX__)
  if constexpr (width_of<F> == 8)
    return reinterpret_cast<F>(_mm256_sqrt_ps(reinterpret_cast<__m256>(v)));
#endif
#if defined(__SSE2__)
  if constexpr (width_of<F> == 4) {
    return reinterpret_cast<F>(_mm_sqrt_ps(reinterpret_cast<__m128>(v)));
  } else {
    F out;
    for (size_t half = 0; half < width_of<F>; half += 4) {
      const __m128 r = _mm_sqrt_ps(_mm_set_ps(v[half + 3], v[half + 2], v[half + 1], v[half]));
      for (size_t l = 0; l < 4; ++l) out[half + l] = r[l];
    }
    return out;
  }
#else
  F out;
  for (size_t l = 0; l < width_of<F>; ++l) out[l] = std::sqrt(v[l]);
  return out;
#endif
}
template <FloatLanes F>
inline F abs(F v) {  // std::fabs: clears the sign bit
  return from_bits(bits(v) & 0x7fffffffu);
}
template <FloatLanes F>
inline F max(F a, F b) {  // std::max
  return select(a < b, b, a);
}
template <FloatLanes F>
inline F min(F a, F b) {  // std::min: b < a ? b : a
  return select(b < a, b, a);
}
template <FloatLanes F>
inline F copysign_one(F v) {  // std::copysign(1.0f, v)
  return from_bits((bits(v) & 0x80000000u) | bits(splat<F>(1.0f)));
}
template <FloatLanes F>
inline F safe_sqrt(F v) {  // math.h's safe_sqrt: √max(0, v)
  return sqrt(max(splat<F>(0.0f), v));
}
template <FloatLanes F>
inline typename LanesFor<F>::Mask is_finite(F v) {
  return reinterpret_cast<typename LanesFor<F>::Mask>((bits(v) & 0x7f800000u) != 0x7f800000u);
}

// math.h's next_float_towards, lane by lane.
template <FloatLanes F>
inline F next_float_towards(F v, F side) {
  const auto b = bits(v);
  const auto towards_zero = (b ^ bits(side)) >> 31u;
  const F stepped = from_bits(b + 1u - 2u * towards_zero);
  const F from_zero = from_bits((bits(side) & 0x80000000u) | bits(splat<F>(0x1p-149f)));
  const F moved = select(v == splat<F>(0.0f), from_zero, stepped);
  return select((side > splat<F>(0.0f)) | (side < splat<F>(0.0f)), moved, v);
}

template <DoubleLanes D>
inline D sqrt(D v) {  // correctly rounded, lane by lane
  D out;
  for (size_t l = 0; l < width_of<D>; ++l) out[l] = std::sqrt(v[l]);
  return out;
}
template <DoubleLanes D>
inline D copysign(D magnitude, D sign) {  // std::copysign
  using DBits = typename LanesFor<D>::DBits;
  constexpr uint64_t s = 0x8000000000000000u;
  return reinterpret_cast<D>((reinterpret_cast<DBits>(magnitude) & ~s) |
                             (reinterpret_cast<DBits>(sign) & s));
}
// Exact float → double, and double → float rounded to nearest, as static_cast.
template <FloatLanes F>
inline typename LanesFor<F>::Double widen(F v) {
  return __builtin_convertvector(v, typename LanesFor<F>::Double);
}
template <DoubleLanes D>
inline typename LanesFor<D>::Float narrow(D v) {
  return __builtin_convertvector(v, typename LanesFor<D>::Float);
}
template <DoubleMaskLanes L>
inline typename LanesFor<L>::Mask narrow(L mask) {
  return __builtin_convertvector(mask, typename LanesFor<L>::Mask);
}

// std::fmax / std::fmin: the other operand where one is NaN. Used only for clamps against
// ±1, so the sign of a zero result (which the C standard leaves open) never arises.
template <FloatLanes F>
inline F fmax(F a, F b) {
  return select(a != a, b, select(b != b, a, select(a < b, b, a)));
}
template <FloatLanes F>
inline F fmin(F a, F b) {
  return select(a != a, b, select(b != b, a, select(b < a, b, a)));
}

// std::cos / std::sin lane by lane: the library's own results, so no polynomial of ours has
// to match its bits.
template <FloatLanes F>
inline F cos(F v) {
  F out;
  for (size_t l = 0; l < width_of<F>; ++l) out[l] = std::cos(v[l]);
  return out;
}
template <FloatLanes F>
inline F sin(F v) {
  F out;
  for (size_t l = 0; l < width_of<F>; ++l) out[l] = std::sin(v[l]);
  return out;
}

// Three lane vectors: W 3-vectors, one per lane, with glm's component-wise rounding: a
// dot product is (x·x' + y·y') + z·z', as glm evaluates it.
template <class T>
struct Lanes3 {
  T x, y, z;
};
using V3 = Lanes3<F4>;  // four vec3
using V8 = Lanes3<F8>;  // eight vec3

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
template <FloatLanes F>
inline Lanes3<F> abs(const Lanes3<F>& a) {
  return {abs(a.x), abs(a.y), abs(a.z)};
}
template <FloatLanes F>
inline Lanes3<F> select(typename LanesFor<F>::Mask mask, const Lanes3<F>& a, const Lanes3<F>& b) {
  return {select(mask, a.x, b.x), select(mask, a.y, b.y), select(mask, a.z, b.z)};
}
template <DoubleLanes D>
inline Lanes3<D> select(typename LanesFor<D>::DMask mask, const Lanes3<D>& a, const Lanes3<D>& b) {
  return {select(mask, a.x, b.x), select(mask, a.y, b.y), select(mask, a.z, b.z)};
}
template <FloatLanes F>
inline F max_component(const Lanes3<F>& v) {  // math.h's max_component
  return max(v.x, max(v.y, v.z));
}
template <FloatLanes F>
inline Lanes3<typename LanesFor<F>::Double> widen(const Lanes3<F>& v) {
  return {widen(v.x), widen(v.y), widen(v.z)};
}

}  // namespace gibench::simd

#pragma GCC diagnostic pop
