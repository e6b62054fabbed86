// Photon mapping (algorithms/photon/: `photon`, Jensen 2001; `sppm`, Hachisuka & Jensen
// 2009) against closed forms and against the path tracer. Each statistical check is paired
// with a deliberately broken input that it must reject.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "algorithms/photon/photon.h"
#include "algorithms/photon/photon_emission.h"
#include "algorithms/photon/photon_map.h"
#include "algorithms/photon/photon_tracer.h"
#include "algorithms/photon/visible_point.h"
#include "analytic_scenes.h"
#include "common/direct_light.h"
#include "common/lights.h"
#include "common/sampling.h"
#include "common/scene_loader.h"
#include "scene_builders.h"
#include "statistical_checks.h"

namespace gibench {
namespace {

using testing::add_material;
using testing::critical_z;
using testing::furnace;
using testing::make_camera;
using testing::make_quad;
using testing::make_sphere;
using testing::make_triangle;
using testing::render;

constexpr double kPiDouble = 3.14159265358979323846;

// Mean and standard error of a list of independent estimates.
struct MeanAndError {
  double mean = 0.0, standard_error = 0.0;
};
MeanAndError mean_and_error(const std::vector<double>& values) {
  double sum = 0.0, sum_sq = 0.0;
  for (double v : values) sum += v;
  const double n = static_cast<double>(values.size());
  const double mean = sum / n;
  for (double v : values) sum_sq += (v - mean) * (v - mean);
  return {mean, std::sqrt(sum_sq / (n - 1.0) / n)};
}

// A large diffuse floor at y = 0, front side up.
Shape floor_quad(float half_size, uint32_t material) {
  const float e = half_size;
  return make_quad(vec3(-e, 0, -e), vec3(-e, 0, e), vec3(e, 0, e), vec3(e, 0, -e), material);
}

// The surface hit of a vertical ray onto the floor at (x, z), from above or below.
SurfaceHit floor_hit(const SceneView& view, float x, float z, bool from_above) {
  Ray ray;
  ray.origin = vec3(x, from_above ? 1e-2f : -1e-2f, z);
  ray.direction = vec3(0.0f, from_above ? -1.0f : 1.0f, 0.0f);
  SurfaceHit hit;
  EXPECT_TRUE(view.intersect(ray, hit));
  return hit;
}

TEST(Photon, RecordIsCompactAndDirectionsSurviveEncoding) {
  EXPECT_LE(sizeof(Photon), 32u);
  Sampler sampler(1, 2, 3);
  double worst_degrees = 0.0;
  for (int i = 0; i < 100000; ++i) {
    const vec3 d = sampling::uniform_sphere(sampler.next_2d());
    uint16_t code[2];
    encode_octahedral(d, code);
    const glm::dvec3 a(decode_octahedral(code)), b(d);
    // The angle from atan2(|a × b|, a · b): accurate for tiny angles, unlike acos.
    const double angle = std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
    worst_degrees = std::max(worst_degrees, angle * 180.0 / kPiDouble);
  }
  EXPECT_LT(worst_degrees, 0.01);
  EXPECT_GT(worst_degrees, 0.0);  // it is a lossy code: the test measures something
  for (const vec3 axis : {vec3(0, 0, 1), vec3(0, 0, -1), vec3(1, 0, 0), vec3(0, -1, 0)}) {
    uint16_t code[2];
    encode_octahedral(axis, code);
    EXPECT_GT(glm::dot(decode_octahedral(code), axis), 0.9999f);
  }
}

// Every kind of light in one scene: one-sided quad, two-sided triangle, sphere emitter,
// point light, directional light.
Scene all_lights_scene() {
  Scene scene;
  const uint32_t white = add_material(scene, MaterialKind::Diffuse, Color(0.5f));
  scene.shapes.push_back(floor_quad(3.0f, white));
  Shape quad = make_quad(vec3(-0.5f, 2, -0.5f), vec3(0.5f, 2, -0.5f), vec3(0.5f, 2, 0.5f),
                         vec3(-0.5f, 2, 0.5f), white);
  quad.emission = Color(1.0f, 2.0f, 3.0f);
  scene.shapes.push_back(quad);
  Shape triangle = make_triangle(vec3(1, 1, 0), vec3(2, 1, 0), vec3(1, 2, 0), white);
  triangle.emission = Color(0.5f);
  triangle.two_sided_emission = true;
  scene.shapes.push_back(triangle);
  Shape ball = make_sphere(vec3(-1.5f, 1, 0), 0.3f, white);
  ball.emission = Color(1.0f);
  scene.shapes.push_back(ball);
  scene.point_lights.push_back({vec3(0, 1, 1), Color(1.0f, 1.0f, 2.0f)});
  scene.directional_lights.push_back({glm::normalize(vec3(0.3f, -1.0f, 0.2f)), Color(0.2f)});
  scene.camera = make_camera(vec3(0, 1, -5), vec3(0, 0, 1), 40.0f, 8, 8);
  return scene;
}

TEST(PhotonEmission, PhotonPowersSumToEachLightsPower) {
  const Scene scene = all_lights_scene();
  const SceneView view(scene);
  const uint64_t requested = 100000;
  const PhotonSource source(view, requested);
  ASSERT_EQ(source.light_count(), 2u + 1u + 1u + 1u + 1u);  // the quad is two triangles

  // The lights' powers against closed forms: π A L (twice when two-sided), 4π I, π R² E.
  const double r_bounds = view.bounds_radius();
  const dvec3 expected_total =
      kPiDouble * 1.0 * dvec3(1, 2, 3) + 2.0 * kPiDouble * 0.5 * dvec3(0.5) +
      kPiDouble * (4.0 * kPiDouble * 0.09) * dvec3(1.0) + 4.0 * kPiDouble * dvec3(1, 1, 2) +
      kPiDouble * r_bounds * r_bounds * dvec3(0.2);
  dvec3 total(0.0), total_mean_power(0.0);
  uint64_t photons = 0;
  for (size_t l = 0; l < source.light_count(); ++l) {
    SCOPED_TRACE(l);
    // Sum of the emitted photons' powers equals the light's power.
    dvec3 sum(0.0);
    const uint64_t first = photons;
    photons += source.photons_of_light(l);
    for (uint64_t i = first; i < photons; ++i) {
      ASSERT_EQ(source.light_of_photon(i), l);
      Sampler sampler(5, i, 0, 1);
      EmittedPhoton emitted;
      ASSERT_TRUE(source.emit(i, sampler, emitted));
      sum += dvec3(emitted.power);
    }
    const dvec3 power(source.light_power(l));
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(sum[c], power[c], 1e-5 * power[c]);
    total += power;
    // Photons are shared out in proportion to power (mean over channels), within rounding.
    const double share = (power.x + power.y + power.z) / 3.0;
    total_mean_power += dvec3(share);
    EXPECT_GE(source.photons_of_light(l), 1u);
  }
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(total[c], expected_total[c], 1e-5 * expected_total[c]);
  EXPECT_NEAR(static_cast<double>(source.photon_count()), static_cast<double>(requested),
              static_cast<double>(source.light_count()));
  for (size_t l = 0; l < source.light_count(); ++l) {
    const dvec3 p(source.light_power(l));
    const double expected_photons = requested * ((p.x + p.y + p.z) / 3.0) / total_mean_power.x;
    EXPECT_NEAR(static_cast<double>(source.photons_of_light(l)), expected_photons, 1.0);
  }
}

TEST(PhotonEmission, AreaLightsEmitCosineDistributedFromTheirSurface) {
  const Scene scene = all_lights_scene();
  const SceneView view(scene);
  const PhotonSource source(view, 200000);
  // Light 0 is the first triangle of the one-sided quad at y = 2, which faces down.
  const vec3 normal = view.emitters()[0].normal;
  ASSERT_NEAR(normal.y, -1.0f, 1e-6f);
  std::vector<double> cosines;
  for (uint64_t i = 0; i < source.photons_of_light(0); ++i) {
    Sampler sampler(9, i, 0, 1);
    EmittedPhoton emitted;
    ASSERT_TRUE(source.emit(i, sampler, emitted));
    ASSERT_NEAR(emitted.ray.origin.y, 2.0f, 1e-4f);
    const float cos_theta = glm::dot(emitted.ray.direction, normal);
    ASSERT_GT(cos_theta, 0.0f);  // one-sided: front only
    cosines.push_back(cos_theta);
  }
  // Cosine-distributed: E[cos θ] = 2/3 (uniform over the hemisphere would give 1/2).
  const MeanAndError m = mean_and_error(cosines);
  EXPECT_LT(std::fabs(m.mean - 2.0 / 3.0) / m.standard_error, critical_z(0.01, 1));
}

// A square diffuse plate lit by a directional light at 60° from its normal: the irradiance
// is E0 cos 60° = E0 / 2 everywhere on it.
Scene lit_plate(float irradiance_scale) {
  Scene scene;
  add_material(scene, MaterialKind::Diffuse, Color(0.6f));
  scene.shapes.push_back(floor_quad(1.0f, 0));
  const float theta = glm::radians(60.0f);
  scene.directional_lights.push_back(
      {vec3(std::sin(theta), -std::cos(theta), 0.0f), Color(1.0f, 2.0f, 0.5f) * irradiance_scale});
  scene.camera = make_camera(vec3(0, 2, -2), vec3(0, -1, 1), 40.0f, 8, 8);
  return scene;
}

struct PlateMeasurement {
  std::vector<double> fixed_radius[3];  // irradiance from photon counts in disjoint discs
  std::vector<double> knn[3];           // radiance estimates (k nearest, box filter)
  std::vector<double> knn_cone[3];      // the same with the cone filter
};

PlateMeasurement measure_plate(const Scene& scene) {
  const SceneView view(scene);
  const PhotonSource source(view, 1000000);
  TracedPhotons traced = trace_photons(view, source, {PhotonStorage::Global, 0, 17, 0, 1});
  const PhotonMap map(std::move(traced.photons));
  PlateMeasurement out;
  const float radius = 0.12f;
  NearestScratch scratch;
  for (int i = -2; i <= 2; ++i) {
    for (int j = -2; j <= 2; ++j) {
      const vec3 centre(0.3f * static_cast<float>(i), 0.0f, 0.3f * static_cast<float>(j));
      dvec3 flux(0.0);
      map.for_each_within(centre, radius,
                          [&](const Photon& photon, float) { flux += dvec3(photon.flux()); });
      const SurfaceHit hit = floor_hit(view, centre.x, centre.z, true);
      EstimateSettings box{400, 0.5f, PhotonFilter::Box, kAllPhotonPaths};
      EstimateSettings cone{400, 0.5f, PhotonFilter::Cone, kAllPhotonPaths};
      const Color box_l = map.radiance_estimate(hit, vec3(0, 1, 0), box, scratch);
      const Color cone_l = map.radiance_estimate(hit, vec3(0, 1, 0), cone, scratch);
      for (int c = 0; c < 3; ++c) {
        out.fixed_radius[c].push_back(flux[c] / (kPiDouble * radius * radius));
        out.knn[c].push_back(box_l[c]);
        out.knn_cone[c].push_back(cone_l[c]);
      }
    }
  }
  return out;
}

TEST(PhotonMap, UniformlyLitPlateGivesTheIrradianceOnce) {
  const dvec3 e0(1.0, 2.0, 0.5);
  const dvec3 irradiance = e0 * 0.5;                      // E0 cos 60°
  const dvec3 radiance = irradiance * (0.6 / kPiDouble);  // (ρ/π) E
  const double z_limit = critical_z(0.01, 9);
  const PlateMeasurement m = measure_plate(lit_plate(1.0f));
  for (int c = 0; c < 3; ++c) {
    const MeanAndError e = mean_and_error(m.fixed_radius[c]);
    EXPECT_LT(std::fabs(e.mean - irradiance[c]) / e.standard_error, z_limit)
        << "irradiance " << e.mean << " ± " << e.standard_error << ", expected " << irradiance[c];
    // The k-nearest estimate (photon_map.h) with both kernels: f · E, the cosine once.
    const MeanAndError box = mean_and_error(m.knn[c]);
    EXPECT_LT(std::fabs(box.mean - radiance[c]) / box.standard_error, z_limit)
        << "box " << box.mean << " ± " << box.standard_error << ", expected " << radiance[c];
    const MeanAndError cone = mean_and_error(m.knn_cone[c]);
    EXPECT_LT(std::fabs(cone.mean - radiance[c]) / cone.standard_error, z_limit)
        << "cone " << cone.mean << " ± " << cone.standard_error << ", expected " << radiance[c];
  }
  // Mutation: a light 3% too dark must be rejected against the same closed form.
  const PlateMeasurement dark = measure_plate(lit_plate(0.97f));
  const MeanAndError e = mean_and_error(dark.fixed_radius[1]);
  EXPECT_GT(std::fabs(e.mean - irradiance[1]) / e.standard_error, z_limit)
      << "a 3% power error went unnoticed: " << e.mean << " ± " << e.standard_error;
}

// A point light of intensity I at height 1 over a diffuse floor (or under it).
Scene point_over_floor(float light_height) {
  Scene scene;
  add_material(scene, MaterialKind::Diffuse, Color(0.6f));
  scene.shapes.push_back(floor_quad(3.0f, 0));
  scene.point_lights.push_back({vec3(0.0f, light_height, 0.0f), Color(3.0f)});
  scene.camera = make_camera(vec3(0, 2, -2), vec3(0, -1, 1), 60.0f, 8, 8);
  return scene;
}

TEST(PhotonMap, DirectEstimateMatchesNextEventEstimation) {
  // The photon-map estimate of direct light against next-event estimation, exact for one
  // point light: (ρ/π) I cos θ / r². Points up to θ = 60°, where applying the cosine a second
  // time would lose half the light.
  const Scene scene = point_over_floor(1.0f);
  const SceneView view(scene);
  const LightSampler lights(view);
  const PhotonSource source(view, 400000);
  TracedPhotons traced = trace_photons(view, source, {PhotonStorage::Global, 0, 3, 0, 1});
  const PhotonMap map(std::move(traced.photons));
  NearestScratch scratch;
  const EstimateSettings settings{200, 1.0f, PhotonFilter::Box,
                                  photon_path_bit(PhotonPath::Direct)};
  std::vector<double> ratio, ratio_if_cosine_twice;
  for (int i = 0; i < 32; ++i) {
    // Points on a spiral out to a horizontal distance of tan 60° ≈ 1.73.
    const float distance = 1.7f * std::sqrt((static_cast<float>(i) + 0.5f) / 32.0f);
    const float angle = 2.4f * static_cast<float>(i);
    const SurfaceHit hit =
        floor_hit(view, distance * std::cos(angle), distance * std::sin(angle), true);
    Sampler sampler(1, static_cast<uint64_t>(i), 0);
    uint64_t shadow_rays = 0;
    const vec3 wo(0, 1, 0);
    const double nee = sample_direct_light(view, lights, hit, wo, sampler, shadow_rays).g;
    const double photons = map.radiance_estimate(hit, wo, settings, scratch).g;
    const double cos_theta = 1.0 / std::sqrt(1.0 + static_cast<double>(distance * distance));
    ratio.push_back(photons / nee);
    ratio_if_cosine_twice.push_back(photons * cos_theta / nee);
  }
  const double z_limit = critical_z(0.01, 2);
  const MeanAndError m = mean_and_error(ratio);
  EXPECT_LT(std::fabs(m.mean - 1.0) / m.standard_error, z_limit)
      << "photon / NEE = " << m.mean << " ± " << m.standard_error;
  // Mutation: an estimate that applied cos θ again must be rejected.
  const MeanAndError twice = mean_and_error(ratio_if_cosine_twice);
  EXPECT_GT(std::fabs(twice.mean - 1.0) / twice.standard_error, z_limit);
}

TEST(PhotonMap, PhotonsFromTheBackSideAreNotCounted) {
  // The light is under the floor: photons land on its underside only.
  const Scene scene = point_over_floor(-1.0f);
  const SceneView view(scene);
  const PhotonSource source(view, 50000);
  TracedPhotons traced = trace_photons(view, source, {PhotonStorage::Global, 0, 3, 0, 1});
  const PhotonMap map(std::move(traced.photons));
  NearestScratch scratch;
  const EstimateSettings settings{50, 1.0f, PhotonFilter::Cone, kAllPhotonPaths};
  const SurfaceHit top = floor_hit(view, 0.2f, 0.1f, true);
  const SurfaceHit bottom = floor_hit(view, 0.2f, 0.1f, false);
  EXPECT_EQ(map.nearest(top.position, 50, 1.0f, scratch), 50u);  // they are right there
  EXPECT_TRUE(is_black(map.radiance_estimate(top, vec3(0, 1, 0), settings, scratch)));
  EXPECT_GT(map.radiance_estimate(bottom, vec3(0, -1, 0), settings, scratch).g, 0.0f);

  // The whole algorithm: seen from above, the floor lit from below is black.
  for (const char* gather : {"0", "4"}) {
    const Film film =
        render(scene, "photon", 2, 1,
               {{"global_photons", "20000"}, {"caustic_photons", "1000"}, {"gather_rays", gather}});
    for (int y = 0; y < film.height(); ++y)
      for (int x = 0; x < film.width(); ++x) ASSERT_EQ(film.mean(x, y), dvec3(0.0)) << gather;
  }
}

Scene small_scene(const std::string& file, int width, int height) {
  Scene scene = load_scene(std::string(GIBENCH_SCENES_DIR) + "/" + file);
  scene.camera.width = width;
  scene.camera.height = height;
  return scene;
}

void scale_emission(Scene& scene, float factor) {
  for (Shape& s : scene.shapes) s.emission *= factor;
  for (PointLight& l : scene.point_lights) l.intensity *= factor;
}

dvec3 image_mean(const Film& film) {
  dvec3 sum(0.0);
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) sum += film.mean(x, y);
  return sum / static_cast<double>(film.pixel_count());
}

struct FurnaceCase {
  const char* algorithm;
  int passes;
  std::map<std::string, std::string> settings;
};

TEST(PhotonAlgorithms, FurnaceGivesLeOverOneMinusAlbedo) {
  // The image mean within 1.5% of 2 (measured: within 0.5%); a 3% albedo error (L = 1.942)
  // must fall outside.
  constexpr double kTolerance = 0.015;
  const std::vector<FurnaceCase> cases = {
      {"photon", 4, {{"global_photons", "50000"}, {"gather_rays", "0"}, {"k", "100"}}},
      {"photon", 4, {{"global_photons", "50000"}, {"gather_rays", "8"}, {"k", "100"}}},
      {"sppm", 32, {{"photons_per_pass", "5000"}, {"initial_radius", "0.1"}}},
  };
  for (const FurnaceCase& c : cases) {
    SCOPED_TRACE(std::string(c.algorithm) + " gather " +
                 (c.settings.count("gather_rays") ? c.settings.at("gather_rays") : "-"));
    const double expected = 1.0 / (1.0 - 0.5);
    const dvec3 got = image_mean(render(furnace(0.5f), c.algorithm, c.passes, 4, c.settings));
    EXPECT_LT(std::fabs(got.g / expected - 1.0), kTolerance) << got.g;
    const dvec3 broken =
        image_mean(render(furnace(0.97f * 0.5f), c.algorithm, c.passes, 4, c.settings));
    EXPECT_GT(std::fabs(broken.g / expected - 1.0), kTolerance) << broken.g;
  }
}

double rms_error(const Film& film, const Film& reference) {
  double sum = 0.0;
  for (int y = 0; y < film.height(); ++y) {
    for (int x = 0; x < film.width(); ++x) {
      const dvec3 d = film.mean(x, y) - reference.mean(x, y);
      sum += glm::dot(d, d) / 3.0;
    }
  }
  return std::sqrt(sum / static_cast<double>(film.pixel_count()));
}

// Runs an algorithm on one prepared instance, snapshotting the film after each budget.
std::vector<Film> progressive(const Scene& scene, const std::string& algorithm,
                              const std::vector<int>& budgets, uint64_t seed,
                              const std::map<std::string, std::string>& settings) {
  const AlgorithmEntry& entry = find_algorithm(algorithm);
  const SceneView view(scene);
  auto a = entry.create();
  a->prepare(view, Settings::resolve(entry.info().settings, settings, algorithm), seed);
  Film film(scene.camera.width, scene.camera.height);
  std::vector<Film> out;
  int done = 0;
  for (int budget : budgets) {
    a->advance(film, budget - done);
    done = budget;
    out.push_back(film);
  }
  return out;
}

TEST(Sppm, ConvergesToThePathTracerOnTheCornellBox) {
  const Scene scene = small_scene("cornell-box.json", 32, 32);
  const Film reference = render(scene, "path", 2048, 1);
  const std::map<std::string, std::string> settings = {{"photons_per_pass", "20000"},
                                                       {"initial_radius", "0.02"}};
  const std::vector<Film> films = progressive(scene, "sppm", {8, 64}, 2, settings);
  ASSERT_EQ(films.back().total_nonfinite_samples(), 0u);
  // Error falls as passes grow (consistency).
  const double early = rms_error(films[0], reference), late = rms_error(films[1], reference);
  EXPECT_LT(late, 0.8 * early) << "RMS error " << early << " after 8 passes, " << late
                               << " after 64";
  // The image mean (the light's power reaching the camera) agrees within 1.5%; a 3% power
  // error must not (mutation below). Measured on this budget: SPPM within +0.5% of a
  // 2048-spp path-traced image at 64 passes and +0.15% at 256 (its bias falls), the
  // reference's own standard error about 0.25%.
  constexpr double kTolerance = 0.015;
  const dvec3 want = image_mean(reference);
  const double p = static_cast<double>(reference.pixel_count());
  for (int c = 0; c < 3; ++c) {
    double variance = 0.0;
    for (int y = 0; y < reference.height(); ++y)
      for (int x = 0; x < reference.width(); ++x) variance += reference.variance_of_mean(x, y)[c];
    // The reference is sharp enough for the tolerance to mean something.
    EXPECT_LT(4.0 * std::sqrt(variance) / p, kTolerance * want[c]) << "channel " << c;
  }
  const dvec3 got = image_mean(films[1]);
  for (int c = 0; c < 3; ++c)
    EXPECT_LT(std::fabs(got[c] / want[c] - 1.0), kTolerance)
        << "channel " << c << ": " << got[c] << " vs " << want[c];
  Scene dim = scene;
  scale_emission(dim, 0.97f);
  const dvec3 biased = image_mean(progressive(dim, "sppm", {64}, 2, settings)[0]);
  EXPECT_GT(std::fabs(biased.g / want.g - 1.0), kTolerance) << "a 3% power error went unnoticed";
}

TEST(Sppm, AgreesWithThePathTracerOnInstancesWithShadingNormals) {
  // torus-instances: instanced OBJ tori with vertex normals, an area and a point light. The
  // photons' adjoint shading-normal correction and the estimate's shading cosine must
  // balance, or the tori come out too bright or too dark.
  const Scene scene = small_scene("torus-instances.json", 32, 24);
  const dvec3 want = image_mean(render(scene, "path", 2048, 1));
  const dvec3 got = image_mean(render(scene, "sppm", 64, 2, {{"photons_per_pass", "20000"}}));
  const dvec3 classic = image_mean(render(scene, "photon", 8, 2, {{"global_photons", "100000"}}));
  // Measured: sppm within 0.5% of the path tracer in every channel, photon within 1.3%.
  for (int c = 0; c < 3; ++c) {
    EXPECT_LT(std::fabs(got[c] / want[c] - 1.0), 0.015) << "sppm channel " << c;
    EXPECT_LT(std::fabs(classic[c] / want[c] - 1.0), 0.05) << "photon channel " << c;
  }
  // Mutation: 3% less light must fall outside the SPPM tolerance.
  Scene dim = scene;
  scale_emission(dim, 0.97f);
  const dvec3 biased = image_mean(render(dim, "sppm", 64, 2, {{"photons_per_pass", "20000"}}));
  EXPECT_GT(std::fabs(biased.g / want.g - 1.0), 0.015);
}

TEST(Sppm, ErrorFallsOverPassesOnCausticPoint) {
  const Scene scene = small_scene("caustic-point.json", 40, 30);
  const std::map<std::string, std::string> settings = {{"photons_per_pass", "20000"}};
  // Against a longer run of another seed: the error must fall with each fourfold budget
  // (by about 0.7 when measured; 0.85 leaves room for noise, while a flattening biased
  // estimator would stop falling).
  const Film reference = progressive(scene, "sppm", {128}, 99, settings)[0];
  const std::vector<Film> films = progressive(scene, "sppm", {2, 8, 32}, 5, settings);
  double previous = kInfinity;
  for (size_t i = 0; i < films.size(); ++i) {
    ASSERT_EQ(films[i].total_nonfinite_samples(), 0u);
    const double error = rms_error(films[i], reference);
    EXPECT_LT(error, 0.85 * previous) << "budget " << i;
    previous = error;
  }
  // Classic photon mapping (its caustic map, NEE and global map) lights the room as SPPM
  // does: the image means agree within its bias (measured 1.1%). Not compared pixel by pixel
  // under the sphere: the sphere focuses the point light into a near-singular spot on the
  // floor (photon density ∝ 1/distance from the axis), which a few jittered camera samples
  // of a k-nearest estimate mostly miss, so such a region mean is heavy-tailed noise.
  const Film classic = render(scene, "photon", 8, 5, {{"caustic_photons", "400000"}});
  EXPECT_LT(std::fabs(image_mean(classic).g / image_mean(reference).g - 1.0), 0.05);
}

void expect_same_films(const Film& a, const Film& b) {
  for (int y = 0; y < a.height(); ++y) {
    for (int x = 0; x < a.width(); ++x) {
      for (int c = 0; c < 3; ++c) {
        ASSERT_EQ(a.pixel(x, y).sum[c], b.pixel(x, y).sum[c]) << x << "," << y;
        ASSERT_EQ(a.pixel(x, y).sum_of_squares[c], b.pixel(x, y).sum_of_squares[c]);
      }
    }
  }
}

struct DeterminismCase {
  const char* algorithm;
  std::map<std::string, std::string> settings;
};

TEST(PhotonAlgorithms, SameImageForOneAndTwoThreadsAndNoNonFiniteValues) {
  const std::vector<DeterminismCase> cases = {
      {"photon", {{"global_photons", "20000"}, {"caustic_photons", "20000"}, {"gather_rays", "2"}}},
      {"photon", {{"global_photons", "20000"}, {"caustic_photons", "20000"}, {"gather_rays", "0"}}},
      {"sppm", {{"photons_per_pass", "10000"}}},
  };
  for (const char* file : {"cornell-spheres.json", "caustic-point.json"}) {
    const Scene scene = small_scene(file, 24, 16);
    for (const DeterminismCase& c : cases) {
      SCOPED_TRACE(std::string(file) + " " + c.algorithm);
      const Film one = render(scene, c.algorithm, 3, 11, c.settings, 1);
      const Film two = render(scene, c.algorithm, 3, 11, c.settings, 2);
      EXPECT_EQ(one.total_nonfinite_samples(), 0u);
      expect_same_films(one, two);
      const dvec3 mean = image_mean(one);
      EXPECT_TRUE(std::isfinite(mean.x + mean.y + mean.z));
      EXPECT_GT(mean.g, 0.0);
      const Film other = render(scene, c.algorithm, 3, 12, c.settings, 2);
      EXPECT_NE(image_mean(other).g, mean.g);  // a different seed gives a different image
    }
  }
}

TEST(PhotonAlgorithms, ClassicPhotonMapAgreesWithThePathTracerOnTheCornellBoxWithinItsBias) {
  // Not a consistency test (classic photon mapping is biased); a gross error — a map that
  // counted direct light twice, a lost caustic or gather term — is far outside 5%.
  const Scene scene = small_scene("cornell-box.json", 32, 32);
  const dvec3 want = image_mean(render(scene, "path", 512, 1));
  for (const char* gather : {"0", "16"}) {
    const dvec3 got = image_mean(
        render(scene, "photon", 16, 3, {{"gather_rays", gather}, {"global_photons", "100000"}}));
    for (int c = 0; c < 3; ++c)
      EXPECT_LT(std::fabs(got[c] / want[c] - 1.0), 0.05) << "gather " << gather << " channel " << c;
  }
}

TEST(PhotonAlgorithms, SplitAdvancesEqualOneAdvanceAndStatsAddUp) {
  // advance(2) + advance(2) gives the film of advance(4): samples and passes are indexed
  // globally, not per call, for both algorithms.
  const Scene scene = small_scene("cornell-spheres.json", 16, 16);
  const std::vector<DeterminismCase> cases = {
      {"photon", {{"global_photons", "20000"}, {"caustic_photons", "20000"}, {"gather_rays", "2"}}},
      {"sppm", {{"photons_per_pass", "10000"}}},
  };
  for (const DeterminismCase& c : cases) {
    SCOPED_TRACE(c.algorithm);
    const AlgorithmEntry& entry = find_algorithm(c.algorithm);
    const SceneView view(scene);
    auto a = entry.create();
    a->prepare(view, Settings::resolve(entry.info().settings, c.settings, c.algorithm), 9);
    Film split(16, 16);
    a->advance(split, 2);
    a->advance(split, 2);
    expect_same_films(split, render(scene, c.algorithm, 4, 9, c.settings));
    const nlohmann::json stats = a->stats();
    EXPECT_EQ(stats["camera_rays"], 16u * 16u * 4u);
    EXPECT_GT(stats["photon_rays"].get<uint64_t>(), 0u);
    EXPECT_EQ(stats["photon_bytes"], sizeof(Photon));
    EXPECT_GT(stats["peak_bytes"].get<uint64_t>(), 0u);
  }
}

}  // namespace
}  // namespace gibench
