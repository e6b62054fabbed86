// Quadrature over the points of one area light: the lecture's "approximate light with lots of
// point lights"; see emitter_integration.h.
#include "algorithms/whitted/emitter_integration.h"

#include <cmath>

#include "common/light_sample_geometry.h"
#include "common/ray_spawn.h"
#include "common/sampling.h"

namespace gibench::whitted {

std::optional<LightSampling> light_sampling_from_name(std::string_view name) {
  if (name == "grid") return LightSampling::Grid;
  if (name == "random") return LightSampling::Random;
  if (name == "stratified") return LightSampling::Stratified;
  return std::nullopt;
}

std::string_view light_sampling_name(LightSampling sampling) {
  switch (sampling) {
    case LightSampling::Grid:
      return "grid";
    case LightSampling::Random:
      return "random";
    case LightSampling::Stratified:
      return "stratified";
  }
  return "";
}

std::optional<int64_t> exact_square_root(int64_t n) {
  if (n < 0) return std::nullopt;
  // The double square root is within one of the integer root for any n below 2^52; checking
  // the neighbours makes the answer exact.
  const auto guess = static_cast<int64_t>(std::llround(std::sqrt(static_cast<double>(n))));
  for (int64_t k = std::max<int64_t>(0, guess - 1); k <= guess + 1; ++k)
    if (k * k == n) return k;
  return std::nullopt;
}

UnitSquareRule::UnitSquareRule(LightSampling sampling, int count)
    : sampling_(sampling), count_(count), side_(1), inverse_side_(1.0f) {
  if (uses_square_grid(sampling)) {
    side_ = static_cast<int>(exact_square_root(count).value_or(1));
    inverse_side_ = 1.0f / static_cast<float>(side_);
  }
}

EmitterDomain::EmitterDomain(const Emitter& emitter, const vec3& from) : emitter_(emitter) {
  if (emitter.kind == Emitter::Kind::Triangle) {
    shape_ = Shape::Triangle;
    area_ = emitter.area;
    return;
  }
  const vec3 to_from = from - emitter.center;
  const float distance2 = glm::dot(to_from, to_from);
  const float radius2 = emitter.radius * emitter.radius;
  // On or inside the sphere (by the light sampler's tolerance) the visible cap degenerates,
  // and the whole sphere is integrated instead.
  if (!sphere_cone_applies(emitter.center, emitter.radius, from)) {
    shape_ = Shape::WholeSphere;
    area_ = emitter.area;
    return;
  }
  // The points of the sphere whose tangent plane has `from` in front: n·(from − c) ≥ r, i.e.
  // the cap cosθ ≥ r/d around the axis towards `from`. A cap of height h = 1 − r/d on the
  // unit sphere has area 2πh (Archimedes), so on the sphere of radius r it is 2πr²h.
  shape_ = Shape::SphereCap;
  const float distance = std::sqrt(distance2);
  cap_frame_ = Frame(to_from / distance);
  cap_cos_ = emitter.radius / distance;
  area_ = kTwoPi * radius2 * (1.0f - cap_cos_);
}

EmitterPoint EmitterDomain::point(vec2 u) const {
  EmitterPoint out;
  switch (shape_) {
    case Shape::Triangle: {
      const vec3 b = sampling::uniform_triangle_barycentrics(u);
      out.position = b.x * emitter_.p0 + b.y * emitter_.p1 + b.z * emitter_.p2;
      out.normal = emitter_.normal;
      out.error = barycentric_point_error(b, emitter_.p0, emitter_.p1, emitter_.p2);
      return out;
    }
    case Shape::SphereCap:
      // uniform_cone is uniform in (1 − cosθ, φ): uniform by area on the unit sphere's cap.
      out.normal = cap_frame_.to_world(sampling::uniform_cone(u, cap_cos_));
      break;
    case Shape::WholeSphere:
      out.normal = sampling::uniform_sphere(u);
      break;
  }
  out.position = emitter_.center + emitter_.radius * out.normal;
  out.error = sphere_point_error(out.position);
  return out;
}

}  // namespace gibench::whitted
