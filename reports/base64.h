// Base64 (RFC 4648, standard alphabet, with padding): how the report embeds binary image
// data in its HTML so the page needs no other file; the browser decodes it with atob().
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace gibench {

std::string base64_encode(std::span<const uint8_t> bytes);
// The inverse; throws std::runtime_error on a character outside the alphabet.
std::vector<uint8_t> base64_decode(const std::string& text);

}  // namespace gibench
