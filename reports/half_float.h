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

// Pixels encoded for the page. The halves' low bytes come first, then their high bytes (the
// high bytes, sign and exponent, vary slowly over an image and compress well apart from the
// noisy low bytes), deflated in the zlib format (RFC 1950) and written in base64: the
// browser undoes it with DecompressionStream('deflate') (reports/assets/hdr_image.js). On
// the default matrix this is 53 % of the raw halves' size.
struct HalfImage {
  std::vector<uint16_t> halves;
  std::string packed;
  // Finite values beyond the half range, stored as ±65504 rather than ±Inf so the page's
  // tone mapping and error maps stay finite; the page names the count.
  size_t saturated_values = 0;
  size_t nonfinite_values = 0;  // NaN/Inf in the source (a failed cell's image)
};
HalfImage encode_half_image(std::span<const float> values);
// The inverse of the packing, for tests: the halves of `packed`; throws on malformed data.
std::vector<uint16_t> unpack_halves(const std::string& packed);

}  // namespace gibench
