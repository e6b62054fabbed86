// The two glossy materials of the scene format, in a local frame whose +z is the shading
// normal on ω_o's side (docs/algorithms.md, "Material model"): both are GGX microfacet BSDFs
// (common/ggx.h) sampled by their visible normals (Heitz 2018).
//
//  * Rough conductor: f = F(ω_o·h) D(h) G2(ω_o, ω_i) / (4 cos θ_o cos θ_i) with h the half
//    vector (Walter et al. 2007, eq. 20) and F Schlick's approximation
//    F0 + (1 − F0)(1 − ω_o·h)⁵ (Schlick 1994), F0 the RGB reflectance at normal
//    incidence.
//  * Rough dielectric: the same reflection with the exact dielectric Fresnel term, plus
//    transmission through the microfacets, Walter et al. 2007, eq. 21, with the generalised
//    half vector h ∝ −(ω_o + η ω_i) (eq. 16) and the Jacobian η²|ω_i·h| / (ω_o·h + η ω_i·h)²
//    (eq. 17). η = n_far / n_near: the index on the side ω_o does not see over the one it
//    does.
//
// Single scattering only: light that the masking term G2 stops is lost, not scattered again
// among the facets, so a white rough surface reflects less than 1 (Heitz et al. 2016,
// "Multiple-Scattering Microfacet BSDFs with the Smith Model", §1); the loss grows with α.
//
// f is the BSDF for radiance (common/bsdf.h, TransportMode): with ω_o towards the viewer.
// Sampling returns the weight f·|cos θ_i|/pdf in closed form, G2/G1 times the Fresnel term
// of the lobe (1/η² more for radiance through the interface), not by dividing the two.
#pragma once

#include "common/bsdf.h"

namespace gibench::microfacet {

struct LocalSample {
  vec3 wi{0.0f};
  Color weight{0.0f};
  float pdf = 0.0f;
  float eta = 1.0f;  // the index of the radiance scaling `weight` holds (BsdfSample::eta)
};

Color conductor_evaluate(const vec3& wo, const vec3& wi, float alpha, const Color& f0);
float conductor_pdf(const vec3& wo, const vec3& wi, float alpha);
bool conductor_sample(const vec3& wo, float alpha, const Color& f0, vec2 u, LocalSample& out);

// wi above the surface (z > 0) is reflection, below it transmission.
Color dielectric_evaluate(const vec3& wo, const vec3& wi, float alpha, float eta);
float dielectric_pdf(const vec3& wo, const vec3& wi, float alpha, float eta);
// u_lobe picks reflection with probability F(ω_o·h) for the sampled h.
bool dielectric_sample(const vec3& wo, float alpha, float eta, float u_lobe, vec2 u,
                       TransportMode mode, LocalSample& out);

// Schlick's Fresnel approximation F0 + (1 − F0)(1 − cos θ)⁵.
Color fresnel_schlick(const Color& f0, float cos_theta);

}  // namespace gibench::microfacet
