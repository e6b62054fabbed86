// IEEE 754 binary16 ("half") encoding of the report's embedded HDR images: 16 bits per
// channel keep 11 significant bits over 2^-24 … 65504, enough for tone mapping at any
// exposure and for relMSE maps, at a third of float's size. The browser decodes it
// (reports/assets/hdr_image.js, HALF_TO_FLOAT).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace gibench {

inline constexpr float kLargestHalf = 65504.0f;

// Round to nearest, ties to even (as IEEE 754 and OpenEXR's half do); subnormals kept, NaN
// stays NaN, ±Inf stays ±Inf, finite values beyond ±65504 become ±Inf.
uint16_t float_to_half(float value);
float half_to_float(uint16_t bits);

// Pixels encoded for the page: little-endian halves, base64.
struct HalfImage {
  std::string base64;
  // Finite values beyond the half range, stored as ±65504 rather than ±Inf so the page's
  // tone mapping and error maps stay finite; the page names the count.
  size_t saturated_values = 0;
  size_t nonfinite_values = 0;  // NaN/Inf in the source (a failed cell's image)
};
HalfImage encode_half_image(std::span<const float> values);

}  // namespace gibench
