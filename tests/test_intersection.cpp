// Ray queries through the Embree scene view: analytic spheres, triangles, quads and
// instances, including grazing rays, plus the robust ray-spawn offset.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/accel.h"
#include "common/frame.h"
#include "common/ray_spawn.h"
#include "common/simd.h"
#include "common/sphere_geometry.h"
#include "common/torus_geometry.h"
#include "scene_builders.h"

namespace gibench {
namespace {

using testing::add_material;
using testing::make_quad;
using testing::make_sphere;
using testing::make_triangle;

Scene empty_scene() {
  Scene scene;
  add_material(scene, MaterialKind::Diffuse, Color(0.5f));
  return scene;
}

Ray make_ray(vec3 origin, vec3 direction) {
  Ray r;
  r.origin = origin;
  r.direction = glm::normalize(direction);
  return r;
}

TEST(RaySphere, HitsAtTheQuadraticRoot) {
  Scene scene = empty_scene();
  scene.shapes.push_back(make_sphere(vec3(0.0f, 0.0f, 5.0f), 1.0f, 0));
  const SceneView view(scene);
  SurfaceHit hit;
  ASSERT_TRUE(view.intersect(make_ray(vec3(0.0f), vec3(0.0f, 0.0f, 1.0f)), hit));
  EXPECT_NEAR(hit.t, 4.0f, 1e-5f);
  EXPECT_NEAR(glm::length(hit.position - vec3(0.0f, 0.0f, 4.0f)), 0.0f, 1e-5f);
  EXPECT_NEAR(glm::length(hit.geometric_normal - vec3(0.0f, 0.0f, -1.0f)), 0.0f, 1e-5f);
  // Off-axis: hit point lies on the sphere, normal is radial.
  ASSERT_TRUE(view.intersect(make_ray(vec3(0.0f), vec3(0.1f, 0.05f, 1.0f)), hit));
  EXPECT_NEAR(glm::length(hit.position - vec3(0.0f, 0.0f, 5.0f)), 1.0f, 1e-5f);
  EXPECT_NEAR(glm::dot(hit.geometric_normal, glm::normalize(hit.position - vec3(0, 0, 5))), 1.0f,
              1e-5f);
  // Clear miss.
  EXPECT_FALSE(view.intersect(make_ray(vec3(0.0f), vec3(0.0f, 1.0f, 0.0f)), hit));
}

TEST(RaySphere, FromInsideHitsTheFarSide) {
  Scene scene = empty_scene();
  scene.shapes.push_back(make_sphere(vec3(0.0f), 2.0f, 0));
  const SceneView view(scene);
  SurfaceHit hit;
  ASSERT_TRUE(view.intersect(make_ray(vec3(0.5f, 0.0f, 0.0f), vec3(1.0f, 0.0f, 0.0f)), hit));
  EXPECT_NEAR(hit.t, 1.5f, 1e-5f);
  ASSERT_TRUE(view.intersect(make_ray(vec3(0.5f, 0.0f, 0.0f), vec3(-1.0f, 0.0f, 0.0f)), hit));
  EXPECT_NEAR(hit.t, 2.5f, 1e-5f);
}

TEST(RaySphere, GrazingRays) {
  // Rays at perpendicular distance r(1 ± 1e-4) from the centre: just inside hits near the
  // tangent point, just outside misses.
  Scene scene = empty_scene();
  scene.shapes.push_back(make_sphere(vec3(0.0f, 0.0f, 10.0f), 1.0f, 0));
  const SceneView view(scene);
  SurfaceHit hit;
  EXPECT_TRUE(view.intersect(make_ray(vec3(0.9999f, 0.0f, 0.0f), vec3(0, 0, 1)), hit));
  EXPECT_NEAR(hit.position.x, 0.9999f, 1e-4f);
  EXPECT_NEAR(hit.position.z, 10.0f, 0.02f);
  EXPECT_FALSE(view.intersect(make_ray(vec3(1.0001f, 0.0f, 0.0f), vec3(0, 0, 1)), hit));
}

TEST(RaySphere, QuadraticIsAccurateFarAway) {
  // A small sphere seen from 1e6 away: the naive b² − 4ac loses all digits; the
  // Haines et al. form keeps the hit on the surface.
  const Sphere sphere{vec3(0.0f, 0.0f, 1e6f), 1.0f};
  const auto roots = intersect_sphere(sphere, vec3(0.0f), vec3(0.0f, 0.0f, 1.0f));
  ASSERT_TRUE(roots.has_value());
  EXPECT_NEAR(roots->t0, 1e6 - 1.0, 1e-2);
  EXPECT_NEAR(roots->t1, 1e6 + 1.0, 1e-2);
  const auto grazing = intersect_sphere(sphere, vec3(0.5f, 0.0f, 0.0f), vec3(0.0f, 0.0f, 1.0f));
  ASSERT_TRUE(grazing.has_value());
  EXPECT_NEAR(grazing->t1 - grazing->t0, 2.0 * std::sqrt(0.75), 1e-3);
}

TEST(RayTriangle, HitPointFromBarycentricsAndOrientation) {
  Scene scene = empty_scene();
  scene.shapes.push_back(
      make_triangle(vec3(-1.0f, -1.0f, 3.0f), vec3(1.0f, -1.0f, 3.0f), vec3(0.0f, 1.0f, 3.0f), 0));
  const SceneView view(scene);
  SurfaceHit hit;
  ASSERT_TRUE(view.intersect(make_ray(vec3(0.2f, 0.1f, 0.0f), vec3(0, 0, 1)), hit));
  EXPECT_NEAR(hit.t, 3.0f, 1e-6f);
  EXPECT_NEAR(glm::length(hit.position - vec3(0.2f, 0.1f, 3.0f)), 0.0f, 1e-6f);
  // (p1 − p0) × (p2 − p0) points along +z.
  EXPECT_NEAR(glm::length(hit.geometric_normal - vec3(0, 0, 1)), 0.0f, 1e-6f);
  EXPECT_FALSE(view.intersect(make_ray(vec3(0.9f, 0.9f, 0.0f), vec3(0, 0, 1)), hit));
}

TEST(RayTriangle, GrazingAndEdgeRays) {
  Scene scene = empty_scene();
  scene.shapes.push_back(
      make_triangle(vec3(-1.0f, 0.0f, -1.0f), vec3(1.0f, 0.0f, -1.0f), vec3(0.0f, 0.0f, 1.0f), 0));
  const SceneView view(scene);
  SurfaceHit hit;
  // Nearly parallel to the plane (1e-3 rad): still hits, exactly on the plane.
  const vec3 dir = glm::normalize(vec3(0.0f, -1e-3f, 1.0f));
  ASSERT_TRUE(view.intersect(make_ray(vec3(0.0f, 1e-3f, -1.0f), dir), hit));
  EXPECT_NEAR(hit.position.y, 0.0f, 1e-6f);
  // Exactly in the plane: no hit (and no NaN).
  EXPECT_FALSE(view.intersect(make_ray(vec3(0.0f, 0.0f, -2.0f), vec3(0, 0, 1)), hit));
}

TEST(RayQuad, SharedEdgeIsWatertight) {
  // Mitsuba's check (docs/testing.md, "Embree's robust flag"): a quad of two triangles rotated 90°
  // about (1,1,1); rays aimed at the midpoint of the shared diagonal must all hit with
  // RTC_SCENE_FLAG_ROBUST.
  Scene scene = empty_scene();
  const mat3 rotation =
      mat3(glm::rotate(mat4(1.0f), glm::radians(90.0f), glm::normalize(vec3(1.0f, 1.0f, 1.0f))));
  const vec3 p0 = rotation * vec3(-1, -1, 0), p1 = rotation * vec3(1, -1, 0),
             p2 = rotation * vec3(1, 1, 0), p3 = rotation * vec3(-1, 1, 0);
  scene.shapes.push_back(make_quad(p0, p1, p2, p3, 0));
  const SceneView view(scene);
  const vec3 target = 0.5f * (p0 + p2);  // on the shared edge (0, 2)
  const vec3 normal = glm::normalize(glm::cross(p1 - p0, p2 - p0));
  const Frame frame(normal);
  int hits = 0, total = 0;
  for (int i = 0; i < 32; ++i) {
    for (int j = 0; j < 32; ++j) {
      // Cosine-distributed directions above the quad (Malley's method on a grid).
      const float r = std::sqrt((static_cast<float>(i) + 0.5f) / 32.0f);
      const float phi = kTwoPi * (static_cast<float>(j) + 0.5f) / 32.0f;
      const vec3 local(r * std::cos(phi), r * std::sin(phi), safe_sqrt(1.0f - r * r));
      const vec3 from = target + 2.0f * frame.to_world(local);
      SurfaceHit hit;
      hits += view.intersect(make_ray(from, target - from), hit) ? 1 : 0;
      ++total;
    }
  }
  EXPECT_EQ(hits, total);
}

TEST(Instances, RaysMoveToObjectSpaceShadingInWorld) {
  Scene scene = empty_scene();
  Prototype prototype;
  prototype.name = "unit";
  prototype.shapes.push_back(make_sphere(vec3(0.0f), 1.0f, 0));
  prototype.shapes.push_back(
      make_quad(vec3(-1, -1, 0), vec3(1, -1, 0), vec3(1, 1, 0), vec3(-1, 1, 0), 0));
  scene.prototypes.push_back(prototype);
  // Sphere of radius 2 at (10, 0, 0); the quad squashed in y by the non-uniform scale.
  Instance instance;
  instance.prototype = 0;
  instance.object_to_world = glm::translate(mat4(1.0f), vec3(10.0f, 0.0f, 0.0f)) *
                             glm::scale(mat4(1.0f), vec3(2.0f, 2.0f, 2.0f));
  scene.instances.push_back(instance);
  Instance squashed;
  squashed.prototype = 0;
  squashed.object_to_world = glm::translate(mat4(1.0f), vec3(-10.0f, 0.0f, 0.0f)) *
                             glm::scale(mat4(1.0f), vec3(1.0f, 3.0f, 1.0f));
  scene.instances.push_back(squashed);
  const SceneView view(scene);

  SurfaceHit hit;
  ASSERT_TRUE(view.intersect(make_ray(vec3(10.0f, 0.0f, -10.0f), vec3(0, 0, 1)), hit));
  EXPECT_NEAR(hit.t, 8.0f, 1e-4f);
  EXPECT_NEAR(glm::length(hit.position - vec3(10.0f, 0.0f, -2.0f)), 0.0f, 1e-4f);
  EXPECT_NEAR(glm::length(hit.geometric_normal - vec3(0, 0, -1)), 0.0f, 1e-5f);
  // Off-centre ray on the scaled sphere: the world hit is on the radius-2 sphere.
  ASSERT_TRUE(view.intersect(make_ray(vec3(11.0f, 0.5f, -10.0f), vec3(0, 0, 1)), hit));
  EXPECT_NEAR(glm::length(hit.position - vec3(10.0f, 0.0f, 0.0f)), 2.0f, 1e-4f);

  // The squashed instance is an ellipsoid with semi-axis 3 in y: a ray at y = 2.5 hits it.
  ASSERT_TRUE(view.intersect(make_ray(vec3(-10.0f, 2.5f, -10.0f), vec3(0, 0, 1)), hit));
  const vec3 local = hit.position - vec3(-10.0f, 0.0f, 0.0f);
  EXPECT_NEAR(local.x * local.x + local.y * local.y / 9.0f + local.z * local.z, 1.0f, 1e-4f);
  // Normals transform by the inverse transpose: ∝ (x, y/9, z).
  const vec3 expected = glm::normalize(vec3(local.x, local.y / 9.0f, local.z));
  EXPECT_NEAR(glm::dot(hit.geometric_normal, expected), 1.0f, 1e-4f);
}

// SurfaceHit::primitive counts every top-level shape's primitives in order (a triangle and
// a quad's two triangles each one, a sphere one), then each instance's prototype shapes:
// radiosity maps hits to its patches by it.
TEST(Instances, HitsNameTheirPrimitiveInCanonicalOrder) {
  Scene scene = empty_scene();
  scene.shapes.push_back(make_triangle(vec3(-30, -1, 0), vec3(-28, -1, 0), vec3(-29, 1, 0), 0));
  scene.shapes.push_back(
      make_quad(vec3(-26, -1, 0), vec3(-24, -1, 0), vec3(-24, 1, 0), vec3(-26, 1, 0), 0));
  scene.shapes.push_back(make_sphere(vec3(30.0f, 0.0f, 0.0f), 1.0f, 0));
  Prototype prototype;
  prototype.shapes.push_back(make_sphere(vec3(0.0f), 1.0f, 0));
  prototype.shapes.push_back(
      make_quad(vec3(-1, -1, 0), vec3(1, -1, 0), vec3(1, 1, 0), vec3(-1, 1, 0), 0));
  scene.prototypes.push_back(prototype);
  for (float x : {10.0f, -10.0f}) {
    Instance instance;
    instance.object_to_world =
        glm::translate(mat4(1.0f), vec3(x, 0.0f, 0.0f)) * glm::scale(mat4(1.0f), vec3(2.0f));
    scene.instances.push_back(instance);
  }
  const SceneView view(scene);
  const auto primitive_at = [&](float x, float y) {
    SurfaceHit hit;
    EXPECT_TRUE(view.intersect(make_ray(vec3(x, y, -10.0f), vec3(0, 0, 1)), hit)) << x;
    return hit.primitive;
  };
  EXPECT_EQ(primitive_at(-29.0f, 0.0f), 0u);  // the triangle
  const uint32_t top_quad = primitive_at(-25.0f, 0.2f);
  EXPECT_TRUE(top_quad == 1u || top_quad == 2u) << top_quad;
  EXPECT_EQ(primitive_at(30.0f, 0.0f), 3u);  // the top-level sphere
  EXPECT_EQ(primitive_at(10.0f, 0.0f), 4u);  // instance 0's sphere
  // A quad corner outside the radius-2 sphere.
  const uint32_t first_quad = primitive_at(11.9f, 1.9f);
  EXPECT_TRUE(first_quad == 5u || first_quad == 6u) << first_quad;
  EXPECT_EQ(primitive_at(-10.0f, 0.0f), 7u);  // instance 1's sphere
  const uint32_t second_quad = primitive_at(-8.1f, -1.9f);
  EXPECT_TRUE(second_quad == 8u || second_quad == 9u) << second_quad;
}

TEST(RaySpawn, OffsetLeavesTheSurfaceAtEveryScale) {
  for (float scale : {1e-4f, 1e-2f, 1.0f, 1e2f, 1e4f, 1e6f}) {
    Scene scene = empty_scene();
    scene.shapes.push_back(make_sphere(vec3(3.0f * scale, 0.0f, 0.0f), scale, 0));
    const SceneView view(scene);
    SurfaceHit hit;
    ASSERT_TRUE(view.intersect(make_ray(vec3(0.0f), vec3(1.0f, 0.01f, 0.02f)), hit));
    // Leaving outwards must not re-hit the sphere; going inwards must hit the far side.
    const vec3 outward = glm::normalize(hit.geometric_normal + vec3(0.0f, 0.3f, 0.0f));
    SurfaceHit again;
    EXPECT_FALSE(view.intersect(view.spawn_ray(hit, outward), again)) << scale;
    const vec3 inward = -hit.geometric_normal;
    ASSERT_TRUE(view.intersect(view.spawn_ray(hit, inward), again)) << scale;
    EXPECT_NEAR(again.t, 2.0f * scale, 1e-3f * scale) << scale;
    // A shadow ray to a point behind the hit is not blocked by the surface itself.
    EXPECT_FALSE(view.occluded(view.spawn_ray_to(hit, vec3(0.0f)))) << scale;
  }
}

TEST(RaySpawn, OffsetExceedsTheErrorBoundAndScalesWithThePoint) {
  const vec3 n = glm::normalize(vec3(1.0f, -1.0f, 0.5f));
  for (float magnitude : {1e-8f, 1e-3f, 1.0f, 1e4f, 1e8f}) {
    const vec3 p = magnitude * vec3(0.7f, -0.3f, 0.2f);
    const vec3 error = sphere_point_error(p);
    const vec3 above = offset_ray_origin(p, error, n, n);
    const vec3 below = offset_ray_origin(p, error, n, -n);
    // Every point of the error box around p lies behind the new origin along n.
    const float reach = glm::dot(glm::abs(n), error);
    EXPECT_GT(glm::dot(above - p, n), reach * 0.999f) << magnitude;
    EXPECT_LT(glm::dot(below - p, n), -reach * 0.999f) << magnitude;
    // ... and the move is tiny relative to the point: a few float roundings.
    EXPECT_LT(glm::length(above - p), 1e-5f * magnitude) << magnitude;
  }
}

// The origin's last step, for one lane, four and eight: std::nextafter towards ±∞ by the side's
// sign, the value itself for a zero or NaN side, the smallest subnormal from ±0.
TEST(RaySpawn, NextFloatTowardsIsNextafterBySign) {
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<float> values = {0.0f,      -0.0f,           1.0f,      -1.0f,
                                     0x1p-149f, -0x1p-149f,      0x1p-126f, 3.5e-20f,
                                     -7.25e12f, 0x1.fffffep127f, 480.37f};
  const std::vector<float> sides = {2.0f, -2.0f, 0.0f, -0.0f, 1e-30f, -1e-30f, nan, inf, -inf};
  for (float v : values) {
    for (float side : sides) {
      const float expected = side > 0.0f   ? std::nextafter(v, inf)
                             : side < 0.0f ? std::nextafter(v, -inf)
                                           : v;
      const float one = next_float_towards(v, side);
      EXPECT_EQ(std::bit_cast<uint32_t>(one), std::bit_cast<uint32_t>(expected))
          << v << " towards " << side;
      const simd::F4 four =
          simd::next_float_towards(simd::splat<simd::F4>(v), simd::F4{side, -1.0f, 0.0f, 1.0f});
      EXPECT_EQ(std::bit_cast<uint32_t>(four[0]), std::bit_cast<uint32_t>(expected))
          << v << " towards " << side << " (lanes)";
      EXPECT_EQ(four[1], std::nextafter(v, -inf)) << v;
      EXPECT_EQ(std::bit_cast<uint32_t>(four[2]), std::bit_cast<uint32_t>(v)) << v;
      EXPECT_EQ(four[3], std::nextafter(v, inf)) << v;
      const simd::F8 eight = simd::next_float_towards(
          simd::splat<simd::F8>(v), simd::F8{-1.0f, 0.0f, 1.0f, 0.0f, side, 1.0f, 0.0f, side});
      EXPECT_EQ(std::bit_cast<uint32_t>(eight[4]), std::bit_cast<uint32_t>(expected))
          << v << " towards " << side << " (eight lanes)";
      EXPECT_EQ(std::bit_cast<uint32_t>(eight[7]), std::bit_cast<uint32_t>(expected)) << v;
      EXPECT_EQ(eight[0], std::nextafter(v, -inf)) << v;
      EXPECT_EQ(eight[5], std::nextafter(v, inf)) << v;
    }
  }
}

TEST(Occlusion, ShadowRaysSeeBlockersButNotTheirEnds) {
  Scene scene = empty_scene();
  // A floor, and a blocker quad at y = 1 over x in [0.5, 1.5].
  scene.shapes.push_back(
      make_quad(vec3(-2, 0, -2), vec3(-2, 0, 2), vec3(2, 0, 2), vec3(2, 0, -2), 0));
  scene.shapes.push_back(
      make_quad(vec3(0.5f, 1, -1), vec3(0.5f, 1, 1), vec3(1.5f, 1, 1), vec3(1.5f, 1, -1), 0));
  const SceneView view(scene);
  SurfaceHit floor_hit;
  ASSERT_TRUE(view.intersect(make_ray(vec3(0.0f, 0.5f, 0.0f), vec3(0, -1, 0)), floor_hit));
  EXPECT_FALSE(view.occluded(view.spawn_ray_to(floor_hit, vec3(-1.0f, 2.0f, 0.1f))));
  EXPECT_TRUE(view.occluded(view.spawn_ray_to(floor_hit, vec3(2.0f, 2.0f, 0.0f))));
  // A target on the blocker itself (pulled off it by its normal and error): not occluded.
  SurfaceHit blocker_hit;
  ASSERT_TRUE(view.intersect(make_ray(vec3(1.0f, 2.0f, 0.0f), vec3(0, -1, 0)), blocker_hit));
  EXPECT_FALSE(view.occluded(view.spawn_ray_to(
      floor_hit, blocker_hit.position, blocker_hit.geometric_normal, blocker_hit.position_error)));
}

// The path tracer spawns rays into reused buffer slots. Each writing variant must set every
// field, as the returning variant does on a fresh Ray: a slot that kept an earlier shadow
// ray's t_max would cut the next ray short.
TEST(Occlusion, SpawningIntoAUsedRayOverwritesEveryField) {
  Scene scene = empty_scene();
  scene.shapes.push_back(
      make_quad(vec3(-2, 0, -2), vec3(-2, 0, 2), vec3(2, 0, 2), vec3(2, 0, -2), 0));
  const SceneView view(scene);
  SurfaceHit hit;
  ASSERT_TRUE(view.intersect(make_ray(vec3(0.25f, 1.0f, 0.5f), vec3(0, -1, 0)), hit));
  const auto used = [] {
    Ray ray;
    ray.origin = vec3(9.0f);
    ray.direction = vec3(1.0f, 0.0f, 0.0f);
    ray.t_min = 5.0f;
    ray.t_max = 1.0f;
    return ray;
  };
  const auto expect_same = [](const Ray& got, const Ray& want, const char* variant) {
    EXPECT_EQ(got.origin, want.origin) << variant;
    EXPECT_EQ(got.direction, want.direction) << variant;
    EXPECT_EQ(got.t_min, want.t_min) << variant;
    EXPECT_EQ(got.t_max, want.t_max) << variant;
  };
  const vec3 up = glm::normalize(vec3(0.1f, 1.0f, 0.2f)), target(-1.0f, 2.0f, 0.1f);
  Ray ray = used();
  view.spawn_ray(hit, up, ray);
  expect_same(ray, view.spawn_ray(hit, up), "direction");
  ray = used();
  view.spawn_ray_to(hit, target, ray);
  expect_same(ray, view.spawn_ray_to(hit, target), "point");
  ray = used();
  view.spawn_ray_to(hit, target, vec3(0, -1, 0), vec3(1e-6f), ray);
  expect_same(ray, view.spawn_ray_to(hit, target, vec3(0, -1, 0), vec3(1e-6f)), "surface point");
}

// The stream queries (rtcIntersect1M / rtcOccluded1M) answer exactly as the single-ray ones.
// A coherent stream is traced as packets, in which Embree hands the analytic shapes' callbacks
// several rays at once: a callback that handled one lane only made whole packets miss the
// spheres (caught here, in the path tracer's camera rays).
namespace {
// A sphere, a torus, a quad and an instance of a sphere: every shape kind Embree sees (user
// geometry, triangles, instances).
Scene every_shape_kind_scene() {
  Scene scene = empty_scene();
  scene.shapes.push_back(make_sphere(vec3(-1.5f, 0.0f, 6.0f), 1.0f, 0));
  Shape torus;
  torus.kind = ShapeKind::Torus;
  torus.json_path = "test torus";
  torus.torus = Torus{vec3(1.5f, 0.0f, 6.0f), 0.8f, 0.3f};
  torus.material = 0;
  scene.shapes.push_back(torus);
  scene.shapes.push_back(
      make_quad(vec3(-4, -4, 9), vec3(4, -4, 9), vec3(4, 4, 9), vec3(-4, 4, 9), 0));
  Prototype prototype;
  prototype.shapes.push_back(make_sphere(vec3(0.0f), 0.5f, 0));
  scene.prototypes.push_back(prototype);
  Instance instance;
  instance.object_to_world = glm::translate(mat4(1.0f), vec3(0.0f, 1.8f, 5.0f));
  scene.instances.push_back(instance);
  return scene;
}

// Stream and single-ray queries of every kind over every_shape_kind_scene(), compared.
void expect_streams_match_single_rays(const SceneView& view) {
  // A 32×32 grid of camera-like rays from the origin, in scanline order (coherent). The grid
  // is offset so that no ray meets the quad's diagonal exactly: on an edge shared by two
  // triangles, Embree's packet and single-ray kernels may each report either triangle.
  std::vector<Ray> rays;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x)
      rays.push_back(make_ray(vec3(0.0f), vec3((x - 15.3f) / 32.0f, (y - 15.55f) / 32.0f, 1.0f)));
  for (const bool coherent : {true, false}) {
    std::vector<RTCRayHit> scratch;
    std::vector<SurfaceHit> hits(rays.size());
    std::vector<uint8_t> found(rays.size());
    view.intersect_stream(rays.data(), rays.size(), coherent, scratch, hits.data(), found.data());
    size_t analytic_hits = 0;
    for (size_t i = 0; i < rays.size(); ++i) {
      SurfaceHit single;
      const bool single_found = view.intersect(rays[i], single, coherent);
      ASSERT_EQ(bool(found[i]), single_found) << i << " coherent " << coherent;
      if (!single_found) continue;
      EXPECT_EQ(hits[i].t, single.t) << i;
      EXPECT_EQ(hits[i].position, single.position) << i;
      EXPECT_EQ(hits[i].geometric_normal, single.geometric_normal) << i;
      EXPECT_EQ(hits[i].primitive, single.primitive) << i;
      if (single.primitive != 2u && single.primitive != 3u) ++analytic_hits;  // not the quad
    }
    EXPECT_GT(analytic_hits, 100u);  // the grid does reach the sphere, torus and instance

    // Shadow rays from the quad's hits back to the origin: blocked where a shape is between.
    std::vector<Ray> shadows;
    for (size_t i = 0; i < rays.size(); ++i)
      if (found[i] && (hits[i].primitive == 2u || hits[i].primitive == 3u))
        shadows.push_back(view.spawn_ray_to(hits[i], vec3(0.0f, 0.0f, 0.5f)));
    std::vector<RTCRay> shadow_scratch;
    std::vector<uint8_t> blocked(shadows.size());
    view.occluded_stream(shadows.data(), shadows.size(), shadow_scratch, blocked.data());
    size_t blocked_count = 0;
    for (size_t i = 0; i < shadows.size(); ++i) {
      EXPECT_EQ(bool(blocked[i]), view.occluded(shadows[i])) << i;
      blocked_count += blocked[i];
    }
    EXPECT_GT(blocked_count, 0u);
    EXPECT_LT(blocked_count, shadows.size());
  }
}
}  // namespace

TEST(RayStreams, MatchSingleRayQueriesForEveryShapeKind) {
  const Scene scene = every_shape_kind_scene();
  const SceneView view(scene);
  expect_streams_match_single_rays(view);
}

// An Embree configuration that cannot make a device is refused with Embree's reason and the
// configuration named, before any geometry is built.
TEST(RayStreams, AnIsaTheCpuLacksIsAClearError) {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  if (__builtin_cpu_supports("avx512f")) GTEST_SKIP() << "this CPU runs every Embree ISA";
  const Scene scene = every_shape_kind_scene();
  try {
    const SceneView view(scene, "isa=avx512");
    FAIL() << "a device with AVX-512 kernels on a CPU without AVX-512";
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("\"isa=avx512\""), std::string::npos) << message;
    EXPECT_NE(message.find("unsupported CPU"), std::string::npos) << message;
  }
#else
  GTEST_SKIP() << "Embree ISAs are chosen by x86 CPU features";
#endif
}

