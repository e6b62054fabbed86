#include "common/bsdf.h"

#include "common/lambertian.h"
#include "common/microfacet_bsdf.h"
#include "common/sampling.h"

namespace gibench {

float fresnel_dielectric(float cos_theta_i, float eta) {
  cos_theta_i = glm::clamp(cos_theta_i, -1.0f, 1.0f);
  if (cos_theta_i < 0.0f) {  // arriving from the other side: swap the media
    eta = 1.0f / eta;
    cos_theta_i = -cos_theta_i;
  }
  const float sin2_theta_t = (1.0f - cos_theta_i * cos_theta_i) / (eta * eta);
  if (sin2_theta_t >= 1.0f) return 1.0f;  // total internal reflection
  const float cos_theta_t = safe_sqrt(1.0f - sin2_theta_t);
  // Fresnel equations for parallel and perpendicular polarisation, averaged.
  const float r_parallel = (eta * cos_theta_i - cos_theta_t) / (eta * cos_theta_i + cos_theta_t);
  const float r_perpendicular =
      (cos_theta_i - eta * cos_theta_t) / (cos_theta_i + eta * cos_theta_t);
  return 0.5f * (r_parallel * r_parallel + r_perpendicular * r_perpendicular);
}

bool refract(const vec3& wo, const vec3& n, float eta, vec3& wt) {
  const float cos_theta_i = glm::dot(n, wo);
  const float sin2_theta_t = std::fmax(0.0f, 1.0f - cos_theta_i * cos_theta_i) / (eta * eta);
  if (sin2_theta_t >= 1.0f) return false;
  const float cos_theta_t = safe_sqrt(1.0f - sin2_theta_t);
  wt = -wo / eta + (cos_theta_i / eta - cos_theta_t) * n;
  wt = glm::normalize(wt);
  return true;
}

float adjoint_shading_factor(const SurfaceHit& hit, const vec3& wo, const vec3& wi) {
  const float numerator =
      std::fabs(glm::dot(wo, hit.shading_normal)) * std::fabs(glm::dot(wi, hit.geometric_normal));
  const float denominator =
      std::fabs(glm::dot(wo, hit.geometric_normal)) * std::fabs(glm::dot(wi, hit.shading_normal));
  return denominator > 0.0f ? numerator / denominator : 0.0f;
}

namespace {

// Both normals flipped to wo's side (lambertian.h).
SidedNormals<vec3> normals_towards(const SurfaceHit& hit, const vec3& wo) {
  return gibench::normals_towards(wo, hit.geometric_normal, hit.shading_normal);
}

// A glossy material seen from wo, in the local frame of the shading normal on wo's side
// (common/microfacet_bsdf.h). The geometric normal decides reflection against transmission,
// so a direction on the wrong geometric side of its lobe carries nothing.
struct GlossyFrame {
  Frame frame;
  SidedNormals<vec3> n;
  vec3 wo_local;
  float eta = 1.0f;  // rough dielectric: n_far / n_near for wo's side
};
GlossyFrame glossy_frame(const SurfaceHit& hit, const vec3& wo) {
  const SidedNormals<vec3> n = normals_towards(hit, wo);
  const Frame frame(n.shading);
  GlossyFrame g{frame, n, frame.to_local(wo)};
  if (hit.material->kind == MaterialKind::RoughDielectric) {
    const bool entering = glm::dot(wo, hit.geometric_normal) > 0.0f;
    g.eta = entering ? hit.material->ior : 1.0f / hit.material->ior;
  }
  return g;
}
// wi on the geometric side its local hemisphere says: above both normals for reflection,
// below both for transmission.
bool consistent_sides(const GlossyFrame& g, const vec3& wi, const vec3& wi_local) {
  const float geometric = glm::dot(wi, g.n.geometric);
  return wi_local.z > 0.0f ? geometric > 0.0f : (wi_local.z < 0.0f && geometric < 0.0f);
}

}  // namespace

Color bsdf_evaluate(const SurfaceHit& hit, const vec3& wo, const vec3& wi) {
  const Material& material = *hit.material;
  if (is_glossy(material)) {
    const GlossyFrame g = glossy_frame(hit, wo);
    const vec3 wi_local = g.frame.to_local(wi);
    if (!consistent_sides(g, wi, wi_local)) return Color(0.0f);
    if (material.kind == MaterialKind::RoughConductor)
      return microfacet::conductor_evaluate(g.wo_local, wi_local, material.roughness,
                                            material.albedo);
    return microfacet::dielectric_evaluate(g.wo_local, wi_local, material.roughness, g.eta);
  }
  if (material.kind != MaterialKind::Diffuse) return Color(0.0f);
  const SidedNormals<vec3> n = normals_towards(hit, wo);
  // Reflection only: wi must be on wo's side of the actual surface.
  if (!lambertian_reflects(n, wi)) return Color(0.0f);
  return hit.material->albedo * kInvPi;
}

float bsdf_pdf(const SurfaceHit& hit, const vec3& wo, const vec3& wi) {
  const Material& material = *hit.material;
  if (is_glossy(material)) {
    const GlossyFrame g = glossy_frame(hit, wo);
    const vec3 wi_local = g.frame.to_local(wi);
    if (!consistent_sides(g, wi, wi_local)) return 0.0f;
    if (material.kind == MaterialKind::RoughConductor)
      return microfacet::conductor_pdf(g.wo_local, wi_local, material.roughness);
    return microfacet::dielectric_pdf(g.wo_local, wi_local, material.roughness, g.eta);
  }
  if (material.kind != MaterialKind::Diffuse) return 0.0f;
  const SidedNormals<vec3> n = normals_towards(hit, wo);
  // Zero, not negative, where wi is above the surface but below the shading hemisphere.
  if (!lambertian_reflects(n, wi)) return 0.0f;
  return sampling::cosine_hemisphere_pdf(glm::dot(wi, n.shading));
}

namespace {

bool sample_glossy(const SurfaceHit& hit, const vec3& wo, float u_lobe, vec2 u, BsdfSample& out,
                   TransportMode mode) {
  const Material& material = *hit.material;
  const GlossyFrame g = glossy_frame(hit, wo);
  microfacet::LocalSample local;
  const bool sampled =
      material.kind == MaterialKind::RoughConductor
          ? microfacet::conductor_sample(g.wo_local, material.roughness, material.albedo, u, local)
          : microfacet::dielectric_sample(g.wo_local, material.roughness, g.eta, u_lobe, u, mode,
                                          local);
  if (!sampled) return false;
  out.wi = g.frame.to_world(local.wi);
  if (!consistent_sides(g, out.wi, local.wi)) return false;
  out.weight = local.weight;
  out.pdf = local.pdf;
  out.eta = local.eta;
  out.specular = false;
  return !is_black(out.weight);
}

bool sample_lobe(const SurfaceHit& hit, const vec3& wo, float u_lobe, vec2 u, BsdfSample& out,
                 TransportMode mode) {
  const Material& material = *hit.material;
  const SidedNormals<vec3> n = normals_towards(hit, wo);
  switch (material.kind) {
    case MaterialKind::Diffuse: {
      const DirectionSample<float> sample = lambertian_sample(u.x, u.y, n);
      if (!sample.valid) return false;
      out.wi = sample.wi;
      out.pdf = sample.pdf;
      // f·cosθ/pdf = (ρ/π)·cosθ / (cosθ/π) = ρ
      out.weight = material.albedo;
      out.specular = false;
      return !is_black(out.weight);
    }
    case MaterialKind::Mirror: {
      out.wi = reflect(wo, n.shading);
      if (glm::dot(out.wi, n.geometric) <= 0.0f) return false;
      out.weight = material.albedo;
      out.pdf = 1.0f;
      out.specular = true;
      return !is_black(out.weight);
    }
    case MaterialKind::RoughConductor:
    case MaterialKind::RoughDielectric:
      return sample_glossy(hit, wo, u_lobe, u, out, mode);
    case MaterialKind::Dielectric: {
      // The geometric normal says which side is inside: entering when wo is on its front.
      const bool entering = glm::dot(wo, hit.geometric_normal) > 0.0f;
      const float eta = entering ? material.ior : 1.0f / material.ior;  // n_t / n_i
      const float cos_theta_o = glm::dot(wo, n.shading);
      const float reflectance = fresnel_dielectric(std::fabs(cos_theta_o), eta);
      out.specular = true;
      // Choose the lobe with probability equal to its Fresnel weight, so each lobe's weight
      // is exactly 1 (up to the radiance scaling below).
      if (u_lobe < reflectance) {
        out.wi = reflect(wo, n.shading);
        out.pdf = reflectance;
        out.weight = Color(1.0f);
        return glm::dot(out.wi, n.geometric) > 0.0f;
      }
      vec3 wt;
      if (!refract(wo, n.shading, eta, wt)) return false;  // unreachable: F would be 1
      if (glm::dot(wt, n.geometric) >= 0.0f) return false;
      out.wi = wt;
      out.pdf = 1.0f - reflectance;
      // Radiance is not symmetric under refraction: it scales by (n_i/n_t)² when following
      // light into the denser medium (Veach 1997, §5.2; pbrt-v4 §9.5.2). Camera paths trace
      // that flow backwards, so the factor applied here is 1/eta². Importance is not scaled.
      out.weight = Color(mode == TransportMode::Radiance ? 1.0f / (eta * eta) : 1.0f);
      out.eta = mode == TransportMode::Radiance ? eta : 1.0f;
      return true;
    }
  }
  return false;
}

}  // namespace

bool bsdf_sample(const SurfaceHit& hit, const vec3& wo, float u_lobe, vec2 u, BsdfSample& out,
                 TransportMode mode) {
  if (!sample_lobe(hit, wo, u_lobe, u, out, mode)) return false;
  if (mode == TransportMode::Importance) out.weight *= adjoint_shading_factor(hit, wo, out.wi);
  return true;
}

}  // namespace gibench
