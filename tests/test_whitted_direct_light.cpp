// The Whitted-style ray tracer's direct light (algorithms/whitted/; the CPSC 314 lecture's
// shadows and area lights): point lights and shadows exact per ray, and the numerical
// integration over area lights against closed-form form factors (docs/testing.md, "Analytic
// scenes"). Statistical checks are each paired with a broken input they must reject.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "algorithms/whitted/whitted_ray_tracer.h"
#include "analytic_scenes.h"
#include "common/camera.h"
#include "common/scene_loader.h"
#include "scene_builders.h"
#include "statistical_checks.h"
#include "whitted_fixtures.h"

namespace gibench {
namespace {

using testing::add_material;
using testing::facing_quad;
using testing::kPiDouble;
using testing::log_log_slope;
using testing::make_camera;
using testing::make_sphere;
using testing::pixel_z_test_pass_fraction;
using testing::plane_pixel_expectation;
using testing::plane_radiance;
using testing::plane_radiance_at;
using testing::PlaneSetup;
using testing::point_light_over_plane;
using testing::PreparedTracer;
using testing::render;
using testing::render_with_stats;
using testing::RenderResult;
using testing::surface_point;
using whitted::DirectLightCounters;
using whitted::DirectLighting;
using whitted::LightSampling;

// ---------------------------------------------------------------------------------------
// Direct light from point lights, and shadows.

double largest_relative_difference(const dvec3& got, const dvec3& want) {
  double worst = 0.0;
  for (int c = 0; c < 3; ++c) worst = std::max(worst, std::fabs(got[c] / want[c] - 1.0));
  return worst;
}

TEST(WhittedRender, PointLightOverPlaneIsExactPerRay) {
  const PlaneSetup setup = point_light_over_plane(1.0f);
  PreparedTracer prepared(setup.scene, {});
  const Camera camera(setup.scene.camera);
  WhittedRayTracer::RayCounters counters;
  double worst_at_hit = 0.0, worst_at_ideal_point = 0.0;
  for (int y = 0; y < camera.height(); ++y) {
    for (int x = 0; x < camera.width(); ++x) {
      const Ray ray =
          camera.generate_ray(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f);
      Sampler sampler(1, 0, 0);
      const dvec3 got(prepared.tracer.radiance(ray, sampler, counters));
      SurfaceHit hit;
      ASSERT_TRUE(prepared.view.intersect(ray, hit));
      // The shading itself, at the point the renderer computed: float rounding only.
      worst_at_hit = std::max(
          worst_at_hit, largest_relative_difference(got, plane_radiance_at(setup, hit.position)));
      // And against the exact ray-plane point: adds the hit point's own rounding, which on a
      // plane of half-size 100 is ~1e-5 of a unit.
      worst_at_ideal_point = std::max(worst_at_ideal_point,
                                      largest_relative_difference(got, plane_radiance(setup, ray)));
    }
  }
  std::printf(
      "point light over plane: largest relative error %.3g at the hit point, %.3g at "
      "the exact point\n",
      worst_at_hit, worst_at_ideal_point);
  EXPECT_LT(worst_at_hit, 2e-6);
  EXPECT_LT(worst_at_ideal_point, 1e-4);
  EXPECT_EQ(counters.direct.shadow_rays, 24u * 24u);  // exactly one per point light and hit
}

TEST(WhittedRender, LambertCosineFollowsTheShadingNormal) {
  // The plane with every vertex normal tilted to n_s: L = (ρ/π) I (n_s·ω)/r².
  PlaneSetup setup = point_light_over_plane(1.0f);
  const vec3 tilted = glm::normalize(vec3(0.2f, 1.0f, 0.1f));
  setup.scene.shapes[0].mesh.normals.assign(4, tilted);
  PreparedTracer prepared(setup.scene, {});
  const Camera camera(setup.scene.camera);
  WhittedRayTracer::RayCounters counters;
  double worst = 0.0;
  for (int y = 0; y < camera.height(); y += 3) {
    for (int x = 0; x < camera.width(); x += 3) {
      const Ray ray =
          camera.generate_ray(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f);
      SurfaceHit hit;
      ASSERT_TRUE(prepared.view.intersect(ray, hit));
      const glm::dvec3 to_light = glm::dvec3(setup.light) - glm::dvec3(hit.position);
      const double r2 = glm::dot(to_light, to_light);
      const double cos_shading = glm::dot(glm::dvec3(tilted), to_light) / std::sqrt(r2);
      if (cos_shading <= 1e-3) continue;
      const dvec3 want =
          (setup.albedo / kPiDouble) * glm::dvec3(setup.intensity) * cos_shading / r2;
      Sampler sampler(1, 0, 0);
      worst = std::max(worst, largest_relative_difference(
                                  dvec3(prepared.tracer.radiance(ray, sampler, counters)), want));
    }
  }
  EXPECT_LT(worst, 2e-6);
}

TEST(WhittedRender, PointLightOverPlanePassesPixelZTest) {
  const PlaneSetup setup = point_light_over_plane(1.0f);
  const Camera camera(setup.scene.camera);
  auto expected = [&](int x, int y) { return plane_pixel_expectation(setup, camera, x, y); };
  EXPECT_GE(pixel_z_test_pass_fraction(render(setup.scene, "whitted", 64, 3), expected), 0.9975);
  // Mutation: a light 2% too bright must fail the same test.
  EXPECT_LT(pixel_z_test_pass_fraction(
                render(point_light_over_plane(1.02f).scene, "whitted", 64, 3), expected),
            0.9975);
}

TEST(WhittedRender, OccluderCastsShadowFromPointLight) {
  PlaneSetup setup = point_light_over_plane(1.0f);
  const vec3 shadowed(0.5f, 0.0f, 0.2f), lit(-0.8f, 0.0f, 0.9f);
  setup.scene.shapes.push_back(
      facing_quad(0.5f * (setup.light + shadowed), vec3(0, 1, 0), 0.1f, 0));
  PreparedTracer prepared(setup.scene, {});
  const vec3 eye = setup.scene.camera.position;
  auto ray_to = [&](const vec3& target) {
    Ray ray;
    ray.origin = eye;
    ray.direction = glm::normalize(target - eye);
    return ray;
  };
  Sampler sampler(1, 0, 0);
  WhittedRayTracer::RayCounters counters;
  EXPECT_EQ(prepared.tracer.radiance(ray_to(shadowed), sampler, counters), Color(0.0f));
  EXPECT_EQ(counters.direct.shadow_rays, 1u);
  EXPECT_EQ(counters.direct.shadow_rays_blocked, 1u);
  const Ray lit_ray = ray_to(lit);
  const dvec3 got(prepared.tracer.radiance(lit_ray, sampler, counters));
  EXPECT_LT(largest_relative_difference(got, plane_radiance(setup, lit_ray)), 1e-4);
  EXPECT_GT(got.y, 0.1);
  EXPECT_EQ(counters.direct.shadow_rays_blocked, 1u);
}

TEST(WhittedRender, LightsThatCannotReachCastNoShadowRays) {
  // A point light and a one-sided area light below a plane lit from above: the point light is
  // behind the surface, the emitter faces away. Neither may cost a shadow ray.
  Scene scene;
  add_material(scene, MaterialKind::Diffuse, Color(0.5f));
  scene.shapes.push_back(facing_quad(vec3(0.0f), vec3(0, 1, 0), 10.0f, 0));
  Shape emitter = facing_quad(vec3(0.0f, 2.0f, 0.0f), vec3(0, 1, 0), 0.5f, 0);  // faces up
  emitter.emission = Color(10.0f);
  scene.shapes.push_back(emitter);
  scene.point_lights.push_back({vec3(0.0f, -1.0f, 0.0f), Color(10.0f)});
  scene.camera = make_camera(vec3(0.0f, 1.0f, -3.0f), vec3(0.0f, -0.6f, 1.0f), 30.0f, 8, 8);
  const RenderResult result = render_with_stats(scene, 2, 1, {});
  EXPECT_GT(result.stats["rays_ended"]["diffuse_surface"].get<uint64_t>(), 0u);
  EXPECT_EQ(result.stats["shadow_rays"], 0u);
  // Each diffuse hit culls the point light and both triangles of the emitter.
  EXPECT_EQ(result.stats["lights_culled"].get<uint64_t>(),
            3 * result.stats["rays_ended"]["diffuse_surface"].get<uint64_t>());
}

// ---------------------------------------------------------------------------------------
// Area lights: numerical integration over points on the light.

// Form factor from a differential area to a parallel a×b rectangle at height c, the point
// under one corner (Howell's catalogue, C-11).
double corner_form_factor(double a, double b, double c) {
  const double x = a / c, y = b / c;
  const double sx = std::sqrt(1.0 + x * x), sy = std::sqrt(1.0 + y * y);
  return (x / sx * std::atan(y / sx) + y / sy * std::atan(x / sy)) / (2.0 * kPiDouble);
}

// A square emitter of side `side` at height `height`, facing down onto the origin.
struct SquareLight {
  Scene scene;
  float radiance = 3.0f;
  double side = 1.0, height = 0.5;
  // E = π L F with F the sum of the four corner form factors of the quadrants.
  double irradiance() const {
    return kPiDouble * radiance * 4.0 * corner_form_factor(side / 2, side / 2, height);
  }
};

SquareLight square_light(float radiance_scale, bool with_occluder = false) {
  SquareLight s;
  const uint32_t m = add_material(s.scene, MaterialKind::Diffuse, Color(0.5f));
  Shape light = facing_quad(vec3(0.0f, static_cast<float>(s.height), 0.0f), vec3(0, -1, 0),
                            static_cast<float>(s.side / 2), m);
  light.emission = Color(s.radiance * radiance_scale);
  s.scene.shapes.push_back(light);
  if (with_occluder)
    s.scene.shapes.push_back(facing_quad(vec3(0.0f, 0.25f, 0.0f), vec3(0, 1, 0), 2.0f, m));
  s.scene.camera = make_camera(vec3(0, -1, -3), vec3(0, 0, 1), 30.0f, 1, 1);
  return s;
}

double estimate_at_origin(const SceneView& view, LightSampling sampling, int samples, uint64_t seed,
                          DirectLightCounters* counters = nullptr) {
  Material diffuse;
  const SurfaceHit hit = surface_point(vec3(0.0f), vec3(0, 1, 0), diffuse);
  const DirectLighting lighting(view, sampling, samples);
  Sampler sampler(seed, 0, 0);
  DirectLightCounters local;
  const Color e = lighting.irradiance(hit, vec3(0, 1, 0), sampler, counters ? *counters : local);
  return e.x;
}

struct ErrorStatistics {
  double rmse, mean, standard_error;
};
ErrorStatistics error_over_seeds(const SceneView& view, LightSampling sampling, int samples,
                                 double expected, int seeds) {
  double sum = 0.0, sum_sq_error = 0.0, sum_sq = 0.0;
  for (int seed = 0; seed < seeds; ++seed) {
    const double e = estimate_at_origin(view, sampling, samples, 1000 + seed);
    sum += e;
    sum_sq += e * e;
    sum_sq_error += (e - expected) * (e - expected);
  }
  const double n = seeds;
  const double mean = sum / n;
  const double variance = std::max(0.0, (sum_sq - n * mean * mean) / (n - 1.0));
  return {std::sqrt(sum_sq_error / n), mean, std::sqrt(variance / n)};
}

constexpr int kSeeds = 400;

TEST(WhittedAreaLight, UnitSquareRulesPlaceOnePointPerCell) {
  Sampler sampler(4, 0, 0);
  const whitted::UnitSquareRule grid(LightSampling::Grid, 9), strata(LightSampling::Stratified, 9);
  for (int k = 0; k < 9; ++k) {
    const vec2 cell(static_cast<float>(k % 3), static_cast<float>(k / 3));
    EXPECT_LT(glm::length(grid.point(k, sampler) - (cell + 0.5f) / 3.0f), 1e-7f);  // centres
    for (int repeat = 0; repeat < 100; ++repeat) {
      const vec2 u = strata.point(k, sampler) * 3.0f - cell;
      EXPECT_TRUE(u.x >= 0.0f && u.x < 1.0f + 1e-6f && u.y >= 0.0f && u.y < 1.0f + 1e-6f);
    }
  }
  EXPECT_EQ(whitted::exact_square_root(1 << 30), 1 << 15);
  EXPECT_FALSE(whitted::exact_square_root((1 << 30) + 1).has_value());
}

TEST(WhittedAreaLight, EmitterWarpsStayOnTheEmitterAtTheUnitSquareEdges) {
  // docs/testing.md, "Sampler edges": u = 0 and u = 1 − 2^−24 in each coordinate.
  Emitter triangle;
  triangle.p0 = vec3(0, 2, 0);
  triangle.p1 = vec3(1, 2, 0);
  triangle.p2 = vec3(0, 2, 1);
  triangle.normal = vec3(0, 1, 0);
  triangle.area = 0.5f;
  Emitter sphere;
  sphere.kind = Emitter::Kind::Sphere;
  sphere.center = vec3(1, 3, -2);
  sphere.radius = 0.5f;
  sphere.area = 4.0f * kPi * 0.25f;
  const vec3 outside(0.0f), inside(1.1f, 3.0f, -2.0f);
  for (const float a : {0.0f, kOneMinusEpsilon}) {
    for (const float b : {0.0f, kOneMinusEpsilon}) {
      const vec2 u(a, b);
      const whitted::EmitterPoint t = whitted::EmitterDomain(triangle, outside).point(u);
      EXPECT_TRUE(is_finite(t.position));
      EXPECT_EQ(t.position.y, 2.0f);
      EXPECT_GE(t.position.x, 0.0f);
      EXPECT_GE(t.position.z, 0.0f);
      EXPECT_LE(t.position.x + t.position.z, 1.0f + 1e-6f);
      for (const vec3& from : {outside, inside}) {
        const whitted::EmitterDomain domain(sphere, from);
        const whitted::EmitterPoint p = domain.point(u);
        EXPECT_TRUE(is_finite(p.position) && is_finite(p.normal));
        EXPECT_NEAR(glm::length(p.position - sphere.center), sphere.radius, 1e-5f);
        EXPECT_NEAR(glm::length(p.normal), 1.0f, 1e-5f);
        if (from == outside) {  // on the cap facing `from`: its tangent plane has it in front
          EXPECT_GE(glm::dot(from - p.position, p.normal), -1e-5f);
          const float d = glm::length(from - sphere.center);
          EXPECT_NEAR(domain.area(), kTwoPi * 0.25f * (1.0f - 0.5f / d), 1e-6f);
        } else {
          EXPECT_EQ(domain.area(), sphere.area);
        }
      }
    }
  }
}

TEST(WhittedAreaLight, CornerFormFactorMatchesDirectIntegration) {
  // The closed form the area-light tests rely on, checked against a midpoint rule for
  // ∫ cosθ cosθ' / (π d²) dA = ∫ c² / (π d⁴) dA over the rectangle, and the tabulated value
  // 0.1385 for a = b = c.
  for (const auto& [a, b, c] : {std::array<double, 3>{1.0, 1.0, 1.0}, {0.5, 1.5, 0.7}}) {
    constexpr int kSteps = 600;
    double sum = 0.0;
    for (int i = 0; i < kSteps; ++i) {
      for (int j = 0; j < kSteps; ++j) {
        const double x = (i + 0.5) * a / kSteps, y = (j + 0.5) * b / kSteps;
        const double d2 = x * x + y * y + c * c;
        sum += c * c / (kPiDouble * d2 * d2);
      }
    }
    EXPECT_NEAR(corner_form_factor(a, b, c), sum * a * b / (kSteps * kSteps), 1e-6);
  }
  EXPECT_NEAR(corner_form_factor(1.0, 1.0, 1.0), 0.13853, 1e-5);
}

TEST(WhittedAreaLight, GridConvergesDeterministically) {
  const SquareLight setup = square_light(1.0f);
  const SceneView view(setup.scene);
  const double expected = setup.irradiance();
  double previous_error = kInfinity;
  for (int side = 1; side <= 32; side *= 2) {
    const double e = estimate_at_origin(view, LightSampling::Grid, side * side, 1);
    // Structured, not random: every seed gives the same estimate.
    EXPECT_EQ(e, estimate_at_origin(view, LightSampling::Grid, side * side, 99));
    const double error = std::fabs(e - expected);
    std::printf("grid %2d×%-2d: relative error %.3g\n", side, side, error / expected);
    EXPECT_LT(error, previous_error) << side << "×" << side;
    previous_error = error;
  }
  EXPECT_LT(previous_error, 1e-3 * expected);
}

// RMSE over kSeeds independent seeds of the estimate at each point count, against the
// unmodified closed form; every mean must be within 4 standard errors of `expected` when
// `expect_unbiased` (the estimator is unbiased at every N).
std::vector<double> rmse_curve(const SquareLight& setup, LightSampling sampling,
                               const std::vector<double>& counts, double expected,
                               bool expect_unbiased) {
  const SceneView view(setup.scene);
  std::vector<double> rmse;
  for (const double n : counts) {
    const ErrorStatistics s =
        error_over_seeds(view, sampling, static_cast<int>(n), expected, kSeeds);
    rmse.push_back(s.rmse);
    if (expect_unbiased) {
      EXPECT_LT(std::fabs(s.mean - expected), 4.0 * s.standard_error) << "N = " << n;
    }
  }
  return rmse;
}

// Mutation check: under a 2% brighter light, the mean of kSeeds estimates from 256 points
// lies more than four standard errors from the true irradiance `expected`.
void expect_brighter_light_detected(LightSampling sampling, double expected) {
  const SquareLight brighter = square_light(1.02f);
  const SceneView brighter_view(brighter.scene);
  const ErrorStatistics b = error_over_seeds(brighter_view, sampling, 256, expected, kSeeds);
  EXPECT_GT(std::fabs(b.mean - expected), 4.0 * b.standard_error);
}

TEST(WhittedAreaLight, RandomIsUnbiasedWithRmseFallingAsInverseSquareRoot) {
  const SquareLight setup = square_light(1.0f);
  const double expected = setup.irradiance();
  std::vector<double> counts;
  for (int n = 1; n <= 256; n *= 2) counts.push_back(n);  // eight doublings
  const std::vector<double> rmse = rmse_curve(setup, LightSampling::Random, counts, expected, true);
  const double slope = log_log_slope(counts, rmse);
  std::printf("random: RMSE slope %.3f, RMSE(1) = %.4g, RMSE(256) = %.4g, E = %.6g\n", slope,
              rmse.front(), rmse.back(), expected);
  EXPECT_NEAR(slope, -0.5, 0.1);

  // Mutation: a 10% brighter light is a bias that does not fall with N, so its RMSE curve
  // flattens out of the band; at N = 256 even a 2% brighter light fails the mean's z-test.
  const std::vector<double> biased =
      rmse_curve(square_light(1.1f), LightSampling::Random, counts, expected, false);
  std::printf("random, 10%% brighter light: RMSE slope %.3f\n", log_log_slope(counts, biased));
  EXPECT_GT(std::fabs(log_log_slope(counts, biased) + 0.5), 0.1);
  expect_brighter_light_detected(LightSampling::Random, expected);
}

TEST(WhittedAreaLight, StratifiedIsUnbiasedAndConvergesFasterThanRandom) {
  const SquareLight setup = square_light(1.0f);
  const double expected = setup.irradiance();
  const std::vector<double> counts = {1, 4, 16, 64, 256};  // k = 1 … 16: four doublings of k
  const std::vector<double> stratified =
      rmse_curve(setup, LightSampling::Stratified, counts, expected, true);
  const std::vector<double> random =
      rmse_curve(setup, LightSampling::Random, counts, expected, true);
  const double stratified_slope = log_log_slope(counts, stratified);
  const double random_slope = log_log_slope(counts, random);
  std::printf("stratified: RMSE slope %.3f (random %.3f), RMSE(256) = %.3g (random %.3g)\n",
              stratified_slope, random_slope, stratified.back(), random.back());
  // Jittered sampling of a smooth 2-D integrand: RMSE ∝ N^−1 against Monte Carlo's N^−1/2.
  EXPECT_LT(stratified_slope, random_slope - 0.3);
  EXPECT_LT(stratified.back(), 0.2 * random.back());

  // Mutation: with a 2% brighter light the stratified curve levels off at the bias and is no
  // longer steeper than Monte Carlo's; the mean's z-test at N = 256 fails too.
  const std::vector<double> biased =
      rmse_curve(square_light(1.02f), LightSampling::Stratified, counts, expected, false);
  std::printf("stratified, 2%% brighter light: RMSE slope %.3f\n", log_log_slope(counts, biased));
  EXPECT_GT(log_log_slope(counts, biased), random_slope - 0.3);
  expect_brighter_light_detected(LightSampling::Stratified, expected);
}

TEST(WhittedAreaLight, RandomAndStratifiedDrawFreshPointsGridDoesNot) {
  const SquareLight setup = square_light(1.0f);
  const SceneView view(setup.scene);
  EXPECT_NE(estimate_at_origin(view, LightSampling::Random, 4, 1),
            estimate_at_origin(view, LightSampling::Random, 4, 2));
  EXPECT_NE(estimate_at_origin(view, LightSampling::Stratified, 4, 1),
            estimate_at_origin(view, LightSampling::Stratified, 4, 2));
  EXPECT_EQ(estimate_at_origin(view, LightSampling::Grid, 4, 1),
            estimate_at_origin(view, LightSampling::Grid, 4, 2));
}

TEST(WhittedAreaLight, OccludedLightGivesZeroWithEveryStrategy) {
  const SquareLight setup = square_light(1.0f, true);
  const SceneView view(setup.scene);
  for (const LightSampling s :
       {LightSampling::Grid, LightSampling::Random, LightSampling::Stratified}) {
    DirectLightCounters counters;
    EXPECT_EQ(estimate_at_origin(view, s, 16, 5, &counters), 0.0);
    EXPECT_EQ(counters.shadow_rays, 32u);  // 16 per triangle of the quad
    EXPECT_EQ(counters.shadow_rays_blocked, 32u);
  }
}

TEST(WhittedAreaLight, LightStraddlingTheTangentPlaneCountsItsUpperPart) {
  // The square light seen from a point whose normal (+x) lies in the light's plane: only the
  // half x > 0 is above the tangent plane. Culling may skip only lights wholly below it.
  // Reference: ∫ L cosθ_q cosθ_p / d² dA over that half by a dense midpoint rule in double.
  const SquareLight setup = square_light(1.0f);
  const SceneView view(setup.scene);
  const double h = setup.side / 2, c = setup.height;
  constexpr int kSteps = 1000;
  double reference = 0.0;
  for (int i = 0; i < kSteps; ++i) {
    for (int j = 0; j < 2 * kSteps; ++j) {
      const double x = (i + 0.5) * h / kSteps, z = -h + (j + 0.5) * h / kSteps;
      const double d2 = x * x + c * c + z * z;
      reference += setup.radiance * (x / std::sqrt(d2)) * (c / std::sqrt(d2)) / d2;
    }
  }
  reference *= (h / kSteps) * (h / kSteps);
  Material diffuse;
  const SurfaceHit hit = surface_point(vec3(0.0f), vec3(1, 0, 0), diffuse);
  const DirectLighting lighting(view, LightSampling::Stratified, 4096);
  Sampler sampler(1, 0, 0);
  DirectLightCounters counters;
  const double estimate = lighting.irradiance(hit, vec3(1, 0, 0), sampler, counters).x;
  EXPECT_NEAR(estimate, reference, 2e-3 * reference);
  EXPECT_EQ(counters.lights_culled, 0u);
  // Turned to face −y, the point has the whole light behind it: both triangles culled.
  DirectLightCounters below;
  const SurfaceHit facing_down = surface_point(vec3(0.0f), vec3(0, -1, 0), diffuse);
  EXPECT_EQ(lighting.irradiance(facing_down, vec3(0, -1, 0), sampler, below), Color(0.0f));
  EXPECT_EQ(below.lights_culled, 2u);
  EXPECT_EQ(below.shadow_rays, 0u);
}

// Sphere light of radius r at distance d, its centre θ from the normal: E = π L sin²α cosθ,
// sin α = r/d, valid while θ + α ≤ π/2 (docs/testing.md, "Sphere-light irradiance"). Tests the
// visible-cap domain.
TEST(WhittedAreaLight, SphereLightMatchesClosedForm) {
  Scene scene;
  const uint32_t m = add_material(scene, MaterialKind::Diffuse, Color(0.5f));
  const float radius = 0.5f, distance = 2.0f, theta = glm::radians(30.0f), radiance = 2.0f;
  Shape sphere = make_sphere(distance * vec3(std::sin(theta), std::cos(theta), 0.0f), radius, m);
  sphere.emission = Color(radiance);
  scene.shapes.push_back(sphere);
  scene.camera = make_camera(vec3(0, -1, -3), vec3(0, 0, 1), 30.0f, 1, 1);
  const SceneView view(scene);
  const double sin_alpha = radius / distance;
  const double expected = kPiDouble * radiance * sin_alpha * sin_alpha * std::cos(theta);
  const ErrorStatistics random = error_over_seeds(view, LightSampling::Random, 16, expected, 400);
  EXPECT_LT(std::fabs(random.mean - expected), 4.0 * random.standard_error);
  EXPECT_NEAR(estimate_at_origin(view, LightSampling::Stratified, 1024, 3), expected,
              2e-3 * expected);
  // Mutation: the cap area must matter; half the radiance is far outside the noise.
  EXPECT_GT(std::fabs(0.5 * random.mean - expected), 4.0 * random.standard_error);
}

TEST(WhittedAreaLight, InsideTwoSidedSphereLightIrradianceIsPiL) {
  // At the centre of a sphere emitting L inwards every direction sees L: E = π L.
  Scene scene;
  const uint32_t m = add_material(scene, MaterialKind::Diffuse, Color(0.5f));
  Shape sphere = make_sphere(vec3(0.0f), 3.0f, m);
  sphere.emission = Color(1.5f);
  sphere.two_sided_emission = true;
  scene.shapes.push_back(sphere);
  scene.camera = make_camera(vec3(0, -1, -3), vec3(0, 0, 1), 30.0f, 1, 1);
  const SceneView view(scene);
  const ErrorStatistics s = error_over_seeds(view, LightSampling::Random, 16, kPiDouble * 1.5, 400);
  EXPECT_LT(std::fabs(s.mean - kPiDouble * 1.5), 4.0 * s.standard_error);
  EXPECT_GT(s.standard_error, 0.0);
}

}  // namespace
}  // namespace gibench
