// Floating-point robustness of ray spawning (docs/testing.md, "Numerical robustness"): pbrt-v4's
// re-intersection sweep for triangles and spheres over 16 orders of magnitude, and the light
// sampler at the edges of its input domain.
#include <gtest/gtest.h>

#include <cmath>

#include "common/lights.h"
#include "common/rng.h"
#include "common/sampling.h"
#include "common/tile_renderer.h"
#include "scene_builders.h"

namespace gibench {
namespace {

using testing::add_material;
using testing::make_sphere;
using testing::make_triangle;

constexpr int kShapes = 1000;
constexpr int kRaysPerHit = 1000;

// 10^U(−8, 8): a magnitude drawn log-uniformly over 16 decades.
float random_magnitude(Sampler& sampler) {
  return std::pow(10.0f, -8.0f + 16.0f * sampler.next_1d());
}

vec3 random_in_box(Sampler& sampler, float scale) {
  return scale * (2.0f * vec3(sampler.next_1d(), sampler.next_1d(), sampler.next_1d()) - 1.0f);
}

struct SweepResult {
  uint64_t shapes = 0, rays = 0, self_hits = 0;
};

// How secondary rays leave a hit: the scene view's robust spawn, or (for the mutation check)
// the unmodified hit point.
enum class Spawn { Robust, AtHitPoint };

Ray spawn_towards(const SceneView& view, const SurfaceHit& hit, const vec3& direction,
                  Spawn spawn) {
  if (spawn == Spawn::Robust) return view.spawn_ray(hit, direction);
  Ray ray;
  ray.origin = hit.position;
  ray.direction = direction;
  return ray;
}

Ray spawn_to(const SceneView& view, const SurfaceHit& hit, const vec3& target, Spawn spawn) {
  if (spawn == Spawn::Robust) return view.spawn_ray_to(hit, target);
  Ray ray;
  ray.origin = hit.position;
  ray.direction = glm::normalize(target - hit.position);
  ray.t_max = glm::length(target - hit.position);
  return ray;
}

SweepResult triangle_sweep(Spawn spawn) {
  // Renders run with flush-to-zero; so does this test.
  FlushDenormalsGuard guard;
  SweepResult result;
  for (int i = 0; i < kShapes; ++i) {
    Sampler sampler(2024, static_cast<uint64_t>(i), 0);
    const float scale = random_magnitude(sampler);
    const vec3 p0 = random_in_box(sampler, scale), p1 = random_in_box(sampler, scale),
               p2 = random_in_box(sampler, scale);
    const vec3 cross = glm::cross(p1 - p0, p2 - p0);
    // The loader drops triangles whose float area is zero; skip them here too.
    if (!is_finite(cross) || max_component(glm::abs(cross)) < 1e-30f) continue;
    Scene scene;
    add_material(scene, MaterialKind::Diffuse, Color(0.5f));
    scene.shapes.push_back(make_triangle(p0, p1, p2, 0));
    const SceneView view(scene);

    // Aim at a random point of the triangle from a random point of a box 10× larger.
    const vec3 b = sampling::uniform_triangle_barycentrics(sampler.next_2d());
    const vec3 target = b.x * p0 + b.y * p1 + b.z * p2;
    const vec3 origin = random_in_box(sampler, 10.0f * scale);
    Ray ray;
    ray.origin = origin;
    ray.direction = glm::normalize(target - origin);
    SurfaceHit hit;
    if (!view.intersect(ray, hit)) continue;  // grazing misses are allowed, self-hits are not
    ++result.shapes;
    for (int r = 0; r < kRaysPerHit; ++r) {
      const vec3 direction = sampling::uniform_sphere(sampler.next_2d());
      SurfaceHit again;
      result.self_hits += view.intersect(spawn_towards(view, hit, direction, spawn), again);
      const vec3 point = random_in_box(sampler, 10.0f * scale);
      result.self_hits += view.occluded(spawn_to(view, hit, point, spawn));
      result.rays += 2;
    }
  }
  return result;
}

TEST(ReintersectionSweep, TrianglesNeverHitThemselves) {
  const SweepResult result = triangle_sweep(Spawn::Robust);
  EXPECT_GT(result.shapes, 900u);
  EXPECT_EQ(result.self_hits, 0u) << "of " << result.rays << " rays from " << result.shapes
                                  << " triangles";
}

TEST(ReintersectionSweep, MutationRaysFromTheBareHitPointDoHitThemselves) {
  // The sweep can fail: without the offset, rays re-hit their own triangle.
  const SweepResult result = triangle_sweep(Spawn::AtHitPoint);
  EXPECT_GT(result.self_hits, result.rays / 100) << "of " << result.rays << " rays";
}

TEST(ReintersectionSweep, SpheresNeverHitThemselves) {
  FlushDenormalsGuard guard;
  SweepResult result;
  uint64_t short_inner_hits = 0;
  for (int i = 0; i < kShapes; ++i) {
    Sampler sampler(4048, static_cast<uint64_t>(i), 0);
    const float scale = random_magnitude(sampler);
    const vec3 center = random_in_box(sampler, scale);
    const float radius = scale * (0.05f + sampler.next_1d());
    Scene scene;
    add_material(scene, MaterialKind::Diffuse, Color(0.5f));
    scene.shapes.push_back(make_sphere(center, radius, 0));
    const SceneView view(scene);

    const vec3 on_sphere = center + radius * sampling::uniform_sphere(sampler.next_2d());
    const vec3 origin = on_sphere + 3.0f * radius * sampling::uniform_sphere(sampler.next_2d());
    Ray ray;
    ray.origin = origin;
    ray.direction = glm::normalize(on_sphere - origin);
    SurfaceHit hit;
    if (!view.intersect(ray, hit)) continue;
    ++result.shapes;
    const vec3 outward = glm::normalize(hit.position - center);
    for (int r = 0; r < kRaysPerHit; ++r) {
      vec3 direction = sampling::uniform_sphere(sampler.next_2d());
      SurfaceHit again;
      if (glm::dot(direction, outward) > 0.0f) {
        // Leaving a convex surface: nothing to hit.
        result.self_hits += view.intersect(view.spawn_ray(hit, direction), again) ? 1 : 0;
      } else if (view.intersect(view.spawn_ray(hit, direction), again)) {
        // Entering: the far side, at the chord length 2r·|cos θ| — not the near side at ~0.
        const float chord = 2.0f * radius * std::fabs(glm::dot(direction, outward));
        if (again.t < 0.5f * chord) ++short_inner_hits;
      }
      result.rays += 1;
    }
  }
  EXPECT_GT(result.shapes, 900u);
  EXPECT_EQ(result.self_hits, 0u) << "of " << result.rays << " rays";
  EXPECT_EQ(short_inner_hits, 0u);
}

TEST(LightSamplerEdges, ExtremeUniformsGiveFiniteSamples) {
  Scene scene;
  add_material(scene, MaterialKind::Diffuse, Color(0.5f));
  Shape triangle = make_triangle(vec3(-1, 2, -1), vec3(1, 2, -1), vec3(0, 2, 1), 0);
  triangle.emission = Color(1.0f);
  triangle.two_sided_emission = true;
  scene.shapes.push_back(triangle);
  Shape sphere = make_sphere(vec3(3, 1, 0), 0.5f, 0);
  sphere.emission = Color(2.0f);
  scene.shapes.push_back(sphere);
  const SceneView view(scene);
  const LightSampler lights(view);
  const float edges[] = {0.0f, kOneMinusEpsilon};
  for (const vec3& from : {vec3(0.0f), vec3(3.0f, 1.0f, 0.2f)}) {  // outside and inside
    for (float select : edges)
      for (float u0 : edges)
        for (float u1 : edges) {
          LightSample s;
          if (!lights.sample(from, select, vec2(u0, u1), s)) continue;
          EXPECT_TRUE(is_finite(s.wi) && is_finite(s.point) && is_finite(s.radiance));
          EXPECT_TRUE(std::isfinite(s.pdf) && s.pdf > 0.0f) << s.pdf;
          EXPECT_NEAR(glm::length(s.wi), 1.0f, 1e-5f);
        }
  }
}

}  // namespace
}  // namespace gibench
