#include "reports/half_float.h"

#include <zlib.h>

#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>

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
  out.halves.reserve(values.size());
  for (float v : values) {
    if (!std::isfinite(v)) {
      ++out.nonfinite_values;
    } else if (std::fabs(v) > kLargestHalf) {
      ++out.saturated_values;
      v = std::copysign(kLargestHalf, v);
    }
    out.halves.push_back(float_to_half(v));
  }
  const size_t n = out.halves.size();
  std::vector<uint8_t> planes(2 * n);
  for (size_t i = 0; i < n; ++i) {
    planes[i] = static_cast<uint8_t>(out.halves[i] & 0xFFu);
    planes[n + i] = static_cast<uint8_t>(out.halves[i] >> 8);
  }
  uLongf size = compressBound(static_cast<uLong>(planes.size()));
  std::vector<uint8_t> deflated(size);
  if (compress2(deflated.data(), &size, planes.data(), static_cast<uLong>(planes.size()),
                Z_BEST_COMPRESSION) != Z_OK)
    throw std::runtime_error("zlib could not deflate a report image");
  deflated.resize(size);
  out.packed = base64_encode(deflated);
  return out;
}

std::vector<uint16_t> unpack_halves(const std::string& packed) {
  const std::vector<uint8_t> deflated = base64_decode(packed);
  std::vector<uint8_t> planes;
  z_stream stream{};
  if (inflateInit(&stream) != Z_OK) throw std::runtime_error("zlib: inflateInit failed");
  stream.next_in = const_cast<Bytef*>(deflated.data());
  stream.avail_in = static_cast<uInt>(deflated.size());
  int status = Z_OK;
  uint8_t chunk[1 << 14];
  while (status == Z_OK) {
    stream.next_out = chunk;
    stream.avail_out = sizeof(chunk);
    status = inflate(&stream, Z_NO_FLUSH);
    planes.insert(planes.end(), chunk, chunk + (sizeof(chunk) - stream.avail_out));
  }
  inflateEnd(&stream);
  if (status != Z_STREAM_END || planes.size() % 2 != 0)
    throw std::runtime_error("not a packed half image");
  const size_t n = planes.size() / 2;
  std::vector<uint16_t> halves(n);
  for (size_t i = 0; i < n; ++i)
    halves[i] = static_cast<uint16_t>(planes[i] | (planes[n + i] << 8));
  return halves;
}

}  // namespace gibench
