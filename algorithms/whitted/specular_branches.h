// The secondary rays of Whitted-style ray tracing at a specular surface: the lecture's
// ReflectRay and RefractRay sub-routines (CPSC 314, "Basic ray-tracing algorithm") and the
// weights Shade gives them (Whitted 1980, "An Improved Illumination Model for Shaded
// Display", eq. 1: I = I_local + k_s S + k_t T).
//
//   mirror:     one reflected ray r = d − 2(d·n)n, weight = the mirror's reflectance;
//   dielectric: both the reflected ray, weight F, and the refracted ray (Snell's law
//               n_i sinθ_i = n_t sinθ_t, the lecture's c2 sinθ1 = c1 sinθ2), weight
//               (1 − F)/η², with F the exact unpolarised Fresnel reflectance
//               (common/bsdf.h). Under total internal reflection only the reflected ray
//               exists, with weight 1.
//
// Unlike the path tracer, which picks one lobe with probability F, Whitted traces both
// branches every time: the weights are the Fresnel factors themselves, not ratios to a pdf.
// The 1/η² factor is the same radiance scaling across refraction as common/bsdf.cpp (Veach
// 1997, §5.2): following a camera ray into glass (η = n_t/n_i = 1.5) divides radiance by
// 2.25, following it out multiplies by 2.25, so a non-absorbing glass object under a uniform
// background renders exactly that background.
#pragma once

#include <optional>

#include "common/accel.h"

namespace gibench::whitted {

struct SpecularBranch {
  vec3 direction{0.0f};  // unit, leaving the surface
  Color weight{0.0f};    // the factor Shade applies to the radiance this ray brings back
  // False when an interpolated shading normal turned the direction to the wrong side of the
  // actual (geometric) surface; such a ray is not traced, as in bsdf_sample.
  bool leaves_correct_side = true;
};

struct SpecularBranches {
  std::optional<SpecularBranch> reflected;
  std::optional<SpecularBranch> refracted;  // dielectrics only, absent under TIR
  float fresnel = 1.0f;                     // F of a dielectric (1 under TIR); 1 for mirrors
  bool total_internal_reflection = false;
};

// The reflected and refracted rays leaving `hit` for a ray that arrived from direction
// `towards_viewer` (unit, pointing away from the surface, i.e. −d). Diffuse materials have
// no specular branches (both empty).
SpecularBranches specular_branches(const SurfaceHit& hit, const vec3& towards_viewer);

}  // namespace gibench::whitted
