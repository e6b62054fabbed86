// One stored photon in 32 bytes (Jensen 2001 packs his in 20 bytes with a shared-exponent
// power; gibench keeps the power in float RGB so that photon powers sum exactly to a
// light's power, and spends the rest on an octahedral direction and the path type).
//
// The incident direction is stored octahedrally in two 16-bit integers (Cigolle et al.,
// "A Survey of Efficient Representations for Independent Unit Vectors", JCGT 3(2), 2014):
// the worst-case angular error is below 0.01°, far under what a density estimate resolves,
// and decoding needs no trigonometry.
#pragma once

#include <cstdint>

#include "common/math.h"

namespace gibench {

// How the photon's path reached the surface where it is stored (Jensen 2001, ch. 9: the
// decomposition that lets a renderer compute each part with the best estimator).
enum class PhotonPath : uint32_t {
  Direct = 0,    // light → this diffuse surface (no scattering before)
  Caustic = 1,   // light → specular+ → this diffuse surface
  Indirect = 2,  // at least one diffuse scattering before this surface
};

// Bit mask over PhotonPath values, to choose which stored photons an estimate uses.
inline constexpr uint32_t photon_path_bit(PhotonPath path) {
  return 1u << static_cast<uint32_t>(path);
}
inline constexpr uint32_t kAllPhotonPaths = photon_path_bit(PhotonPath::Direct) |
                                            photon_path_bit(PhotonPath::Caustic) |
                                            photon_path_bit(PhotonPath::Indirect);

// Octahedral map of a unit vector to [0, 65535]², and back.
inline void encode_octahedral(const vec3& v, uint16_t out[2]) {
  const float l1 = std::fabs(v.x) + std::fabs(v.y) + std::fabs(v.z);
  vec2 p(v.x / l1, v.y / l1);
  if (v.z < 0.0f) {
    // Fold the lower hemisphere over the diagonals; sign never 0 so the fold is continuous.
    const vec2 sign(p.x >= 0.0f ? 1.0f : -1.0f, p.y >= 0.0f ? 1.0f : -1.0f);
    p = (vec2(1.0f) - glm::abs(vec2(p.y, p.x))) * sign;
  }
  for (int i = 0; i < 2; ++i) {
    const float q = glm::clamp(p[i] * 0.5f + 0.5f, 0.0f, 1.0f) * 65535.0f;
    out[i] = static_cast<uint16_t>(std::lround(q));
  }
}

inline vec3 decode_octahedral(const uint16_t in[2]) {
  const vec2 p(static_cast<float>(in[0]) / 65535.0f * 2.0f - 1.0f,
               static_cast<float>(in[1]) / 65535.0f * 2.0f - 1.0f);
  vec3 v(p.x, p.y, 1.0f - std::fabs(p.x) - std::fabs(p.y));
  if (v.z < 0.0f) {
    const vec2 sign(v.x >= 0.0f ? 1.0f : -1.0f, v.y >= 0.0f ? 1.0f : -1.0f);
    const vec2 folded = (vec2(1.0f) - glm::abs(vec2(v.y, v.x))) * sign;
    v.x = folded.x;
    v.y = folded.y;
  }
  return glm::normalize(v);
}

struct Photon {
  float position[3];
  float power[3];        // flux Φ carried, per channel (watts in scene units)
  uint16_t incident[2];  // octahedral unit direction towards where the photon came from
  uint32_t path;         // a PhotonPath value

  vec3 point() const { return vec3(position[0], position[1], position[2]); }
  Color flux() const { return Color(power[0], power[1], power[2]); }
  vec3 incident_direction() const { return decode_octahedral(incident); }
  PhotonPath path_type() const { return static_cast<PhotonPath>(path); }

  static Photon make(const vec3& p, const Color& flux, const vec3& towards_source,
                     PhotonPath type) {
    Photon photon{};
    for (int i = 0; i < 3; ++i) {
      photon.position[i] = p[i];
      photon.power[i] = flux[i];
    }
    encode_octahedral(towards_source, photon.incident);
    photon.path = static_cast<uint32_t>(type);
    return photon;
  }
};

static_assert(sizeof(Photon) <= 32,
              "photons must stay compact: at most 32 bytes (docs/algorithms.md)");

}  // namespace gibench
