// Scattering at a surface for the three material kinds of the scene format.
//
// Conventions (as in pbrt-v4): `wo` points away from the surface towards where the light
// goes (the viewer for camera paths), `wi` away from the surface towards where it comes from;
// both unit, in world space. Geometric-normal sides decide reflection vs transmission, so
// shading normals never let light leak through a surface.
#pragma once

#include "common/accel.h"
#include "common/math.h"

namespace gibench {

// Unpolarised Fresnel reflectance of a smooth dielectric interface (exact, not Schlick).
// cos_theta_i is measured against the normal on the incident side when positive; `eta` is
// n_transmitted / n_incident for cos_theta_i > 0. Returns 1 under total internal reflection.
float fresnel_dielectric(float cos_theta_i, float eta);

// Snell's law n_i sinθ_i = n_t sinθ_t (the lecture's c2 sinθ1 = c1 sinθ2 written in indices
// of refraction). `n` is on the side of `wo`, `eta` = n_t / n_i. False under total internal
// reflection.
bool refract(const vec3& wo, const vec3& n, float eta, vec3& wt);

// Mirror reflection of wo about n: r = 2(wo·n)n − wo, which is r = d − 2(d·n)n with
// d = −wo (docs/testing.md, "Mirror reflection").
inline vec3 reflect(const vec3& wo, const vec3& n) {
  return 2.0f * glm::dot(wo, n) * n - wo;
}

struct BsdfSample {
  vec3 wi{0.0f};
  Color weight{0.0f};  // f · |cos θ_i| / pdf  (for specular lobes: the lobe's own weight)
  float pdf = 0.0f;    // solid-angle density; for specular lobes the discrete probability
  bool specular = false;
};

// Evaluates f(wo, wi) for non-specular materials (zero for mirrors and dielectrics, whose
// BSDFs are Dirac deltas). Diffuse surfaces reflect on both sides.
Color bsdf_evaluate(const SurfaceHit& hit, const vec3& wo, const vec3& wi);
// Solid-angle density with which bsdf_sample picks wi (zero for specular materials).
float bsdf_pdf(const SurfaceHit& hit, const vec3& wo, const vec3& wi);
// Samples an incident direction; false when the sample carries no energy. `u_lobe` picks
// between reflection and refraction for dielectrics.
bool bsdf_sample(const SurfaceHit& hit, const vec3& wo, float u_lobe, vec2 u, BsdfSample& out);

inline bool is_specular(const Material& m) {
  return m.kind != MaterialKind::Diffuse;
}

}  // namespace gibench
