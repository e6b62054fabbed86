#include "common/microfacet_bsdf.h"

#include "common/ggx.h"

namespace gibench::microfacet {

Color fresnel_schlick(const Color& f0, float cos_theta) {
  const float m = glm::clamp(1.0f - cos_theta, 0.0f, 1.0f);
  const float m2 = m * m;
  return f0 + (Color(1.0f) - f0) * (m2 * m2 * m);
}

namespace {

// The half vector of a reflection; false when it is not defined (ω_i = −ω_o).
bool reflection_half_vector(const vec3& wo, const vec3& wi, vec3& h) {
  const vec3 sum = wo + wi;
  const float length2 = glm::dot(sum, sum);
  if (!(length2 > 0.0f)) return false;
  h = sum / std::sqrt(length2);
  return true;
}

// Walter et al. 2007, eq. 16: h ∝ −(n_o ω_o + n_i ω_i), here with n_o = 1 and n_i = η, turned
// to the side of the macro normal. False when undefined or when ω_o and ω_i see the facet
// from the same side (no refraction through it joins them).
bool transmission_half_vector(const vec3& wo, const vec3& wi, float eta, vec3& h) {
  const vec3 sum = wo + eta * wi;
  const float length2 = glm::dot(sum, sum);
  if (!(length2 > 0.0f)) return false;
  h = sum / std::sqrt(length2);
  if (h.z < 0.0f) h = -h;
  return glm::dot(wo, h) > 0.0f && glm::dot(wi, h) < 0.0f;
}

// (ω_o·h + η ω_i·h)², the denominator of eq. 17 and eq. 21.
float transmission_denominator(const vec3& wo, const vec3& wi, const vec3& h, float eta) {
  const float d = glm::dot(wo, h) + eta * glm::dot(wi, h);
  return d * d;
}

}  // namespace

Color conductor_evaluate(const vec3& wo, const vec3& wi, float alpha, const Color& f0) {
  if (!(wo.z > 0.0f) || !(wi.z > 0.0f)) return Color(0.0f);
  vec3 h;
  if (!reflection_half_vector(wo, wi, h)) return Color(0.0f);
  const float d = ggx::distribution(h, alpha);
  const float g = ggx::masking_shadowing(wo, wi, alpha);
  return fresnel_schlick(f0, glm::dot(wo, h)) * (d * g / (4.0f * wo.z * wi.z));
}

float conductor_pdf(const vec3& wo, const vec3& wi, float alpha) {
  if (!(wo.z > 0.0f) || !(wi.z > 0.0f)) return 0.0f;
  vec3 h;
  if (!reflection_half_vector(wo, wi, h)) return 0.0f;
  // dω_h/dω_i = 1 / (4 ω_o·h) (Walter et al. 2007, eq. 14).
  return ggx::visible_normal_pdf(wo, h, alpha) / (4.0f * glm::dot(wo, h));
}

bool conductor_sample(const vec3& wo, float alpha, const Color& f0, vec2 u, LocalSample& out) {
  if (!(wo.z > 0.0f)) return false;
  const vec3 h = ggx::sample_visible_normal(wo, alpha, u);
  const float cos_oh = glm::dot(wo, h);
  if (!(cos_oh > 0.0f)) return false;
  out.wi = reflect(wo, h);
  if (!(out.wi.z > 0.0f)) return false;  // reflected below the macro surface: lost
  out.pdf = ggx::visible_normal_pdf(wo, h, alpha) / (4.0f * cos_oh);
  if (!(out.pdf > 0.0f)) return false;
  // F D G2 / (4 cosθ_o cosθ_i) · cosθ_i / (G1 (ω_o·h) D / cosθ_o / (4 ω_o·h)) = F G2 / G1.
  out.weight = fresnel_schlick(f0, cos_oh) *
               (ggx::masking_shadowing(wo, out.wi, alpha) / ggx::masking(wo, alpha));
  return true;
}

Color dielectric_evaluate(const vec3& wo, const vec3& wi, float alpha, float eta) {
  if (!(wo.z > 0.0f) || wi.z == 0.0f) return Color(0.0f);
  vec3 h;
  if (wi.z > 0.0f) {
    if (!reflection_half_vector(wo, wi, h)) return Color(0.0f);
    const float f = fresnel_dielectric(glm::dot(wo, h), eta);
    return Color(f * ggx::distribution(h, alpha) * ggx::masking_shadowing(wo, wi, alpha) /
                 (4.0f * wo.z * wi.z));
  }
  if (!transmission_half_vector(wo, wi, eta, h)) return Color(0.0f);
  const float cos_oh = glm::dot(wo, h);
  const float cos_ih = glm::dot(wi, h);
  const float f = fresnel_dielectric(cos_oh, eta);
  // Walter et al. 2007, eq. 21, with n_o = 1 on ω_o's side and n_i = η on ω_i's.
  const float value = std::fabs(cos_ih) * cos_oh * (1.0f - f) * ggx::distribution(h, alpha) *
                      ggx::masking_shadowing(wo, wi, alpha) /
                      (std::fabs(wi.z) * wo.z * transmission_denominator(wo, wi, h, eta));
  return Color(value);
}

float dielectric_pdf(const vec3& wo, const vec3& wi, float alpha, float eta) {
  if (!(wo.z > 0.0f) || wi.z == 0.0f) return 0.0f;
  vec3 h;
  if (wi.z > 0.0f) {
    if (!reflection_half_vector(wo, wi, h)) return 0.0f;
    const float cos_oh = glm::dot(wo, h);
    return ggx::visible_normal_pdf(wo, h, alpha) * fresnel_dielectric(cos_oh, eta) /
           (4.0f * cos_oh);
  }
  if (!transmission_half_vector(wo, wi, eta, h)) return 0.0f;
  const float cos_oh = glm::dot(wo, h);
  const float jacobian =
      eta * eta * std::fabs(glm::dot(wi, h)) / transmission_denominator(wo, wi, h, eta);
  return ggx::visible_normal_pdf(wo, h, alpha) * (1.0f - fresnel_dielectric(cos_oh, eta)) *
         jacobian;
}

bool dielectric_sample(const vec3& wo, float alpha, float eta, float u_lobe, vec2 u,
                       TransportMode mode, LocalSample& out) {
  if (!(wo.z > 0.0f)) return false;
  const vec3 h = ggx::sample_visible_normal(wo, alpha, u);
  const float cos_oh = glm::dot(wo, h);
  if (!(cos_oh > 0.0f)) return false;
  const float visible = ggx::visible_normal_pdf(wo, h, alpha);
  const float f = fresnel_dielectric(cos_oh, eta);
  if (u_lobe < f) {
    out.wi = reflect(wo, h);
    if (!(out.wi.z > 0.0f)) return false;
    out.pdf = visible * f / (4.0f * cos_oh);
    // As for the conductor, with the lobe's probability F cancelling its Fresnel factor.
    out.weight = Color(ggx::masking_shadowing(wo, out.wi, alpha) / ggx::masking(wo, alpha));
    return out.pdf > 0.0f;
  }
  vec3 wt;
  if (!refract(wo, h, eta, wt)) return false;  // unreachable: F would be 1
  if (!(wt.z < 0.0f)) return false;            // refracted back above the macro surface
  out.wi = wt;
  const float jacobian =
      eta * eta * std::fabs(glm::dot(wt, h)) / transmission_denominator(wo, wt, h, eta);
  out.pdf = visible * (1.0f - f) * jacobian;
  // Eq. 21 · |cosθ_i| / pdf = G2 / (G1 η²): radiance through the interface scales by 1/η²
  // as for the smooth dielectric (common/bsdf.h, TransportMode); importance does not.
  const float g_ratio = ggx::masking_shadowing(wo, wt, alpha) / ggx::masking(wo, alpha);
  out.weight = Color(mode == TransportMode::Radiance ? g_ratio / (eta * eta) : g_ratio);
  out.eta = mode == TransportMode::Radiance ? eta : 1.0f;
  return out.pdf > 0.0f;
}

}  // namespace gibench::microfacet
