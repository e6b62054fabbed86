// The Whitted-style ray tracer (algorithms/whitted/; Whitted 1980, "An Improved Illumination
// Model for Shaded Display"; the CPSC 314 lecture's RayTrace, shadows and area lights)
// against closed forms (TESTING.md "Analytic scenes" and "Optics"). Statistical checks are
// each paired with a broken input they must reject.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "algorithms/whitted/specular_branches.h"
#include "algorithms/whitted/whitted_ray_tracer.h"
#include "common/camera.h"
#include "common/input_error.h"
#include "common/scene_loader.h"
#include "scene_builders.h"
#include "statistical_checks.h"

namespace gibench {
namespace {

using testing::add_material;
using testing::make_camera;
using testing::make_quad;
using testing::make_sphere;
using testing::pixel_z_test_pass_fraction;
using testing::render;
using whitted::DirectLightCounters;
using whitted::DirectLighting;
using whitted::LightSampling;

constexpr double kPiDouble = 3.14159265358979323846;

Settings whitted_settings(const std::map<std::string, std::string>& values) {
  return Settings::resolve(WhittedRayTracer::info().settings, values, "whitted");
}

// A scene view with a prepared tracer; the scene must outlive it.
struct PreparedTracer {
  SceneView view;
  WhittedRayTracer tracer;
  PreparedTracer(const Scene& scene, const std::map<std::string, std::string>& values,
                 uint64_t seed = 1)
      : view(scene) {
    tracer.prepare(view, whitted_settings(values), seed);
  }
};

// Renders and returns the film together with the tracer's stats.
struct RenderResult {
  Film film;
  nlohmann::json stats;
};
RenderResult render_with_stats(const Scene& scene, int spp, uint64_t seed,
                               const std::map<std::string, std::string>& values) {
  PreparedTracer prepared(scene, values, seed);
  Film film(scene.camera.width, scene.camera.height);
  prepared.tracer.advance(film, spp);
  return {std::move(film), prepared.tracer.stats()};
}

// A surface point for direct-light estimates without rendering: exact position (zero
// rounding error), one normal for both geometric and shading.
SurfaceHit surface_point(const vec3& position, const vec3& normal, const Material& material) {
  SurfaceHit hit;
  hit.t = 1.0f;
  hit.position = position;
  hit.position_error = vec3(0.0f);
  hit.geometric_normal = glm::normalize(normal);
  hit.shading_normal = hit.geometric_normal;
  hit.material = &material;
  return hit;
}

// Quad centred at `center` spanning ±half_size along two axes perpendicular to `normal`, its
// front side (the emitting one) towards `normal`.
Shape facing_quad(const vec3& center, const vec3& normal, float half_size, uint32_t material) {
  const Frame frame(glm::normalize(normal));
  const vec3 s = frame.s * half_size, t = frame.t * half_size;
  Shape quad = make_quad(center - s - t, center + s - t, center + s + t, center - s + t, material);
  const vec3 front = glm::cross(quad.mesh.positions[1] - quad.mesh.positions[0],
                                quad.mesh.positions[2] - quad.mesh.positions[0]);
  if (glm::dot(front, normal) < 0.0f) std::swap(quad.mesh.positions[1], quad.mesh.positions[3]);
  return quad;
}

// Least-squares slope of log(y) against log(x).
double log_log_slope(const std::vector<double>& x, const std::vector<double>& y) {
  const size_t n = x.size();
  double sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const double lx = std::log(x[i]), ly = std::log(y[i]);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
  }
  const double dn = static_cast<double>(n);
  return (dn * sxy - sx * sy) / (dn * sxx - sx * sx);
}

// ---------------------------------------------------------------------------------------
// Optics: reflection, refraction through a slab, total internal reflection.

TEST(WhittedOptics, MirrorReflectsByTheFormula) {
  // r = d − 2(d·n)n for directions arriving from either side of a tilted mirror.
  Material mirror;
  mirror.kind = MaterialKind::Mirror;
  mirror.albedo = Color(0.9f, 0.7f, 0.5f);
  Sampler sampler(3, 0, 0);
  for (int i = 0; i < 1000; ++i) {
    const vec3 n = glm::normalize(vec3(sampler.next_1d() - 0.5f, 1.0f, sampler.next_1d() - 0.5f));
    const vec3 d = glm::normalize(
        vec3(sampler.next_1d() - 0.5f, sampler.next_1d() - 0.5f, sampler.next_1d() - 0.5f));
    if (std::fabs(glm::dot(d, n)) < 1e-3f) continue;
    const SurfaceHit hit = surface_point(vec3(0.0f), n, mirror);
    const whitted::SpecularBranches branches = whitted::specular_branches(hit, -d);
    ASSERT_TRUE(branches.reflected.has_value());
    EXPECT_FALSE(branches.refracted.has_value());
    const vec3 expected = d - 2.0f * glm::dot(d, n) * n;
    EXPECT_LT(glm::length(branches.reflected->direction - expected), 1e-6f);
    EXPECT_EQ(branches.reflected->weight, mirror.albedo);
    EXPECT_TRUE(branches.reflected->leaves_correct_side);
  }
}

// A small emitter placed where the mirror sends the camera's view, r = d − 2(d·n)n, lights
// the pixel with reflectance × radiance; moved 5° off that direction it leaves it black.
// With `shading_normal`, the mirror is the flat quad y = 0 whose interpolated normals are all
// n: the reflection must follow n, not the geometric normal.
Scene mirror_and_emitter(float emitter_offset_degrees, bool shading_normal = false) {
  Scene scene;
  const uint32_t mirror = add_material(scene, MaterialKind::Mirror, Color(0.8f, 0.6f, 0.4f));
  const uint32_t black = add_material(scene, MaterialKind::Diffuse, Color(0.0f));
  const vec3 n = glm::normalize(vec3(0.15f, 1.0f, -0.1f));
  if (shading_normal) {
    Shape flat = facing_quad(vec3(0.0f), vec3(0, 1, 0), 2.0f, mirror);
    flat.mesh.normals.assign(4, n);
    scene.shapes.push_back(flat);
  } else {
    scene.shapes.push_back(facing_quad(vec3(0.0f), n, 2.0f, mirror));
  }
  const vec3 camera_position(0.3f, 1.5f, -1.2f);
  const vec3 d = glm::normalize(-camera_position);  // the camera looks at the mirror's centre
  vec3 r = d - 2.0f * glm::dot(d, n) * n;
  const vec3 axis = glm::normalize(glm::cross(r, n));
  const float a = glm::radians(emitter_offset_degrees);
  r = r * std::cos(a) + glm::cross(axis, r) * std::sin(a);  // Rodrigues, axis ⊥ r
  Shape emitter = facing_quad(3.0f * r, -r, 0.15f, black);
  emitter.emission = Color(5.0f);
  scene.shapes.push_back(emitter);
  scene.camera = make_camera(camera_position, d, 0.5f, 1, 1);
  return scene;
}

TEST(WhittedRender, MirrorReflectsEmitterIntoPixel) {
  const Film film = render(mirror_and_emitter(0.0f), "whitted", 16, 2);
  const dvec3 value = film.mean(0, 0);
  EXPECT_NEAR(value.x, 4.0, 4e-6);  // 0.8 · 5
  EXPECT_NEAR(value.y, 3.0, 3e-6);
  EXPECT_NEAR(value.z, 2.0, 2e-6);
  // Control: the same emitter 5° away from the reflected direction is not seen.
  EXPECT_EQ(render(mirror_and_emitter(5.0f), "whitted", 16, 2).mean(0, 0), dvec3(0.0));
  // A flat mirror with tilted shading normals reflects about the shading normal.
  EXPECT_NEAR(render(mirror_and_emitter(0.0f, true), "whitted", 16, 2).mean(0, 0).x, 4.0, 4e-6);
  EXPECT_EQ(render(mirror_and_emitter(5.0f, true), "whitted", 16, 2).mean(0, 0), dvec3(0.0));
}

// A glass slab between y = −h and y = 0: two parallel quads, outward normals ±y.
Scene glass_slab(float thickness) {
  Scene scene;
  const uint32_t glass = add_material(scene, MaterialKind::Dielectric, Color(1.0f), 1.5f);
  scene.shapes.push_back(facing_quad(vec3(0.0f), vec3(0, 1, 0), 2.0f, glass));
  scene.shapes.push_back(facing_quad(vec3(0.0f, -thickness, 0.0f), vec3(0, -1, 0), 2.0f, glass));
  scene.camera = make_camera(vec3(0, 1, -3), vec3(0, 0, 1), 30.0f, 1, 1);
  return scene;
}

TEST(WhittedOptics, GlassSlabShiftsRayParallelByClosedForm) {
  const float h = 0.5f;
  const Scene scene = glass_slab(h);
  const SceneView view(scene);
  for (const double degrees : {5.0, 20.0, 35.0, 50.0, 65.0, 80.0}) {
    const double theta = degrees * kPiDouble / 180.0;
    const vec3 d(static_cast<float>(std::sin(theta)), static_cast<float>(-std::cos(theta)), 0.0f);
    // Starting 0.2 above the slab, aimed to enter it near (0.1, 0, 0.2).
    Ray ray;
    ray.origin = vec3(0.1f, 0.0f, 0.2f) - (0.2f / static_cast<float>(std::cos(theta))) * d;
    ray.direction = d;

    SurfaceHit entry;
    ASSERT_TRUE(view.intersect(ray, entry));
    const auto in = whitted::specular_branches(entry, -d);
    ASSERT_TRUE(in.refracted.has_value() && in.refracted->leaves_correct_side) << degrees;
    SurfaceHit exit;
    ASSERT_TRUE(view.intersect(view.spawn_ray(entry, in.refracted->direction), exit));
    EXPECT_NEAR(exit.position.y, -h, 1e-6f);
    const auto out = whitted::specular_branches(exit, -in.refracted->direction);
    ASSERT_TRUE(out.refracted.has_value()) << degrees;
    const vec3 leaving = out.refracted->direction;

    // Parallel to the incident ray, displaced by h sin(θ − θt) / cos θt (Snell: sin θt =
    // sin θ / n).
    EXPECT_LT(glm::length(leaving - d), 2e-6f) << degrees;
    const double theta_t = std::asin(std::sin(theta) / 1.5);
    const double expected = h * std::sin(theta - theta_t) / std::cos(theta_t);
    const vec3 offset = exit.position - ray.origin;
    const double displacement = glm::length(glm::cross(offset, d));
    EXPECT_NEAR(displacement, expected, 5e-6) << degrees;

    // Both interfaces see the same Fresnel reflectance (Stokes), and the η² factors cancel:
    // the transmitted weight through the slab is (1 − F)².
    EXPECT_NEAR(in.fresnel, out.fresnel, 5e-6f) << degrees;
    EXPECT_NEAR(in.refracted->weight.x * out.refracted->weight.x,
                (1.0f - in.fresnel) * (1.0f - in.fresnel), 1e-5f)
        << degrees;
  }
}

TEST(WhittedOptics, TotalInternalReflectionStartsAtCriticalAngle) {
  Material glass;
  glass.kind = MaterialKind::Dielectric;
  glass.ior = 1.5f;
  // Outward normal +y; the ray travels upwards inside the glass, θ from the normal.
  const SurfaceHit hit = surface_point(vec3(0.0f), vec3(0, 1, 0), glass);
  const double critical = std::asin(1.0 / 1.5) * 180.0 / kPiDouble;  // 41.8103°
  EXPECT_NEAR(critical, 41.81, 0.001);
  double first_tir = -1.0;
  for (double degrees = 41.70; degrees <= 41.92; degrees += 0.0002) {
    const double theta = degrees * kPiDouble / 180.0;
    const vec3 travel(static_cast<float>(std::sin(theta)), static_cast<float>(std::cos(theta)),
                      0.0f);
    const auto branches = whitted::specular_branches(hit, -travel);
    ASSERT_TRUE(branches.reflected.has_value());
    if (branches.total_internal_reflection) {
      EXPECT_FALSE(branches.refracted.has_value());
      EXPECT_EQ(branches.reflected->weight, Color(1.0f));
      if (first_tir < 0.0) first_tir = degrees;
    } else {
      ASSERT_LT(first_tir, 0.0) << "refraction again above the critical angle at " << degrees;
      ASSERT_TRUE(branches.refracted.has_value());
      EXPECT_LT(branches.fresnel, 1.0f);
      // Refraction leaves through the surface (upwards).
      EXPECT_GT(branches.refracted->direction.y, 0.0f);
    }
  }
  EXPECT_NEAR(first_tir, critical, 0.001);
  // Entering from outside there is never total internal reflection.
  const auto grazing_entry =
      whitted::specular_branches(hit, glm::normalize(vec3(std::sin(1.55f), std::cos(1.55f), 0.0f)));
  EXPECT_FALSE(grazing_entry.total_internal_reflection);
  EXPECT_TRUE(grazing_entry.refracted.has_value());
}

// ---------------------------------------------------------------------------------------
// Direct light from point lights, and shadows.

struct PlaneSetup {
  Scene scene;
  vec3 light;
  Color intensity;
  float albedo;
};

// Point light of intensity I over a diffuse plane y = 0 of albedo ρ: L = (ρ/π) I cosθ / r².
PlaneSetup point_light_over_plane(float intensity_scale) {
  PlaneSetup s;
  s.albedo = 0.6f;
  s.light = vec3(0.3f, 1.2f, 0.4f);
  s.intensity = Color(2.0f, 3.0f, 4.0f);
  add_material(s.scene, MaterialKind::Diffuse, Color(s.albedo));
  s.scene.shapes.push_back(facing_quad(vec3(0.0f), vec3(0, 1, 0), 100.0f, 0));
  s.scene.point_lights.push_back({s.light, s.intensity * intensity_scale});
  s.scene.camera = make_camera(vec3(0.0f, 2.0f, -2.5f), vec3(0.0f, -2.0f, 2.5f), 50.0f, 24, 24);
  return s;
}

// The closed form at a point of the plane, in double precision.
dvec3 plane_radiance_at(const PlaneSetup& s, const glm::dvec3& p) {
  const glm::dvec3 to_light = glm::dvec3(s.light) - p;
  const double r2 = glm::dot(to_light, to_light);
  const double cos_theta = to_light.y / std::sqrt(r2);
  return (s.albedo / kPiDouble) * glm::dvec3(s.intensity) * cos_theta / r2;
}

// ... at the point where the ray meets the plane y = 0 in exact arithmetic.
dvec3 plane_radiance(const PlaneSetup& s, const Ray& ray) {
  const double t = -static_cast<double>(ray.origin.y) / ray.direction.y;
  return plane_radiance_at(s, glm::dvec3(ray.origin) + t * glm::dvec3(ray.direction));
}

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

// The pixel's expected value: the closed form averaged over its footprint (the camera
// jitters uniformly inside the pixel), by a 16×16 midpoint rule.
dvec3 plane_pixel_expectation(const PlaneSetup& s, const Camera& camera, int x, int y) {
  dvec3 sum(0.0);
  constexpr int kSub = 16;
  for (int j = 0; j < kSub; ++j)
    for (int i = 0; i < kSub; ++i)
      sum += plane_radiance(s, camera.generate_ray(static_cast<float>(x) + (i + 0.5f) / kSub,
                                                   static_cast<float>(y) + (j + 0.5f) / kSub));
  return sum / double(kSub * kSub);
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
  // TESTING.md's sampler edges: u = 0 and u = 1 − 2^−24 in each coordinate.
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
  const SquareLight brighter = square_light(1.02f);
  const SceneView brighter_view(brighter.scene);
  const ErrorStatistics b =
      error_over_seeds(brighter_view, LightSampling::Random, 256, expected, kSeeds);
  EXPECT_GT(std::fabs(b.mean - expected), 4.0 * b.standard_error);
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
  const SquareLight brighter = square_light(1.02f);
  const SceneView brighter_view(brighter.scene);
  const ErrorStatistics b =
      error_over_seeds(brighter_view, LightSampling::Stratified, 256, expected, kSeeds);
  EXPECT_GT(std::fabs(b.mean - expected), 4.0 * b.standard_error);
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
// sin α = r/d, valid while θ + α ≤ π/2 (TESTING.md). Tests the visible-cap domain.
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

// ---------------------------------------------------------------------------------------
// Glass: energy conservation and robustness.

// A non-absorbing glass sphere under a uniform background of radiance 1 renders exactly 1:
// both Fresnel branches are traced, so nothing is random about it.
Scene glass_furnace(MaterialKind kind, float albedo) {
  Scene scene;
  add_material(scene, kind, Color(albedo), 1.5f);
  scene.shapes.push_back(make_sphere(vec3(0.0f), 1.0f, 0));
  scene.background = Color(1.0f);
  scene.camera = make_camera(vec3(0.0f, 0.0f, -3.0f), vec3(0.0f, 0.0f, 1.0f), 45.0f, 16, 16);
  return scene;
}

const std::map<std::string, std::string> kUntruncated = {{"max_depth", "1000"},
                                                         {"min_contribution", "1e-7"}};

// Largest |pixel mean − 1| over the film, any channel.
double largest_deviation_from_one(const Film& film) {
  double worst = 0.0;
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x)
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::fabs(film.mean(x, y)[c] - 1.0));
  return worst;
}