// Every query kind SceneView offers, on every Embree ISA this CPU runs, over instanced
// analytic shapes. Flagged coherent, Embree 3.13.5's AVX-512 occlusion streams over such a
// scene once never returned in 7 of 15 runs (docs/performance.md), which is why
// SceneView::occluded_stream never flags its rays coherent. Were that guard dropped, this
// test would hang on an AVX-512 CPU until ctest's timeout (tests/CMakeLists.txt) ends it;
// each ISA's queries run 15 times. It also checks that each ISA's packet and stream kernels
// answer as its single-ray ones.
TEST(RayStreams, EveryQueryKindReturnsOnEveryEmbreeIsa) {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  struct Isa {
    const char* name;
    bool supported;
  };
  // Embree 3's names; its "avx512" kernels need the Skylake-SP subset.
  const Isa isas[] = {
      {"sse2", true},
      {"sse4.2", __builtin_cpu_supports("sse4.2") != 0},
      {"avx", __builtin_cpu_supports("avx") != 0},
      {"avx2", __builtin_cpu_supports("avx2") != 0},
      {"avx512", __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512cd") &&
                     __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw") &&
                     __builtin_cpu_supports("avx512vl")},
  };
  const Scene scene = every_shape_kind_scene();
  int tested = 0;
  for (const Isa& isa : isas) {
    if (!isa.supported) continue;
    SCOPED_TRACE(std::string("isa=") + isa.name);
    const SceneView view(scene, std::string("isa=") + isa.name);
    for (int run = 0; run < 15; ++run) expect_streams_match_single_rays(view);
    ++tested;
  }
  EXPECT_GE(tested, 2);  // sse2 and at least sse4.2 on any x86-64 CPU of this century
#else
  GTEST_SKIP() << "Embree ISAs are chosen by x86 CPU features";
#endif
}

}  // namespace
}  // namespace gibench
