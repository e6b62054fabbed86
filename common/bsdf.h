// Scattering at a surface for the material kinds of the scene format.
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

// What a path carries (Veach 1997, §3.7.5 and §5.2): radiance when it starts at the camera,
// importance (flux, for photons) when it starts at a light. With `wo` pointing back to where
// the path came from and `wi` the new direction, the two differ in two ways:
//  * refraction scales radiance by 1/η² (η = n_t / n_i, the path's direction reversed) but
//    not importance, whose flux is only split by Fresnel (pbrt-v4 §9.5.2);
//  * shading normals make the BSDF non-symmetric: the adjoint carries the factor
//    adjoint_shading_factor (Veach 1997, §5.3).
enum class TransportMode { Radiance, Importance };

// Veach 1997, eq. 5.17: |ω_o·n_s| |ω_i·n_g| / (|ω_o·n_g| |ω_i·n_s|), with ω_o pointing back to
// where an importance path came from and ω_i its new direction; 1 without shading normals,
// 0 where ω_o grazes the geometric surface.
float adjoint_shading_factor(const SurfaceHit& hit, const vec3& wo, const vec3& wi);

struct BsdfSample {
  vec3 wi{0.0f};
  Color weight{0.0f};  // f · |cos θ_i| / pdf  (for specular lobes: the lobe's own weight)
  float pdf = 0.0f;    // solid-angle density; for specular lobes the discrete probability
  bool specular = false;
  // The index whose radiance scaling 1/eta² `weight` holds: a refraction's relative index
  // n_t / n_i in Radiance mode, 1 otherwise (reflections; Importance mode, which does not
  // scale). Russian roulette leaves that scaling out of its survival probability (pbrt-v4
  // §13.1.4, "etaScale").
  float eta = 1.0f;
};

// Evaluates f(wo, wi) for non-specular materials (zero for mirrors and dielectrics, whose
// BSDFs are Dirac deltas): the radiance BSDF, wo towards the viewer. Diffuse surfaces and
// rough conductors reflect on both sides; rough dielectrics also transmit.
Color bsdf_evaluate(const SurfaceHit& hit, const vec3& wo, const vec3& wi);
// Solid-angle density with which bsdf_sample picks wi (zero for specular materials).
float bsdf_pdf(const SurfaceHit& hit, const vec3& wo, const vec3& wi);
// Samples an incident direction; false when the sample carries no energy. `u_lobe` picks
// between reflection and refraction for dielectrics. In Importance mode the weight is the
// adjoint's (see TransportMode); the direction and pdf are the same in both modes.
bool bsdf_sample(const SurfaceHit& hit, const vec3& wo, float u_lobe, vec2 u, BsdfSample& out,
                 TransportMode mode = TransportMode::Radiance);

// Specular: the BSDF is a Dirac delta, so no light sample or connection can meet it, only
// the BSDF's own sample. Diffuse and glossy (rough) materials are not.
inline bool is_specular(const Material& m) {
  return m.kind == MaterialKind::Mirror || m.kind == MaterialKind::Dielectric;
}
// GGX microfacet materials (common/microfacet_bsdf.h): neither specular nor diffuse.
inline bool is_glossy(const Material& m) {
  return m.kind == MaterialKind::RoughConductor || m.kind == MaterialKind::RoughDielectric;
}

}  // namespace gibench
