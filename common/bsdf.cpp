#include "common/bsdf.h"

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

// The geometric normal flipped to wo's side, and the shading normal flipped with it.
struct SidedNormals {
  vec3 geometric, shading;
};
SidedNormals normals_towards(const SurfaceHit& hit, const vec3& wo) {
  const bool front = glm::dot(wo, hit.geometric_normal) >= 0.0f;
  return front ? SidedNormals{hit.geometric_normal, hit.shading_normal}
               : SidedNormals{-hit.geometric_normal, -hit.shading_normal};
}

}  // namespace

Color bsdf_evaluate(const SurfaceHit& hit, const vec3& wo, const vec3& wi) {
  if (hit.material->kind != MaterialKind::Diffuse) return Color(0.0f);
  const SidedNormals n = normals_towards(hit, wo);
  // Reflection only: wi must be on wo's side of the actual surface.
  if (glm::dot(wi, n.geometric) <= 0.0f || glm::dot(wi, n.shading) <= 0.0f) return Color(0.0f);
  return hit.material->albedo * kInvPi;
}

float bsdf_pdf(const SurfaceHit& hit, const vec3& wo, const vec3& wi) {
  if (hit.material->kind != MaterialKind::Diffuse) return 0.0f;
  const SidedNormals n = normals_towards(hit, wo);
  const float cos_shading = glm::dot(wi, n.shading);
  // Zero, not negative, where wi is above the surface but below the shading hemisphere.
  if (glm::dot(wi, n.geometric) <= 0.0f || cos_shading <= 0.0f) return 0.0f;
  return sampling::cosine_hemisphere_pdf(cos_shading);
}

namespace {

bool sample_lobe(const SurfaceHit& hit, const vec3& wo, float u_lobe, vec2 u, BsdfSample& out,
                 TransportMode mode) {
  const Material& material = *hit.material;
  const SidedNormals n = normals_towards(hit, wo);
  switch (material.kind) {
    case MaterialKind::Diffuse: {
      const vec3 local = sampling::cosine_hemisphere(u);
      out.wi = Frame(n.shading).to_world(local);
      if (glm::dot(out.wi, n.geometric) <= 0.0f) return false;
      out.pdf = sampling::cosine_hemisphere_pdf(local.z);
      if (out.pdf <= 0.0f) return false;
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
