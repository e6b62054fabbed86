#include "algorithms/photon/photon_emission.h"

#include <algorithm>
#include <cmath>

#include "common/light_emission.h"

namespace gibench {

namespace {

float channel_mean(const Color& c) {
  return (c.r + c.g + c.b) / 3.0f;
}

}  // namespace

PhotonSource::PhotonSource(const SceneView& view, uint64_t photons_requested) : view_(view) {
  for (size_t i = 0; i < view.emitters().size(); ++i) {
    const Emitter& e = view.emitters()[i];
    const Color power = kPi * e.area * e.radiance * (e.two_sided ? 2.0f : 1.0f);
    if (channel_mean(power) > 0.0f) lights_.push_back({Kind::Emitter, i, power});
  }
  const Scene& scene = view.scene();
  for (size_t i = 0; i < scene.point_lights.size(); ++i) {
    const Color power = 4.0f * kPi * scene.point_lights[i].intensity;
    if (channel_mean(power) > 0.0f) lights_.push_back({Kind::Point, i, power});
  }
  const float radius = std::max(view.bounds_radius(), 1e-30f);
  for (size_t i = 0; i < scene.directional_lights.size(); ++i) {
    const Color power = kPi * radius * radius * scene.directional_lights[i].irradiance;
    if (channel_mean(power) > 0.0f) lights_.push_back({Kind::Directional, i, power});
  }
  double total = 0.0;
  for (const Light& l : lights_) total += channel_mean(l.power);
  first_photon_.assign(1, 0);
  for (const Light& l : lights_) {
    const double share = static_cast<double>(photons_requested) * channel_mean(l.power) / total;
    const uint64_t n = std::max<uint64_t>(1, static_cast<uint64_t>(std::llround(share)));
    first_photon_.push_back(first_photon_.back() + n);
  }
}

size_t PhotonSource::light_of_photon(uint64_t photon) const {
  // The last l with first_photon_[l] <= photon.
  const auto it = std::upper_bound(first_photon_.begin(), first_photon_.end(), photon);
  return static_cast<size_t>(it - first_photon_.begin()) - 1;
}

bool PhotonSource::emit(uint64_t photon, Sampler& sampler, EmittedPhoton& out) const {
  const size_t l = light_of_photon(photon);
  const Light& light = lights_[l];
  out.power = light.power / static_cast<float>(photons_of_light(l));
  const vec2 u_position = sampler.next_2d();
  const vec2 u_direction = sampler.next_2d();
  const Scene& scene = view_.scene();
  EmissionSample emission;
  switch (light.kind) {
    case Kind::Point:
      emission = point_light_emission(scene.point_lights[light.index], u_direction);
      break;
    case Kind::Directional:
      emission =
          directional_light_emission(view_, scene.directional_lights[light.index], u_position);
      break;
    case Kind::Emitter: {
      const Emitter& e = view_.emitters()[light.index];
      const float u_side = e.two_sided ? sampler.next_1d() : 0.0f;
      if (!sample_emitter_emission(e, u_position, u_direction, u_side, emission)) return false;
      break;
    }
  }
  out.ray = emission_ray(view_, emission);
  return is_finite(out.ray.origin);
}

}  // namespace gibench
