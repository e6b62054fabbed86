#include "algorithms/photon/visible_point.h"

#include "common/bsdf.h"

namespace gibench {

VisiblePoint trace_to_diffuse(const SceneView& view, Ray ray, Sampler& sampler, int64_t max_bounces,
                              bool coherent, CameraRayCounters& counters) {
  VisiblePoint out;
  Color throughput(1.0f);
  for (int64_t bounces = 0;; ++bounces) {
    SurfaceHit hit;
    if (bounces == 0 && coherent) {
      ++counters.camera_rays;
    } else {
      ++counters.specular_rays;
    }
    if (!view.intersect(ray, hit, bounces == 0 && coherent)) return out;
    const vec3 wo = -ray.direction;
    if (hit.emitter >= 0) out.emitted += throughput * hit.emitted_radiance(wo, view.emitters());
    if (max_bounces >= 0 && bounces >= max_bounces) return out;
    if (!is_specular(*hit.material)) {
      out.found = true;
      out.hit = hit;
      out.wo = wo;
      out.throughput = throughput;
      out.bounces = bounces;
      return out;
    }
    const float u_lobe = sampler.next_1d();
    const vec2 u_direction = sampler.next_2d();
    BsdfSample scattered;
    if (!bsdf_sample(hit, wo, u_lobe, u_direction, scattered)) return out;
    throughput *= scattered.weight;  // radiance transport: includes the 1/η² of refraction
    if (is_black(throughput)) return out;
    ray = view.spawn_ray(hit, scattered.wi);
  }
}

Color direct_lighting(const SceneView& view, const LightSampler& lights, const SurfaceHit& hit,
                      const vec3& wo, Sampler& sampler, CameraRayCounters& counters) {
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
  ++counters.shadow_rays;
  if (view.occluded(shadow)) return Color(0.0f);
  const float cos_theta = std::fabs(glm::dot(light.wi, hit.shading_normal));
  return f * light.radiance * (cos_theta / light.pdf);
}

}  // namespace gibench
