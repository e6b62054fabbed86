#include "algorithms/bdpt/connection.h"

#include "algorithms/bdpt/mis_weight.h"
#include "common/primary_samples.h"

namespace gibench::bdpt {

namespace {

// What every strategy ends with: its shadow ray, then its MIS weight. `sampled_light`: the
// s = 1 strategy's light vertex, which is on neither subpath.
bool finish(const SubpathSampler& paths, const PathVertex* light, int s, const PathVertex* camera,
            int t, const PathVertex* sampled_light, const ConnectionEdge* edge, const Color& value,
            const Ray* shadow, bool weighted, Contribution& out, WalkCounters& counters) {
  if (shadow) {
    ++counters.shadow_rays;
    if (paths.view().occluded(*shadow)) return false;
  }
  out.weight = weighted ? mis_weight(paths, light, s, camera, t, sampled_light, edge) : 1.0f;
  out.value = value * out.weight;
  return true;
}

// s = 1: next-event estimation from the camera subpath's last vertex. Its own function, so
// that the light vertex it builds (a PathVertex is a hundred-odd bytes to initialise) is
// built only for this strategy.
template <class Random>
bool connect_light_sample(const SubpathSampler& paths, const PathVertex* camera, int t,
                          Random& sampler, bool weighted, Contribution& out,
                          WalkCounters& counters) {
  const SceneView& view = paths.view();
  const PathVertex& z = camera[t - 1];
  if (z.delta) return false;
  const LightSampler& lights = paths.lights();
  const float u_select = sampler.next_1d();
  const vec2 u = sampler.next_2d();
  LightSample sample;
  if (!lights.sample(z.position(), u_select, u, sample)) return false;
  const size_t picked = lights.pick(u_select);  // the light `sample` chose
  const Color f = paths.scattering(z, sample.wi, z.to_before);
  // f' |cos θ_z| with the geometric cosine gives f_s |ω_i·n_s| (subpath_sampler.h).
  const Color value = z.beta * f * sample.radiance *
                      (std::fabs(glm::dot(sample.wi, z.hit.geometric_normal)) / sample.pdf);
  if (is_black(value)) return false;
  PathVertex vertex;
  vertex.kind = PathVertex::Kind::Light;
  vertex.hit.position = sample.point;
  vertex.hit.position_error = sample.point_error;
  vertex.hit.geometric_normal = sample.normal;
  vertex.hit.shading_normal = sample.normal;
  const LightSampler::Entry& entry = lights.light(picked);
  if (entry.kind == LightSampler::Kind::Emitter)
    vertex.hit.emitter = static_cast<int32_t>(entry.index);
  vertex.light = static_cast<int32_t>(picked);
  vertex.delta_light = sample.is_delta;
  vertex.pdf_forward = paths.light_origin_pdf(vertex);
  // Written in place (accel.h's spawn routines: a returned Ray copied in stalls).
  Ray shadow;
  if (sample.is_delta) {
    view.spawn_ray_to(z.hit, sample.point, shadow);
  } else {
    view.spawn_ray_to(z.hit, sample.point, sample.normal, sample.point_error, shadow);
  }
  ConnectionEdge edge;
  if (weighted) connection_edge(vertex, z, edge);
  return finish(paths, nullptr, 1, camera, t, &vertex, &edge, value, &shadow, weighted, out,
                counters);
}

}  // namespace

template <class Random>
bool connect(const SubpathSampler& paths, const PathVertex* light, int s, const PathVertex* camera,
             int t, Random& sampler, bool weighted, Contribution& out, WalkCounters& counters) {
  if (s == 1 && t > 1)
    return connect_light_sample(paths, camera, t, sampler, weighted, out, counters);
  const SceneView& view = paths.view();
  Color value(0.0f);
  Ray shadow;
  bool needs_shadow_ray = true;
  ConnectionEdge edge;  // s ≥ 1

  if (s == 0) {
    // The camera subpath reached a light by itself.
    const PathVertex& z = camera[t - 1];
    if (z.hit.emitter < 0) return false;
    value = z.beta * paths.emitted(z, z.to_before);
    needs_shadow_ray = false;
  } else if (t == 1) {
    // Light tracing: join the light subpath's last vertex to the pinhole.
    const PathVertex& y = light[s - 1];
    // A point light seen directly covers no area of the image: like every other algorithm
    // here (and pbrt-v4), the camera does not see it.
    if (y.delta || y.delta_light) return false;
    const Camera& cam = paths.camera();
    connection_edge(y, camera[0], edge);  // camera[0] lies at the pinhole
    const vec3& towards_camera = edge.unit;
    // W_e cos θ_camera, and the pixel the direction falls in (zero outside the image).
    edge.camera_pdf = cam.direction_pdf(-towards_camera, out.raster);
    if (!(edge.camera_pdf > 0.0f)) return false;
    const float importance = edge.camera_pdf;
    Color f;
    float cos_y = 1.0f;
    if (s == 1) {
      f = paths.emitted(y, towards_camera);
      if (y.on_surface()) cos_y = std::fabs(glm::dot(y.hit.geometric_normal, towards_camera));
    } else {
      f = paths.scattering(y, y.to_before, towards_camera);
      cos_y = std::fabs(glm::dot(y.hit.geometric_normal, towards_camera));
    }
    value = y.beta * f * (cos_y * importance / edge.distance2);
    if (is_black(value)) return false;
    view.spawn_ray_to(y.hit, cam.position(), shadow);
  } else {
    // Join a light subpath vertex and a camera subpath vertex.
    const PathVertex& y = light[s - 1];
    const PathVertex& z = camera[t - 1];
    if (y.delta || z.delta) return false;
    connection_edge(y, z, edge);
    if (!(edge.distance2 > 0.0f)) return false;
    const vec3& y_to_z = edge.unit;
    const float distance2 = edge.distance2;
    const Color f_y = paths.scattering(y, y.to_before, y_to_z);
    const Color f_z = paths.scattering(z, -y_to_z, z.to_before);
    const float geometry = std::fabs(glm::dot(y.hit.geometric_normal, y_to_z)) *
                           std::fabs(glm::dot(z.hit.geometric_normal, y_to_z)) / distance2;
    value = y.beta * f_y * f_z * z.beta * geometry;
    if (is_black(value)) return false;
    view.spawn_ray_to(y.hit, z.position(), z.hit.geometric_normal, z.hit.position_error, shadow);
  }

  return finish(paths, light, s, camera, t, nullptr, &edge, value,
                needs_shadow_ray ? &shadow : nullptr, weighted, out, counters);
}

template bool connect(const SubpathSampler&, const PathVertex*, int, const PathVertex*, int,
                      Sampler&, bool, Contribution&, WalkCounters&);
template bool connect(const SubpathSampler&, const PathVertex*, int, const PathVertex*, int,
                      PrimarySamples::Stream&, bool, Contribution&, WalkCounters&);

}  // namespace gibench::bdpt