TEST(WhittedGlass, DielectricFurnaceIsOne) {
  const Film film =
      render(glass_furnace(MaterialKind::Dielectric, 1.0f), "whitted", 8, 5, kUntruncated);
  EXPECT_EQ(film.total_nonfinite_samples(), 0u);
  const double worst = largest_deviation_from_one(film);
  std::printf("dielectric furnace: largest |pixel - 1| = %.3g\n", worst);
  EXPECT_LT(worst, 1e-5);
  // Mutation: a 97% mirror sphere is not energy-conserving and must fail.
  EXPECT_GT(largest_deviation_from_one(
                render(glass_furnace(MaterialKind::Mirror, 0.97f), "whitted", 8, 5, kUntruncated)),
            1e-2);
}

TEST(WhittedGlass, RadianceInsideGlassIsEtaSquaredTimesOutside) {
  // Camera at the centre of a glass sphere (n = 1.5) under a uniform background of 1: every
  // ray meets the surface at normal incidence, L = (1 − F) η² + F L, so L = η² = 2.25 (the n²
  // law of radiance, Veach 1997 §5.2). Without the 1/η² scaling of refracted rays it would
  // be 1, and the glass furnaces seen from outside could not tell: the factors cancel there.
  Scene scene = glass_furnace(MaterialKind::Dielectric, 1.0f);
  scene.shapes[0].sphere.radius = 10.0f;
  scene.camera = make_camera(vec3(0.0f), vec3(0.0f, 0.3f, 1.0f), 60.0f, 4, 4);
  const Film film = render(scene, "whitted", 4, 2, kUntruncated);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x)
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(film.mean(x, y)[c], 2.25, 2e-5);
}

