#include "reports/half_float.h"

#include <bit>
#include <cmath>
#include <limits>

#include "reports/base64.h"

namespace gibench {

uint16_t float_to_half(float value) {
  const uint32_t f = std::bit_cast<uint32_t>(value);
  const uint16_t sign = static_cast<uint16_t>((f >> 16) & 0x8000u);
  const uint32_t exponent = (f >> 23) & 0xFFu;
  uint32_t mantissa = f & 0x7FFFFFu;
  if (exponent == 0xFF) {  // Inf or NaN; a NaN keeps a set quiet bit
    return static_cast<uint16_t>(sign | 0x7C00u | (mantissa ? 0x200u | (mantissa >> 13) : 0u));
  }
  const int unbiased = static_cast<int>(exponent) - 127;
  if (unbiased > 15) return static_cast<uint16_t>(sign | 0x7C00u);  // overflow: ±Inf
  if (unbiased >= -14) {
    // Normal half: keep 10 mantissa bits, round the 13 dropped ones to nearest even. A
    // carry out of the mantissa correctly bumps the exponent (and reaches Inf past 65504).
    uint32_t half = (static_cast<uint32_t>(unbiased + 15) << 10) | (mantissa >> 13);
    const uint32_t dropped = mantissa & 0x1FFFu;
    if (dropped > 0x1000u || (dropped == 0x1000u && (half & 1u))) ++half;
    return static_cast<uint16_t>(sign | half);
  }
  if (unbiased < -25) return sign;  // below half the smallest subnormal: ±0
  // Subnormal half: value = m · 2^-24 with m < 1024; shift the full significand.
  mantissa |= 0x800000u;
  const int shift = -unbiased - 1;  // 14 … 24: bits dropped from the 24-bit significand
  uint32_t half = mantissa >> shift;
  const uint32_t dropped = mantissa & ((1u << shift) - 1u);
  const uint32_t halfway = 1u << (shift - 1);
  if (dropped > halfway || (dropped == halfway && (half & 1u))) ++half;
  return static_cast<uint16_t>(sign | half);
}

float half_to_float(uint16_t bits) {
  const float sign = (bits & 0x8000u) ? -1.0f : 1.0f;
  const int exponent = (bits >> 10) & 0x1F;
  const int mantissa = bits & 0x3FF;
  if (exponent == 0) return sign * std::ldexp(static_cast<float>(mantissa), -24);
  if (exponent == 31)
    return mantissa ? std::numeric_limits<float>::quiet_NaN()
                    : sign * std::numeric_limits<float>::infinity();
  return sign * std::ldexp(static_cast<float>(mantissa + 1024), exponent - 25);
}

HalfImage encode_half_image(std::span<const float> values) {
  HalfImage out;
  std::vector<uint8_t> bytes;
  bytes.reserve(values.size() * 2);
  for (float v : values) {
    if (!std::isfinite(v)) {
      ++out.nonfinite_values;
    } else if (std::fabs(v) > kLargestHalf) {
      ++out.saturated_values;
      v = std::copysign(kLargestHalf, v);
    }
    const uint16_t h = float_to_half(v);
    bytes.push_back(static_cast<uint8_t>(h & 0xFFu));
    bytes.push_back(static_cast<uint8_t>(h >> 8));
  }
  out.base64 = base64_encode(bytes);
  return out;
}

}  // namespace gibench
