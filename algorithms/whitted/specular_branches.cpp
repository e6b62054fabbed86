// ReflectRay and RefractRay of the lecture's ray-tracing algorithm with Whitted's (1980)
// weights; see specular_branches.h.
#include "algorithms/whitted/specular_branches.h"

#include "common/bsdf.h"

namespace gibench::whitted {

SpecularBranches specular_branches(const SurfaceHit& hit, const vec3& towards_viewer) {
  SpecularBranches out;
  const Material& material = *hit.material;
  // Diffuse surfaces branch into no specular rays; neither do glossy ones, which Whitted ray
  // tracing does not model (it refuses scenes with glossy_material, docs/algorithms.md).
  if (!is_specular(material)) return out;

  // Both normals flipped to the viewer's side: reflection stays on it, refraction crosses.
  const bool viewer_in_front = glm::dot(towards_viewer, hit.geometric_normal) >= 0.0f;
  const vec3 geometric = viewer_in_front ? hit.geometric_normal : -hit.geometric_normal;
  const vec3 shading = viewer_in_front ? hit.shading_normal : -hit.shading_normal;

  SpecularBranch reflected;
  reflected.direction = reflect(towards_viewer, shading);  // r = d − 2(d·n)n with d = −wo
  reflected.leaves_correct_side = glm::dot(reflected.direction, geometric) > 0.0f;

  if (material.kind == MaterialKind::Mirror) {
    reflected.weight = material.albedo;
    out.reflected = reflected;
    return out;
  }

  // Dielectric. The geometric normal's side says which medium the ray is in: it enters the
  // object when it arrives on the front, so η = n_t/n_i is ior entering and 1/ior leaving.
  const bool entering = glm::dot(towards_viewer, hit.geometric_normal) > 0.0f;
  const float eta = entering ? material.ior : 1.0f / material.ior;
  const float cos_theta_i = std::fabs(glm::dot(towards_viewer, shading));
  float fresnel = fresnel_dielectric(cos_theta_i, eta);
  vec3 transmitted(0.0f);
  // refract and fresnel_dielectric test sin²θ_t ≥ 1 identically; the second condition only
  // guards against them ever disagreeing, which would lose the transmitted energy.
  if (fresnel >= 1.0f || !refract(towards_viewer, shading, eta, transmitted)) fresnel = 1.0f;
  out.fresnel = fresnel;
  out.total_internal_reflection = fresnel >= 1.0f;

  reflected.weight = Color(fresnel);
  out.reflected = reflected;
  if (!out.total_internal_reflection) {
    SpecularBranch refracted;
    refracted.direction = transmitted;
    refracted.weight = Color((1.0f - fresnel) / (eta * eta));
    refracted.leaves_correct_side = glm::dot(transmitted, geometric) < 0.0f;
    out.refracted = refracted;
  }
  return out;
}

}  // namespace gibench::whitted
