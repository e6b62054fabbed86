// Scenes with closed-form images that several algorithms' tests render (docs/testing.md,
// "Analytic scenes"): the closed-sphere furnace, a point light over a diffuse plane, and a
// glass or mirror sphere under a uniform background.
#pragma once

#include <glm/gtc/constants.hpp>

#include <cmath>

#include "common/camera.h"
#include "scene_builders.h"

namespace gibench::testing {

// Closed diffuse sphere of albedo ρ emitting Le = 1 on both sides, seen from its centre
// (docs/testing.md, "Closed-sphere furnace"): every pixel converges to L = Le / (1 − ρ), and
// paths of exactly k scatterings carry Le ρ^k. Every sample has the same distribution by
// symmetry.
inline Scene furnace(float albedo) {
  Scene scene;
  add_material(scene, MaterialKind::Diffuse, Color(albedo));
  Shape sphere = make_sphere(vec3(0.0f), 1.0f, 0);
  sphere.emission = Color(1.0f);
  sphere.two_sided_emission = true;
  scene.shapes.push_back(sphere);
  scene.camera = make_camera(vec3(0.0f), vec3(0.0f, 0.0f, 1.0f), 60.0f, 8, 8);
  return scene;
}

// Point light of intensity I over the diffuse plane y = 0 of albedo ρ, seen from above:
// L = (ρ/π) I cosθ / r².
struct PlaneSetup {
  Scene scene;
  vec3 light;
  Color intensity;
  float albedo;
};

inline PlaneSetup point_light_over_plane(float intensity_scale) {
  PlaneSetup s;
  s.albedo = 0.6f;
  s.light = vec3(0.3f, 1.2f, 0.4f);
  s.intensity = Color(2.0f, 3.0f, 4.0f);
  add_material(s.scene, MaterialKind::Diffuse, Color(s.albedo));
  const float e = 100.0f;
  s.scene.shapes.push_back(
      make_quad(vec3(-e, 0, -e), vec3(-e, 0, e), vec3(e, 0, e), vec3(e, 0, -e), 0));
  s.scene.point_lights.push_back({s.light, s.intensity * intensity_scale});
  s.scene.camera = make_camera(vec3(0.0f, 2.0f, -2.5f), vec3(0.0f, -2.0f, 2.5f), 50.0f, 24, 24);
  return s;
}

// The closed form at a point of the plane, in double precision.
inline dvec3 plane_radiance_at(const PlaneSetup& s, const glm::dvec3& p) {
  const glm::dvec3 to_light = glm::dvec3(s.light) - p;
  const double r2 = glm::dot(to_light, to_light);
  const double cos_theta = to_light.y / std::sqrt(r2);
  return (s.albedo / glm::pi<double>()) * glm::dvec3(s.intensity) * cos_theta / r2;
}

// ... where the ray meets the plane y = 0 in exact arithmetic (zero if it does not).
inline dvec3 plane_radiance(const PlaneSetup& s, const Ray& ray) {
  const double t = -static_cast<double>(ray.origin.y) / ray.direction.y;
  if (!(t > 0.0)) return dvec3(0.0);
  return plane_radiance_at(s, glm::dvec3(ray.origin) + t * glm::dvec3(ray.direction));
}

// The pixel's expected value: the closed form averaged over its footprint (the camera
// jitters uniformly inside the pixel), by a 16×16 midpoint rule.
inline dvec3 plane_pixel_expectation(const PlaneSetup& s, const Camera& camera, int x, int y) {
  dvec3 sum(0.0);
  constexpr int kSub = 16;
  for (int j = 0; j < kSub; ++j)
    for (int i = 0; i < kSub; ++i)
      sum += plane_radiance(s, camera.generate_ray(static_cast<float>(x) + (i + 0.5f) / kSub,
                                                   static_cast<float>(y) + (j + 0.5f) / kSub));
  return sum / double(kSub * kSub);
}

// A non-absorbing glass sphere under a uniform background of radiance 1 renders as exactly
// 1 in expectation everywhere: Fresnel, total internal reflection and the 1/η² radiance
// scaling must balance (docs/testing.md, "Smooth-dielectric furnace"). A mirror of albedo < 1 in
// its place must not.
inline Scene glass_furnace(MaterialKind kind, float albedo) {
  Scene scene;
  add_material(scene, kind, Color(albedo), 1.5f);
  scene.shapes.push_back(make_sphere(vec3(0.0f), 1.0f, 0));
  scene.background = Color(1.0f);
  scene.camera = make_camera(vec3(0.0f, 0.0f, -3.0f), vec3(0.0f, 0.0f, 1.0f), 45.0f, 16, 16);
  return scene;
}

}  // namespace gibench::testing
