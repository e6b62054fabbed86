#include "common/direct_light.h"

#include <cmath>

#include "common/bsdf.h"

namespace gibench {

Color sample_direct_light(const SceneView& view, const LightSampler& lights, const SurfaceHit& hit,
                          const vec3& wo, Sampler& sampler, uint64_t& shadow_rays) {
  if (lights.empty()) return Color(0.0f);
  const float u_select = sampler.next_1d();
  const vec2 u_light = sampler.next_2d();
  LightSample light;
  if (!lights.sample(hit.position, u_select, u_light, light)) return Color(0.0f);
  const Color f = bsdf_evaluate(hit, wo, light.wi);
  if (is_black(f)) return Color(0.0f);
  const Ray shadow = light.at_infinity ? view.spawn_ray(hit, light.wi)
                     : light.is_delta
                         ? view.spawn_ray_to(hit, light.point)
                         : view.spawn_ray_to(hit, light.point, light.normal, light.point_error);
  ++shadow_rays;
  if (view.occluded(shadow)) return Color(0.0f);
  const float cos_theta = std::fabs(glm::dot(light.wi, hit.shading_normal));
  return f * light.radiance * (cos_theta / light.pdf);
}

}  // namespace gibench