TEST(WhittedRender, AmbientTermIsAmbientTimesAlbedo) {
  // No lights: a diffuse plane shows exactly ambient · ρ, the documented stand-in.
  Scene scene;
  add_material(scene, MaterialKind::Diffuse, Color(0.2f, 0.4f, 0.6f));
  scene.shapes.push_back(facing_quad(vec3(0.0f), vec3(0, 1, 0), 10.0f, 0));
  scene.camera = make_camera(vec3(0, 1, 0), vec3(0, -1, 0.3f), 30.0f, 2, 2);
  const Film film = render(scene, "whitted", 2, 1, {{"ambient", "0.25"}});
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 2; ++x) {
      EXPECT_NEAR(film.mean(x, y).x, 0.05, 1e-7);
      EXPECT_NEAR(film.mean(x, y).y, 0.10, 1e-7);
      EXPECT_NEAR(film.mean(x, y).z, 0.15, 1e-7);
    }
  EXPECT_EQ(render(scene, "whitted", 2, 1).mean(0, 0), dvec3(0.0));  // default 0
}

Scene cornell_spheres(int resolution) {
  Scene scene = load_scene(std::string(GIBENCH_SCENES_DIR) + "/cornell-spheres.json");
  scene.camera.width = resolution;
  scene.camera.height = resolution;
  return scene;
}

