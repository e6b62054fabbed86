// The GGX (Trowbridge-Reitz) microfacet distribution, isotropic, in a local frame whose +z is
// the (shading) normal (docs/algorithms.md, "Material model").
//
//  * D(h): the normal distribution, Walter et al. 2007 ("Microfacet Models for Refraction
//    through Rough Surfaces", eq. 33) with α the width parameter: D = 1 / (π α² cos⁴θ_h
//    (1 + tan²θ_h / α²)²).
//  * Λ(ω) and the Smith masking G1(ω) = 1 / (1 + Λ(ω)) (Heitz 2014, "Understanding the
//    Masking-Shadowing Function in Microfacet-Based BRDFs", §5.3 for GGX); the masking-
//    shadowing term is the height-correlated one, G2 = 1 / (1 + Λ(ω_o) + Λ(ω_i)) (Heitz 2014,
//    §6.2), which unlike the separable G1·G1 does not count twice the facets that are both
//    masked and shadowed.
//  * Visible normals D_ωo(h) = G1(ω_o) max(0, ω_o·h) D(h) / cos θ_o (Heitz 2014, §3.2) and
//    their sampling by Heitz 2018 ("Sampling the GGX Distribution of Visible Normals", JCGT
//    7(4), listing 1): stretch ω_o to the α = 1 configuration, sample the projected disk of
//    the hemisphere seen from there, unstretch.
//
// Every direction is unit length, in the local frame; ω_o is above the surface (z > 0).
#pragma once

#include "common/math.h"

namespace gibench::ggx {

// D(h) for a unit h with h.z > 0 (zero below the surface).
float distribution(const vec3& h, float alpha);
// Λ(ω): the Smith auxiliary function; it depends only on |cos θ|, so directions below the
// surface (transmission) use it unchanged.
float smith_lambda(const vec3& w, float alpha);
// G1(ω) = 1 / (1 + Λ(ω)).
float masking(const vec3& w, float alpha);
// Height-correlated G2(ω_o, ω_i) = 1 / (1 + Λ(ω_o) + Λ(ω_i)).
float masking_shadowing(const vec3& wo, const vec3& wi, float alpha);
// D_ωo(h): density of the normals visible from ω_o, per unit solid angle of h.
float visible_normal_pdf(const vec3& wo, const vec3& h, float alpha);
// A normal h distributed as D_ωo (Heitz 2018), from u ∈ [0, 1)²; h.z ≥ 0 and ω_o·h ≥ 0.
vec3 sample_visible_normal(const vec3& wo, float alpha, vec2 u);

}  // namespace gibench::ggx
