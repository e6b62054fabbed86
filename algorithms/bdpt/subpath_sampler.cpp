#include "algorithms/bdpt/subpath_sampler.h"

#include <algorithm>

#include "algorithms/bdpt/mis_weight.h"
#include "common/light_emission.h"
#include "common/primary_samples.h"

namespace gibench::bdpt {

namespace {

bool below_limit(size_t count, int64_t max_vertices) {
  return max_vertices < 0 || static_cast<int64_t>(count) < max_vertices;
}

}  // namespace

std::vector<SettingSpec> subpath_settings() {
  return {
      max_bounces_setting("path", "Russian roulette alone ends subpaths"),
      SettingSpec::boolean("russian_roulette", true,
                           "end subpaths with survival probability q = min(1, max channel of "
                           "the scattering weight, radiance's 1/eta² at refractions left out), "
                           "surviving subpaths weighted 1/q (unbiased)"),
      SettingSpec::integer("rr_start_bounce", 3, 1, 1000000,
                           "first scattering at which Russian roulette may end a subpath"),
  };
}

template <class Random>
void SubpathSampler::camera_subpath(float x, float y, Random& sampler,
                                    std::vector<PathVertex>& path, int64_t max_vertices,
                                    WalkCounters& counters) const {
  path.clear();
  if (max_vertices == 0) return;
  PathVertex& eye = path.emplace_back();
  eye.kind = PathVertex::Kind::Camera;
  eye.hit.position = camera_.position();
  eye.beta = Color(1.0f);  // the pixel estimate is the radiance along the ray (camera.h)
  eye.pdf_forward = 1.0f;
  if (!below_limit(path.size(), max_vertices)) return;
  const Ray ray = camera_.generate_ray(x, y);
  walk(ray, Color(1.0f), camera_.direction_pdf(ray.direction), sampler, TransportMode::Radiance,
       path, max_vertices, counters);
  accumulate_mis_sums(path, SubpathKind::Camera);
}

template <class Random>
void SubpathSampler::light_subpath(Random& sampler, std::vector<PathVertex>& path,
                                   int64_t max_vertices, WalkCounters& counters) const {
  path.clear();
  if (lights_.empty() || max_vertices == 0) return;
  const size_t light = lights_.pick(sampler.next_1d());
  const LightSampler::Entry& entry = lights_.light(light);
  const vec2 u_position = sampler.next_2d();
  const vec2 u_direction = sampler.next_2d();
  EmissionSample emission;
  int32_t emitter = -1;
  switch (entry.kind) {
    case LightSampler::Kind::Emitter: {
      const Emitter& e = view_.emitters()[entry.index];
      const float u_side = e.two_sided ? sampler.next_1d() : 0.0f;
      if (!sample_emitter_emission(e, u_position, u_direction, u_side, emission)) return;
      emitter = static_cast<int32_t>(entry.index);
      break;
    }
    case LightSampler::Kind::Point:
      emission = point_light_emission(view_.scene().point_lights[entry.index], u_direction);
      break;
    case LightSampler::Kind::Directional:
      return;  // not modelled: the algorithm refuses scenes with directional lights
  }
  PathVertex& origin = path.emplace_back();
  origin.kind = PathVertex::Kind::Light;
  origin.hit = emission_surface(emission);
  origin.hit.emitter = emitter;
  origin.light = static_cast<int32_t>(light);
  origin.delta_light = emission.delta_position;
  origin.pdf_forward = lights_.selection_probability(light) * emission.pdf_position;
  origin.beta = Color(1.0f / origin.pdf_forward);
  if (!below_limit(path.size(), max_vertices)) {
    accumulate_mis_sums(path, SubpathKind::Light);
    return;
  }
  // Power of the emitted ray: L_e |cos θ| / (p_A p_ω) (light_emission.h).
  const float cos_theta =
      origin.on_surface() ? std::fabs(glm::dot(emission.normal, emission.direction)) : 1.0f;
  const Color beta =
      emission.radiance * (cos_theta / (origin.pdf_forward * emission.pdf_direction));
  walk(emission_ray(view_, emission), beta, emission.pdf_direction, sampler,
       TransportMode::Importance, path, max_vertices, counters);
  accumulate_mis_sums(path, SubpathKind::Light);
}

template <class Random>
void SubpathSampler::walk(Ray ray, Color beta, float pdf_direction, Random& sampler,
                          TransportMode mode, std::vector<PathVertex>& path, int64_t max_vertices,
                          WalkCounters& counters) const {
  const bool from_camera = mode == TransportMode::Radiance;
  for (;;) {
    const bool first_ray = path.size() == 1;
    if (first_ray) {
      ++(from_camera ? counters.camera_rays : counters.light_rays);
    } else {
      ++counters.extension_rays;
    }
    // The vertex is built in place, not copied in: it is dropped again if the ray escapes.
    PathVertex& vertex = path.emplace_back();
    const PathVertex& from = path[path.size() - 2];
    if (!view_.intersect(ray, vertex.hit, first_ray && from_camera)) {
      path.pop_back();
      return;
    }
    const SurfaceHit& hit = vertex.hit;
    vertex.kind = PathVertex::Kind::Surface;
    vertex.beta = beta;
    vertex.pdf_forward = solid_angle_to_area(pdf_direction, from.position(), vertex);
    link_to_before(vertex, from);
    if (!below_limit(path.size(), max_vertices)) return;

    const vec3 wo = -ray.direction;  // back to the vertex before
    const float u_lobe = sampler.next_1d();
    const vec2 u_direction = sampler.next_2d();
    BsdfSample scattered;
    if (!bsdf_sample(hit, wo, u_lobe, u_direction, scattered, mode)) return;
    PathVertex& here = path.back();
    PathVertex& before = path[path.size() - 2];
    float pdf_reverse = 0.0f;
    if (scattered.specular) {
      // Dirac densities: no strategy connects here, and the ratios pass through (mis_weight.h).
      here.delta = true;
      pdf_direction = 0.0f;
    } else {
      pdf_direction = scattered.pdf;
      pdf_reverse = bsdf_pdf(hit, scattered.wi, wo);
    }
    before.pdf_reverse = solid_angle_to_area_before(pdf_reverse, here);
    beta *= scattered.weight;
    // Scatterings so far, this one included: path.size() − 1 (the first vertex is the
    // camera or the light).
    // Survival follows this vertex's weight without radiance's 1/eta² at a refraction
    // (BsdfSample::eta), which says nothing about what the subpath carries.
    if (russian_roulette_ && static_cast<int64_t>(path.size()) - 1 >= rr_start_bounce_) {
      const float q =
          std::min(1.0f, max_component(scattered.weight) * scattered.eta * scattered.eta);
      if (!(sampler.next_1d() < q)) return;
      beta /= q;
    }
    if (is_black(beta)) return;
    // Written in place (accel.h's spawn routines: a returned Ray copied in stalls).
    view_.spawn_ray(hit, scattered.wi, ray);
  }
}

float SubpathSampler::emission_pdf(const PathVertex& v, const PathVertex& next) const {
  const vec3 d = next.position() - v.position();
  const float length = glm::length(d);
  if (!(length > 0.0f)) return 0.0f;
  return solid_angle_to_area(emission_direction_pdf(v, d / length), v.position(), next);
}

float SubpathSampler::emission_direction_pdf(const PathVertex& v, const vec3& direction) const {
  if (v.delta_light) return point_light_direction_pdf();
  if (v.hit.emitter < 0) return 0.0f;
  const Emitter& e = view_.emitters()[static_cast<size_t>(v.hit.emitter)];
  return emitter_direction_pdf(e, v.hit.geometric_normal, direction);
}

float SubpathSampler::pdf(const PathVertex& at, const PathVertex* before,
                          const PathVertex& next) const {
  switch (at.kind) {
    case PathVertex::Kind::Camera:
      return solid_angle_to_area(
          camera_.direction_pdf(glm::normalize(next.position() - at.position())), at.position(),
          next);
    case PathVertex::Kind::Light:
      return emission_pdf(at, next);
    case PathVertex::Kind::Surface:
      break;
  }
  if (!before) return 0.0f;
  const vec3 wo = glm::normalize(before->position() - at.position());
  const vec3 wi = glm::normalize(next.position() - at.position());
  return solid_angle_to_area(bsdf_pdf(at.hit, wo, wi), at.position(), next);
}

float SubpathSampler::light_origin_pdf(const PathVertex& v) const {
  const int32_t light =
      v.kind == PathVertex::Kind::Light ? v.light : lights_.light_of_emitter(v.hit.emitter);
  if (light < 0) return 0.0f;
  const float select = lights_.selection_probability(static_cast<size_t>(light));
  const LightSampler::Entry& entry = lights_.light(static_cast<size_t>(light));
  if (entry.kind != LightSampler::Kind::Emitter) return select;
  return select * emitter_position_pdf(view_.emitters()[entry.index]);
}

Color SubpathSampler::emitted(const PathVertex& v, const vec3& towards) const {
  if (v.delta_light) return view_.scene().point_lights[lights_.light(v.light).index].intensity;
  if (v.hit.emitter < 0) return Color(0.0f);
  return v.hit.emitted_radiance(towards, view_.emitters());
}

Color SubpathSampler::scattering(const PathVertex& v, const vec3& from, const vec3& to) const {
  const float cos_geometric = std::fabs(glm::dot(from, v.hit.geometric_normal));
  if (!(cos_geometric > 0.0f)) return Color(0.0f);
  return bsdf_evaluate(v.hit, to, from) *
         (std::fabs(glm::dot(from, v.hit.shading_normal)) / cos_geometric);
}

// The two random sources the algorithms use (the header's comment).
template void SubpathSampler::camera_subpath(float, float, Sampler&, std::vector<PathVertex>&,
                                             int64_t, WalkCounters&) const;
template void SubpathSampler::camera_subpath(float, float, PrimarySamples::Stream&,
                                             std::vector<PathVertex>&, int64_t,
                                             WalkCounters&) const;
template void SubpathSampler::light_subpath(Sampler&, std::vector<PathVertex>&, int64_t,
                                            WalkCounters&) const;
template void SubpathSampler::light_subpath(PrimarySamples::Stream&, std::vector<PathVertex>&,
                                            int64_t, WalkCounters&) const;

}  // namespace gibench::bdpt
