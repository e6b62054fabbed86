// Form factors by ray casting through the shared Embree core (SceneView).
//
// The form factor F_ij is the fraction of the power leaving patch i diffusely that arrives
// at patch j (Goral et al. 1984; Cohen & Wallace, "Radiosity and Realistic Image
// Synthesis", eq. 4.12):
//   F_ij = 1/A_i ∫_i ∫_j cosθ_i cosθ_j V(x, y) / (π r²) dA_j dA_i.
// Two estimators:
//   hemisphere shooting (Malley's method; Shirley, "Radiosity via ray tracing", 1991): a
//     point uniform on i and a cosine-distributed direction hit j with probability exactly
//     F_ij, so hit counts / rays estimate a whole row F_i· at once, unbiased, with variance
//     F(1 − F)/N, including patches that share an edge with i (where the kernel is
//     singular). Progressive refinement shoots with it.
//   pair sampling (hierarchical radiosity's links): k points x_s uniform on i; to a
//     triangle piece j, F(dx_s → j) by Lambert's contour formula (exact, bounded, also for
//     patches sharing an edge; Baum, Rushmeier & Winget 1989) times the visibility of one
//     point y_s on j (Wallace, Elmquist & Haines 1989 use the same point-visibility
//     approximation); to a sphere cell, the kernel A_j cosθ_x cosθ_y V / (π r²) at a point
//     pair. One estimate serves both directions through reciprocity A_i F_ij = A_j F_ji.
#pragma once

#include <atomic>

#include "algorithms/radiosity/patch_hierarchy.h"
#include "algorithms/radiosity/patch_locator.h"

namespace gibench::radiosity {

struct FormFactorCounters {
  std::atomic<uint64_t> rays{0};
  std::atomic<uint64_t> unlocated_hits{0};  // a hit no patch claims (must stay 0)
};

// The patch a cosine-distributed ray from a uniform point on element `from` reaches, or −1
// when it leaves the scene. `u` holds four uniform numbers.
PatchHit shoot_hemisphere_ray(const SceneView& view, const PatchHierarchy& hierarchy,
                              const PatchLocator& locator, const Element& from, vec4 u,
                              FormFactorCounters& counters);

// The patch a ray from `from` in `direction` reaches (−1: none).
PatchHit shoot_ray_from_point(const SceneView& view, const PatchLocator& locator,
                              const ElementPoint& from, const vec3& direction,
                              FormFactorCounters& counters);

// A cosine-distributed ray from a fixed point with normal `normal` (a differential area).
PatchHit shoot_hemisphere_ray_from_point(const SceneView& view, const PatchLocator& locator,
                                         const ElementPoint& from, vec2 u,
                                         FormFactorCounters& counters);

struct PairFormFactor {
  float with_visibility = 0.0f;  // F_ij
  float unoccluded = 0.0f;       // the same without V: the refinement oracle's bound
};

PairFormFactor estimate_pair_form_factor(const SceneView& view, const PatchHierarchy& hierarchy,
                                         const Element& from, const Element& to, int samples,
                                         Sampler& sampler, FormFactorCounters& counters);

// Irradiance that a point light of intensity I at `light` gives element e, averaged over
// its area by `samples` shadow rays: (1/k) Σ_s I cosθ_s V_s / r_s². Reflected, it adds
// ρ·E to the element's radiosity (the light is "shot directly to patches").
Color point_light_irradiance(const SceneView& view, const PatchHierarchy& hierarchy,
                             const Element& e, const PointLight& light, int samples,
                             Sampler& sampler, FormFactorCounters& counters);

// ρ_i·(irradiance from every point light) per patch: the radiosity the point lights give
// the patches directly. Patch p's shadow rays use Sampler(seed, p, light, stream).
std::vector<Color> reflected_point_light_radiosity(const SceneView& view,
                                                   const PatchHierarchy& hierarchy, int samples,
                                                   uint64_t seed, FormFactorCounters& counters);

}  // namespace gibench::radiosity