// cornell-spheres at its own scale (radius-100 spheres, hundreds of units from the origin)
// turned into an ambient furnace: every diffuse albedo 1, no emission, ambient 1 and a
// background of 1. Every branch of every ray tree then ends in radiance 1 and the mirror (1)
// and glass conserve energy, so the image is exactly 1. A refracted ray that re-hit the
// surface it left (a broken spawn offset) would apply an extra Fresnel split and 1/η², or run
// into max_depth, and show as a pixel below 1.
Scene ambient_furnace(Scene scene, float mirror_reflectance) {
  for (Material& m : scene.materials) {
    if (m.kind == MaterialKind::Diffuse) m.albedo = Color(1.0f);
    if (m.kind == MaterialKind::Mirror) m.albedo = Color(mirror_reflectance);
  }
  for (Shape& shape : scene.shapes) shape.emission = Color(0.0f);
  scene.background = Color(1.0f);
  return scene;
}

TEST(WhittedGlass, CornellSpheresGlassHasNoSelfIntersections) {
  const Scene scene = ambient_furnace(cornell_spheres(64), 1.0f);
  std::map<std::string, std::string> settings = kUntruncated;
  settings["ambient"] = "1";
  const RenderResult result = render_with_stats(scene, 4, 7, settings);
  EXPECT_EQ(result.film.total_nonfinite_samples(), 0u);

  // Pixels whose footprint lies wholly on the glass sphere: their corners all hit it.
  const SceneView view(scene);
  const Camera camera(scene.camera);
  int glass_pixels = 0;
  double worst_glass = 0.0;
  for (int y = 0; y < camera.height(); ++y) {
    for (int x = 0; x < camera.width(); ++x) {
      bool on_glass = true;
      for (const vec2 corner : {vec2(0, 0), vec2(1, 0), vec2(0, 1), vec2(1, 1)}) {
        SurfaceHit hit;
        const Ray ray = camera.generate_ray(static_cast<float>(x) + std::min(corner.x, 0.999f),
                                            static_cast<float>(y) + std::min(corner.y, 0.999f));
        on_glass =
            on_glass && view.intersect(ray, hit) && hit.material->kind == MaterialKind::Dielectric;
      }
      if (!on_glass) continue;
      ++glass_pixels;
      for (int c = 0; c < 3; ++c)
        worst_glass = std::max(worst_glass, std::fabs(result.film.mean(x, y)[c] - 1.0));
    }
  }
  std::printf(
      "cornell-spheres ambient furnace: %d glass pixels, largest |pixel - 1| = %.3g "
      "(whole image %.3g)\n",
      glass_pixels, worst_glass, largest_deviation_from_one(result.film));
  EXPECT_GT(glass_pixels, 150);  // the sphere covers ~7% of the image
  EXPECT_LT(worst_glass, 1e-5);
  EXPECT_LT(largest_deviation_from_one(result.film), 1e-5);
  EXPECT_GT(result.stats["refracted_rays"].get<uint64_t>(), 0u);

  // Mutation: a 97% mirror sphere in the same room must fail the same check.
  const RenderResult lossy =
      render_with_stats(ambient_furnace(cornell_spheres(64), 0.97f), 4, 7, settings);
  EXPECT_GT(largest_deviation_from_one(lossy.film), 1e-2);
}

