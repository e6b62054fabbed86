// The Whitted-style ray tracer's optics (algorithms/whitted/; Whitted 1980, "An Improved
// Illumination Model for Shaded Display"): mirror reflection, refraction through a slab,
// total internal reflection, and glass's energy conservation and robustness, against closed
// forms (docs/testing.md, "Optics closed forms").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "algorithms/whitted/specular_branches.h"
#include "algorithms/whitted/whitted_ray_tracer.h"
#include "analytic_scenes.h"
#include "common/camera.h"
#include "common/scene_loader.h"
#include "scene_builders.h"
#include "whitted_fixtures.h"

namespace gibench {
namespace {

using testing::add_material;
using testing::cornell_spheres;
using testing::facing_quad;
using testing::glass_furnace;
using testing::kPiDouble;
using testing::make_camera;
using testing::make_sphere;
using testing::render;
using testing::render_with_stats;
using testing::RenderResult;
using testing::surface_point;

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
// Glass: energy conservation and robustness.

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

// The glass furnace renders exactly 1 here, not only in expectation: Whitted traces both
// Fresnel branches, so nothing about it is random.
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

}  // namespace
}  // namespace gibench
