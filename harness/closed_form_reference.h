// Closed-form references (docs/references.md, "Closed forms"): scenes whose exact image is
// known, so their pin has no noise at all.
//
// The white furnace: a closed diffuse sphere of albedo ρ (per channel, ρ < 1) that emits Le
// on both sides, seen from strictly inside, with no other light. Every point inside sees the
// same radiance L, and the rendering equation L = Le + ρ L (a Lambertian surface under
// uniform incident radiance L reflects ρ L) gives, with unlimited bounces,
//     L = Le / (1 − ρ)       in every pixel and channel.
// A path tracer limited to n bounces converges to the partial sum Le (1 − ρ^(n+1)) / (1 − ρ)
// instead, so a render compared with this closed form needs max_bounces = -1.
#pragma once

#include <filesystem>
#include <string>

#include "common/math.h"
#include "common/scene.h"

namespace gibench {

struct ClosedFormImage {
  std::string name;     // "white_furnace"
  std::string formula;  // "L = Le / (1 - rho)"
  dvec3 albedo{0.0};    // ρ
  dvec3 emission{0.0};  // Le
  dvec3 radiance{0.0};  // L, every pixel
};

// The white furnace's exact image, or an InputError naming `scene_file`, the JSON path and the
// condition that fails: exactly one shape and no instances, an analytic sphere, a diffuse
// material with every albedo channel in [0, 1), emission on both sides (two_sided_emission),
// the camera strictly inside the sphere, no point or directional lights. The background does
// not matter: no camera path leaves the sphere.
ClosedFormImage white_furnace_closed_form(const Scene& scene,
                                          const std::filesystem::path& scene_file);

}  // namespace gibench