TEST(WhittedGlass, CornellSpheresRendersWithoutNonFiniteSamples) {
  const RenderResult result = render_with_stats(cornell_spheres(64), 4, 3, {});
  EXPECT_EQ(result.film.total_nonfinite_samples(), 0u);
  EXPECT_EQ(result.film.total_samples(), 64u * 64u * 4u);
  EXPECT_GT(result.stats["refracted_rays"].get<uint64_t>(), 0u);
  EXPECT_GT(result.stats["shadow_rays"].get<uint64_t>(), 0u);
}

// ---------------------------------------------------------------------------------------
// Termination criteria and their counters.

// Camera between two parallel mirrors of reflectance ρ facing each other, looking along their
// normal: every bounce multiplies the weight by ρ and the ray never escapes.
Scene mirror_corridor(bool second_mirror) {
  Scene scene;
  const uint32_t mirror = add_material(scene, MaterialKind::Mirror, Color(0.5f));
  scene.shapes.push_back(facing_quad(vec3(0, 0, 1), vec3(0, 0, -1), 5.0f, mirror));
  if (second_mirror)
    scene.shapes.push_back(facing_quad(vec3(0, 0, -1), vec3(0, 0, 1), 5.0f, mirror));
  scene.background = Color(1.0f);
  scene.camera = make_camera(vec3(0.0f), vec3(0, 0, 1), 1.0f, 2, 2);
  return scene;
}

