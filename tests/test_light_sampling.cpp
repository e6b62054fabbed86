// χ² tests of next-event light sampling (lights.h) against independently written solid-angle
// densities, the MIS pdf against the sampler's own, and power-proportional light selection.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "chi2.h"
#include "common/lights.h"
#include "common/sampling.h"
#include "scene_builders.h"

namespace gibench {
namespace {

using testing::add_material;
using testing::make_sphere;
using testing::make_triangle;

// χ² tests in this file that must pass; one family-wise α = 0.01.
constexpr size_t kChi2Tests = 4;
const double kAlpha = stats::sidak_alpha(0.01, kChi2Tests);

const vec3 kFrom(0.1f, -0.2f, 0.05f);

Scene triangle_light_scene(bool two_sided) {
  Scene scene;
  add_material(scene, MaterialKind::Diffuse, Color(0.5f));
  Shape tri =
      make_triangle(vec3(-1.0f, -0.5f, 2.0f), vec3(1.5f, -0.8f, 2.5f), vec3(0.2f, 1.2f, 1.5f), 0);
  tri.emission = Color(1.0f, 2.0f, 3.0f);
  tri.two_sided_emission = two_sided;
  scene.shapes.push_back(tri);
  return scene;
}

// Möller–Trumbore, written independently of Embree: the distance to the triangle along a
// unit direction, or a negative value for a miss.
float ray_triangle(const vec3& o, const vec3& d, const vec3& p0, const vec3& p1, const vec3& p2) {
  const vec3 e1 = p1 - p0, e2 = p2 - p0;
  const vec3 p = glm::cross(d, e2);
  const float det = glm::dot(e1, p);
  if (std::fabs(det) < 1e-12f) return -1.0f;
  const vec3 s = o - p0;
  const float u = glm::dot(s, p) / det;
  const vec3 q = glm::cross(s, e1);
  const float v = glm::dot(d, q) / det;
  // Slack of 1e-6 at the edges so that samples rounded onto the boundary still count.
  if (u < -1e-6f || v < -1e-6f || u + v > 1.0f + 1e-6f) return -1.0f;
  return glm::dot(e2, q) / det;
}

TEST(LightSamplingChi2, TriangleLightBySolidAngle) {
  const Scene scene = triangle_light_scene(true);
  const SceneView view(scene);
  const LightSampler lights(view);
  const Emitter& e = view.emitters().at(0);
  auto sample = [&](vec2 u) -> std::optional<vec3> {
    LightSample s;
    if (!lights.sample(kFrom, 0.5f, u, s)) return std::nullopt;
    return s.wi;
  };
  // p(ω) = d² / (A |cos θ_light|) where the direction meets the triangle, else 0.
  auto pdf = [&](const vec3& w) -> float {
    const float t = ray_triangle(kFrom, w, e.p0, e.p1, e.p2);
    if (t <= 0.0f) return 0.0f;
    const vec3 n = glm::normalize(glm::cross(e.p1 - e.p0, e.p2 - e.p0));
    return t * t / (e.area * std::fabs(glm::dot(w, n)));
  };
  const auto result = testing::chi2_test_directions(sample, pdf);
  EXPECT_TRUE(result.passes(kAlpha)) << result.summary();

  // Mutation: a density that believes the triangle is 5% larger must be rejected.
  auto wrong_pdf = [&](const vec3& w) { return pdf(w) / 1.05f; };
  testing::DirectionChi2Options partial;
  partial.pdf_is_full = false;
  EXPECT_FALSE(testing::chi2_test_directions(sample, wrong_pdf, partial).passes(kAlpha));
}

TEST(LightSamplingChi2, OneSidedTriangleSeenFromBehindGivesNothing) {
  const Scene scene = triangle_light_scene(false);
  const SceneView view(scene);
  const LightSampler lights(view);
  const Emitter& e = view.emitters().at(0);
  const vec3 n = glm::normalize(glm::cross(e.p1 - e.p0, e.p2 - e.p0));
  const vec3 centroid = (e.p0 + e.p1 + e.p2) / 3.0f;
  LightSample s;
  EXPECT_FALSE(lights.sample(centroid - n, 0.5f, vec2(0.3f, 0.3f), s));
  EXPECT_TRUE(lights.sample(centroid + n, 0.5f, vec2(0.3f, 0.3f), s));
}

Scene sphere_light_scene() {
  Scene scene;
  add_material(scene, MaterialKind::Diffuse, Color(0.5f));
  Shape sphere = make_sphere(vec3(0.5f, 1.0f, 3.0f), 0.8f, 0);
  sphere.emission = Color(2.0f);
  scene.shapes.push_back(sphere);
  return scene;
}

TEST(LightSamplingChi2, SphereLightFromOutsideIsUniformInItsCone) {
  const Scene scene = sphere_light_scene();
  const SceneView view(scene);
  const LightSampler lights(view);
  const Emitter& e = view.emitters().at(0);
  const vec3 to_center = e.center - kFrom;
  const float distance = glm::length(to_center);
  const float cos_theta_max = std::sqrt(1.0f - e.radius * e.radius / (distance * distance));
  auto sample = [&](vec2 u) -> std::optional<vec3> {
    LightSample s;
    if (!lights.sample(kFrom, 0.5f, u, s)) return std::nullopt;
    // The point must lie on the sphere and on the near side.
    if (std::fabs(glm::length(s.point - e.center) - e.radius) > 1e-4f) return vec3(NAN);
    return s.wi;
  };
  auto pdf = [&](const vec3& w) -> float {
    const float cos_theta = glm::dot(w, to_center / distance);
    return cos_theta >= cos_theta_max - 1e-6f ? 1.0f / (kTwoPi * (1.0f - cos_theta_max)) : 0.0f;
  };
  testing::DirectionChi2Options options;
  options.pole = to_center / distance;
  // The pdf's 1e-6 slack at the rim lies inside the histogram.
  options.cos_theta_lower = cos_theta_max - 2e-6;
  const auto result = testing::chi2_test_directions(sample, pdf, options);
  EXPECT_TRUE(result.passes(kAlpha)) << result.summary();
}

TEST(LightSamplingChi2, SphereLightFromInsideByArea) {
  Scene scene;
  add_material(scene, MaterialKind::Diffuse, Color(0.5f));
  Shape sphere = make_sphere(vec3(0.0f), 2.0f, 0);
  sphere.emission = Color(1.0f);
  sphere.two_sided_emission = true;
  scene.shapes.push_back(sphere);
  const SceneView view(scene);
  const LightSampler lights(view);
  const vec3 from(0.4f, -0.7f, 0.9f);
  auto sample = [&](vec2 u) -> std::optional<vec3> {
    LightSample s;
    if (!lights.sample(from, 0.5f, u, s)) return std::nullopt;
    return s.wi;
  };
  // Uniform by area A = 4πr²: p(ω) = t² / (A |cos|) at the exit point along ω.
  auto pdf = [&](const vec3& w) -> float {
    const float b = glm::dot(from, w);
    const float c = glm::dot(from, from) - 4.0f;
    const float t = -b + std::sqrt(b * b - c);
    const vec3 p = from + t * w;
    const float cos_light = std::fabs(glm::dot(w, p / 2.0f));
    return t * t / (16.0f * kPi * cos_light);
  };
  const auto result = testing::chi2_test_directions(sample, pdf);
  EXPECT_TRUE(result.passes(kAlpha)) << result.summary();
}

TEST(LightSampling, MisPdfEqualsTheSamplersPdf) {
  // MIS needs pdf() for a BSDF-found point to be the density sample() would have used.
  for (const Scene& scene : {triangle_light_scene(true), sphere_light_scene()}) {
    const SceneView view(scene);
    const LightSampler lights(view);
    for (uint64_t i = 0; i < 200; ++i) {
      Sampler sampler(5, i, 0);
      LightSample s;
      if (!lights.sample(kFrom, 0.5f, sampler.next_2d(), s)) continue;
      const float pdf = lights.pdf(kFrom, 0, s.point, s.normal);
      EXPECT_NEAR(pdf, s.pdf, 1e-3f * s.pdf) << i;
    }
  }
}

TEST(LightSampling, SelectionIsProportionalToPower) {
  Scene scene;
  add_material(scene, MaterialKind::Diffuse, Color(0.5f));
  // A one-sided unit right triangle of radiance 1 (Φ = π·0.5) and a point light of
  // intensity 1 (Φ = 4π): probabilities 1/9 and 8/9.
  Shape tri = make_triangle(vec3(0, 0, 5), vec3(1, 0, 5), vec3(0, 1, 5), 0);
  tri.emission = Color(1.0f);
  scene.shapes.push_back(tri);
  scene.point_lights.push_back({vec3(0.0f, 3.0f, 0.0f), Color(1.0f)});
  const SceneView view(scene);
  const LightSampler lights(view);
  ASSERT_EQ(lights.count(), 2u);
  EXPECT_NEAR(lights.selection_probability(0), 1.0f / 9.0f, 1e-6f);
  EXPECT_NEAR(lights.selection_probability(1), 8.0f / 9.0f, 1e-6f);
  // Point light: radiance I/r², pdf = its selection probability, flagged as a delta.
  LightSample s;
  ASSERT_TRUE(lights.sample(vec3(0.0f), 0.99f, vec2(0.5f), s));
  EXPECT_TRUE(s.is_delta);
  EXPECT_NEAR(s.radiance.x, 1.0f / 9.0f, 1e-6f);
  EXPECT_NEAR(s.pdf, 8.0f / 9.0f, 1e-6f);
}

// pick() is a branch-free std::upper_bound; it must choose exactly as the plain search over
// the cumulative selection probabilities, for every light count (odd, even, powers of two),
// at the interval ends, and for u just below 1.
TEST(LightSampling, PickIsTheUpperBoundOfTheCumulativeProbabilities) {
  for (size_t count = 1; count <= 9; ++count) {
    Scene scene;
    add_material(scene, MaterialKind::Diffuse, Color(0.5f));
    for (size_t i = 0; i < count; ++i)  // unequal powers 1, 2, 3, ...
      scene.point_lights.push_back(
          {vec3(static_cast<float>(i), 3.0f, 0.0f), Color(static_cast<float>(i + 1))});
    const SceneView view(scene);
    const LightSampler lights(view);
    ASSERT_EQ(lights.count(), count);
    const std::vector<float>& cdf = lights.cumulative_probabilities();
    ASSERT_EQ(cdf.size(), count);
    ASSERT_EQ(cdf.back(), 1.0f);
    std::vector<float> us = {0.0f, 0x1.fffffep-1f};
    for (float c : cdf) us.insert(us.end(), {c, std::nextafter(c, 0.0f), std::nextafter(c, 1.0f)});
    for (int k = 0; k < 1000; ++k) us.push_back(static_cast<float>(k) / 1000.0f);
    for (float u : us) {
      if (!(u < 1.0f)) continue;
      const size_t expected = std::min<size_t>(
          static_cast<size_t>(std::upper_bound(cdf.begin(), cdf.end(), u) - cdf.begin()),
          count - 1);
      ASSERT_EQ(lights.pick(u), expected) << "count " << count << " u " << u;
    }
  }
}

}  // namespace
}  // namespace gibench
