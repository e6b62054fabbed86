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
    view.spawn_ray(hit, scattered.wi, ray);
  }
}

}  // namespace gibench