uint64_t ended(const nlohmann::json& stats, const char* reason) {
  return stats["rays_ended"][reason].get<uint64_t>();
}

TEST(WhittedTermination, MinContributionStopsTheMirrorCorridor) {
  // Weights 0.5, 0.25, 0.125 reach min_contribution 0.1; the fourth reflection (0.0625) is
  // not traced.
  const RenderResult r =
      render_with_stats(mirror_corridor(true), 3, 1, {{"min_contribution", "0.1"}});
  const uint64_t samples = 2 * 2 * 3;
  EXPECT_EQ(r.stats["camera_rays"], samples);
  EXPECT_EQ(r.stats["reflected_rays"], 3 * samples);
  EXPECT_EQ(r.stats["rays_continued"], 4 * samples);
  EXPECT_EQ(ended(r.stats, "below_min_contribution"), samples);
  EXPECT_EQ(ended(r.stats, "max_depth"), 0u);
  EXPECT_EQ(ended(r.stats, "escaped"), 0u);
  EXPECT_EQ(r.film.mean(0, 0), dvec3(0.0));  // never reaches the background
}

TEST(WhittedTermination, MaxDepthStopsTheMirrorCorridor) {
  const RenderResult r = render_with_stats(mirror_corridor(true), 3, 1,
                                           {{"max_depth", "2"}, {"min_contribution", "0"}});
  const uint64_t samples = 2 * 2 * 3;
  EXPECT_EQ(r.stats["reflected_rays"], 2 * samples);
  EXPECT_EQ(ended(r.stats, "max_depth"), samples);
  EXPECT_EQ(ended(r.stats, "below_min_contribution"), 0u);
  // max_depth 0 traces camera rays only.
  const RenderResult zero = render_with_stats(mirror_corridor(true), 1, 1, {{"max_depth", "0"}});
  EXPECT_EQ(zero.stats["rays_traced"], zero.stats["camera_rays"]);
  EXPECT_EQ(ended(zero.stats, "max_depth"), 4u);
}

TEST(WhittedTermination, NoIntersectionEndsWithTheBackground) {
  // One mirror: the reflected ray escapes and brings back ρ · background = 0.5 exactly.
  const RenderResult r = render_with_stats(mirror_corridor(false), 2, 1, {});
  EXPECT_EQ(ended(r.stats, "escaped"), 2u * 2u * 2u);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 2; ++x) EXPECT_EQ(r.film.mean(x, y), dvec3(0.5));
}

// Every traced ray ends at the background or a diffuse surface or continues from a specular
// one; every proposed secondary ray is traced or stopped by exactly one criterion.
void expect_counters_add_up(const nlohmann::json& s) {
  const uint64_t traced = s["rays_traced"];
  EXPECT_EQ(traced, s["camera_rays"].get<uint64_t>() + s["reflected_rays"].get<uint64_t>() +
                        s["refracted_rays"].get<uint64_t>());
  EXPECT_EQ(traced, ended(s, "escaped") + ended(s, "diffuse_surface") +
                        s["rays_continued"].get<uint64_t>());
  EXPECT_EQ(s["secondary_rays_proposed"].get<uint64_t>(),
            s["reflected_rays"].get<uint64_t>() + s["refracted_rays"].get<uint64_t>() +
                ended(s, "below_min_contribution") + ended(s, "max_depth") +
                ended(s, "below_surface"));
  EXPECT_EQ(s["rays_cast"].get<uint64_t>(), traced + s["shadow_rays"].get<uint64_t>());
}

TEST(WhittedTermination, CountersAddUpToRaysTraced) {
  // max_depth 3 and min_contribution 0.05 both cut branches in cornell-spheres (glass inside
  // reflections, mirror–glass inter-reflections); background escapes through the open front.
  const RenderResult r = render_with_stats(cornell_spheres(32), 2, 1,
                                           {{"max_depth", "3"}, {"min_contribution", "0.05"}});
  expect_counters_add_up(r.stats);
  for (const char* reason : {"escaped", "diffuse_surface", "below_min_contribution", "max_depth"})
    EXPECT_GT(ended(r.stats, reason), 0u) << reason;
  for (const auto& setting :
       std::vector<std::map<std::string, std::string>>{{}, {{"min_contribution", "0.1"}}})
    expect_counters_add_up(render_with_stats(mirror_corridor(true), 2, 1, setting).stats);
}

TEST(WhittedTermination, EveryShippedSceneRendersCleanly) {
  // Instances (torus-instances), shading normals, spheres and meshes: finite samples and
  // consistent counters for each light-sampling rule.
  for (const char* name : {"cornell-box", "cornell-spheres", "furnace", "torus-instances"}) {
    Scene scene = load_scene(std::string(GIBENCH_SCENES_DIR) + "/" + name + ".json");
    scene.camera.width = scene.camera.height = 16;
    for (const char* sampling : {"grid", "random", "stratified"}) {
      const RenderResult r = render_with_stats(scene, 2, 1, {{"light_sampling", sampling}});
      EXPECT_EQ(r.film.total_nonfinite_samples(), 0u) << name << " " << sampling;
      EXPECT_GT(r.stats["rays_cast"].get<uint64_t>(), r.stats["camera_rays"].get<uint64_t>())
          << name;
      expect_counters_add_up(r.stats);
    }
  }
}

TEST(WhittedTermination, NoRefractionWorkWithoutDielectrics) {
  Scene scene = load_scene(std::string(GIBENCH_SCENES_DIR) + "/cornell-box.json");
  scene.camera.width = scene.camera.height = 16;
  const RenderResult r = render_with_stats(scene, 1, 1, {});
  EXPECT_EQ(r.stats["refracted_rays"], 0u);
  EXPECT_EQ(r.stats["secondary_rays_proposed"], 0u);
  EXPECT_GT(r.stats["shadow_rays"].get<uint64_t>(), 0u);
}

// ---------------------------------------------------------------------------------------
// Determinism, progressive passes and settings.

TEST(WhittedDeterminism, SameImageForOneAndTwoThreads) {
  const Scene scene = cornell_spheres(32);
  for (const char* sampling : {"random", "stratified"}) {
    const std::map<std::string, std::string> s = {{"light_sampling", sampling}};
    const Film one = render(scene, "whitted", 3, 11, s, 1);
    const Film two = render(scene, "whitted", 3, 11, s, 2);
    for (int y = 0; y < one.height(); ++y)
      for (int x = 0; x < one.width(); ++x)
        for (int c = 0; c < 3; ++c) {
          ASSERT_EQ(one.pixel(x, y).sum[c], two.pixel(x, y).sum[c]) << x << "," << y;
          ASSERT_EQ(one.pixel(x, y).sum_of_squares[c], two.pixel(x, y).sum_of_squares[c]);
        }
    const Film other = render(scene, "whitted", 3, 12, s, 2);
    bool differs = false;
    for (int y = 0; y < one.height() && !differs; ++y)
      for (int x = 0; x < one.width() && !differs; ++x)
        differs = one.pixel(x, y).sum[0] != other.pixel(x, y).sum[0];
    EXPECT_TRUE(differs) << sampling;
  }
}

TEST(WhittedDeterminism, ProgressiveAdvancesEqualOneBigAdvance) {
  const Scene scene = cornell_spheres(16);
  PreparedTracer split(scene, {}, 9);
  Film film(16, 16);
  split.tracer.advance(film, 2);
  split.tracer.advance(film, 3);
  const Film whole = render(scene, "whitted", 5, 9);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) ASSERT_EQ(film.pixel(x, y).sum[1], whole.pixel(x, y).sum[1]);
  EXPECT_EQ(split.tracer.stats()["samples_per_pixel"], 5);
}

TEST(WhittedSettings, UnknownSettingIsAnErrorNamingIt) {
  try {
    whitted_settings({{"light_sample", "4"}});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("light_sample"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("did you mean 'light_samples'"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(whitted_settings({{"light_sampling", "jittered"}}), InputError);
  EXPECT_THROW(whitted_settings({{"min_contribution", "-0.1"}}), InputError);
  EXPECT_THROW(whitted_settings({{"ambient", "-1"}}), InputError);
}

TEST(WhittedSettings, NonSquareLightSamplesIsAnErrorForGridAndStratified) {
  const Scene scene = cornell_spheres(8);
  for (const char* sampling : {"grid", "stratified"}) {
    try {
      PreparedTracer prepared(scene, {{"light_sampling", sampling}, {"light_samples", "5"}});
      FAIL() << sampling << ": no error";
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), "light_samples") << e.what();
      EXPECT_NE(std::string(e.what()).find("perfect square"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("nearest: 4 or 9"), std::string::npos) << e.what();
    }
  }
  // Random sampling takes any count.
  PreparedTracer random(scene, {{"light_sampling", "random"}, {"light_samples", "5"}});
  EXPECT_EQ(random.tracer.direct_lighting().samples_per_emitter(), 5);
}

TEST(WhittedSettings, DeclaresFeaturesOfTheClassicScenes) {
  const AlgorithmInfo info = WhittedRayTracer::info();
  EXPECT_EQ(find_algorithm("whitted").info().name, "whitted");  // registered
  // The classic Whitted scene: a point light and glass (delta-light caustics, not modelled
  // but measured as bias) — and every shipped scene.
  EXPECT_TRUE(info.supported.has(Feature::DeltaLightCaustics));
  for (const char* name : {"cornell-box", "cornell-spheres", "furnace", "torus-instances"}) {
    const Scene scene = load_scene(std::string(GIBENCH_SCENES_DIR) + "/" + name + ".json");
    EXPECT_TRUE(required_features(scene).missing_from(info.supported).empty()) << name;
  }
}

}  // namespace
}  // namespace gibench
