// The path tracer against closed forms (docs/testing.md, "Analytic scenes"), each statistical test
// paired with a deliberately broken input that it must reject.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "algorithms/path/path_tracer.h"
#include "analytic_scenes.h"
#include "common/camera.h"
#include "common/scene_loader.h"
#include "scene_builders.h"
#include "statistical_checks.h"

namespace gibench {
namespace {

using testing::add_material;
using testing::critical_z;
using testing::furnace;
using testing::glass_furnace;
using testing::make_camera;
using testing::make_quad;
using testing::make_sphere;
using testing::pixel_z_test_pass_fraction;
using testing::plane_pixel_expectation;
using testing::PlaneSetup;
using testing::point_light_over_plane;
using testing::pooled_mean;
using testing::render;

// L_D = Le (1 − ρ^(D+1)) / (1 − ρ); D < 0 means unlimited: Le / (1 − ρ).
double furnace_radiance(double albedo, int max_bounces) {
  if (max_bounces < 0) return 1.0 / (1.0 - albedo);
  return (1.0 - std::pow(albedo, max_bounces + 1)) / (1.0 - albedo);
}

struct FurnaceCase {
  float albedo;
  int max_bounces;
  int spp;
};

// Every furnace z-test in this file shares one family-wise α = 0.01.
constexpr size_t kFurnaceTests = 8;

class Furnace : public ::testing::TestWithParam<FurnaceCase> {};

TEST_P(Furnace, MatchesClosedForm) {
  const FurnaceCase c = GetParam();
  const Film film =
      render(furnace(c.albedo), "path", c.spp, 7, {{"max_bounces", std::to_string(c.max_bounces)}});
  const double expected = furnace_radiance(c.albedo, c.max_bounces);
  const double z_limit = critical_z(0.01, kFurnaceTests);
  EXPECT_EQ(film.total_nonfinite_samples(), 0u);
  for (int channel = 0; channel < 3; ++channel) {
    const auto m = pooled_mean(film, channel);
    if (m.standard_error == 0.0) {  // a deterministic estimate must be exact
      EXPECT_EQ(m.mean, expected);
      continue;
    }
    EXPECT_LT(std::fabs(m.z_against(expected)), z_limit)
        << "mean " << m.mean << " ± " << m.standard_error << ", expected " << expected;
  }

  // Mutation check: the same estimator on a scene whose albedo is 3% low must be rejected
  // against the unmodified closed form (a 0.97 albedo bug).
  if (c.max_bounces != 0) {
    const Film broken = render(furnace(0.97f * c.albedo), "path", c.spp, 7,
                               {{"max_bounces", std::to_string(c.max_bounces)}});
    const auto m = pooled_mean(broken, 0);
    EXPECT_GT(std::fabs(m.z_against(expected)), z_limit)
        << "a 3% albedo error went unnoticed: " << m.mean << " ± " << m.standard_error;
  }
}

std::string furnace_case_name(const ::testing::TestParamInfo<FurnaceCase>& info) {
  const FurnaceCase& c = info.param;
  return "albedo" + std::to_string(static_cast<int>(std::lround(c.albedo * 100))) + "_bounces" +
         (c.max_bounces < 0 ? std::string("Unlimited") : std::to_string(c.max_bounces));
}

INSTANTIATE_TEST_SUITE_P(PathTracer, Furnace,
                         ::testing::Values(FurnaceCase{0.5f, 0, 4},    // emission only
                                           FurnaceCase{0.5f, 1, 64},   // direct light
                                           FurnaceCase{0.5f, 8, 128},  // truncated
                                           FurnaceCase{0.9f, 8, 128}, FurnaceCase{0.99f, 16, 128},
                                           FurnaceCase{0.5f, -1, 128},    // unlimited:
                                           FurnaceCase{0.9f, -1, 128},    // roulette alone
                                           FurnaceCase{0.99f, -1, 256}),  // ends paths
                         furnace_case_name);

TEST(PathTracer, EmissionOnlyFurnaceIsExact) {
  const Film film = render(furnace(0.5f), "path", 4, 1, {{"max_bounces", "0"}});
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) EXPECT_EQ(film.mean(x, y), dvec3(1.0));
}

TEST(PathTracer, PointLightOverPlaneMatchesInverseSquareLaw) {
  const PlaneSetup setup = point_light_over_plane(1.0f);
  const Camera camera(setup.scene.camera);
  auto expected = [&](int x, int y) { return plane_pixel_expectation(setup, camera, x, y); };

  const Film film = render(setup.scene, "path", 64, 3, {{"max_bounces", "1"}});
  EXPECT_GE(pixel_z_test_pass_fraction(film, expected), 0.9975);

  // Mutation: a light 2% too bright must fail the same test.
  const Film brighter =
      render(point_light_over_plane(1.02f).scene, "path", 64, 3, {{"max_bounces", "1"}});
  EXPECT_LT(pixel_z_test_pass_fraction(brighter, expected), 0.9975);
}

TEST(PathTracer, DielectricFurnaceIsOne) {
  const size_t tests = 2;
  const double z_limit = critical_z(0.01, tests);
  const Film film = render(glass_furnace(MaterialKind::Dielectric, 1.0f), "path", 128, 5,
                           {{"max_bounces", "-1"}});
  EXPECT_LT(std::fabs(pooled_mean(film, 1).z_against(1.0)), z_limit);
  // Every pixel too: the per-pixel Z-test against 1.
  EXPECT_GE(pixel_z_test_pass_fraction(film, [](int, int) { return dvec3(1.0); }), 0.9975);

  // Mutation: a mirror sphere with 97% reflectance is not energy-conserving and must fail.
  const Film lossy =
      render(glass_furnace(MaterialKind::Mirror, 0.97f), "path", 128, 5, {{"max_bounces", "-1"}});
  EXPECT_GT(std::fabs(pooled_mean(lossy, 1).z_against(1.0)), z_limit);
}

TEST(PathTracer, SameImageForOneAndTwoThreads) {
  const Scene scene = [] {
    Scene s = load_scene(std::string(GIBENCH_SCENES_DIR) + "/cornell-spheres.json");
    s.camera.width = 32;
    s.camera.height = 32;
    return s;
  }();
  const Film one = render(scene, "path", 4, 11, {}, 1);
  const Film two = render(scene, "path", 4, 11, {}, 2);
  for (int y = 0; y < one.height(); ++y) {
    for (int x = 0; x < one.width(); ++x) {
      const PixelAccumulator& a = one.pixel(x, y);
      const PixelAccumulator& b = two.pixel(x, y);
      for (int c = 0; c < 3; ++c) {
        ASSERT_EQ(a.sum[c], b.sum[c]) << x << "," << y;
        ASSERT_EQ(a.sum_of_squares[c], b.sum_of_squares[c]);
      }
    }
  }
  // And a different seed gives a different image.
  const Film other = render(scene, "path", 4, 12, {}, 2);
  bool differs = false;
  for (int y = 0; y < one.height() && !differs; ++y)
    for (int x = 0; x < one.width() && !differs; ++x)
      differs = one.pixel(x, y).sum[0] != other.pixel(x, y).sum[0];
  EXPECT_TRUE(differs);
}

TEST(PathTracer, ProgressiveAdvancesEqualOneBigAdvance) {
  // advance(2) + advance(2) must give the same film as advance(4): samples are indexed by
  // their global sample number, not by the call.
  const Scene scene = furnace(0.7f);
  const AlgorithmEntry& entry = find_algorithm("path");
  const SceneView view(scene);
  const Settings settings = Settings::resolve(entry.info().settings, {}, "path");
  auto a = entry.create();
  a->prepare(view, settings, 9);
  Film split(scene.camera.width, scene.camera.height);
  a->advance(split, 2);
  a->advance(split, 2);
  const Film whole = render(scene, "path", 4, 9);
  for (int y = 0; y < split.height(); ++y)
    for (int x = 0; x < split.width(); ++x)
      ASSERT_EQ(split.pixel(x, y).sum[0], whole.pixel(x, y).sum[0]);
  EXPECT_EQ(a->stats()["samples_per_pixel"], 4);
}

TEST(PathTracer, RouletteLeavesRadianceScalingAtRefractionsOut) {
  // Inside clear glass the throughput is 1/1.5² of the path's (radiance scales at the
  // interface), yet the path carries all it carried: Russian roulette follows throughput ·
  // eta_scale (pbrt-v4 §13.1.4), so with roulette from the first bounce no path through the
  // lossless glass furnace ends by roulette. Mutation: without eta_scale in q, paths inside
  // the sphere survived with q = 0.44 and 4,664 paths ended by roulette here.
  const Scene scene = glass_furnace(MaterialKind::Dielectric, 1.0f);
  const AlgorithmEntry& entry = find_algorithm("path");
  const SceneView view(scene);
  auto a = entry.create();
  a->prepare(view,
             Settings::resolve(entry.info().settings,
                               {{"max_bounces", "-1"}, {"rr_start_bounce", "1"}}, "path"),
             3);
  Film film(scene.camera.width, scene.camera.height);
  a->advance(film, 64);
  const auto stats = a->stats();
  EXPECT_EQ(stats["paths_ended"]["russian_roulette"].get<uint64_t>(), 0u);
  EXPECT_GT(stats["paths_ended"]["escaped"].get<uint64_t>(), 0u);
}

TEST(PathTracer, RecordsRayCountsAndTerminationReasons) {
  const Scene scene = furnace(0.5f);
  const AlgorithmEntry& entry = find_algorithm("path");
  const SceneView view(scene);
  auto a = entry.create();
  a->prepare(view, Settings::resolve(entry.info().settings, {{"max_bounces", "2"}}, "path"), 1);
  Film film(scene.camera.width, scene.camera.height);
  a->advance(film, 3);
  const auto stats = a->stats();
  const uint64_t paths = 8 * 8 * 3;
  EXPECT_EQ(stats["camera_rays"], paths);
  EXPECT_EQ(stats["paths_ended"]["max_bounces"].get<uint64_t>() +
                stats["paths_ended"]["russian_roulette"].get<uint64_t>() +
                stats["paths_ended"]["escaped"].get<uint64_t>() +
                stats["paths_ended"]["absorbed"].get<uint64_t>(),
            paths);
  // Closed sphere: nothing escapes; with max_bounces 2 and roulette from bounce 3, every path
  // ends at the bounce limit.
  EXPECT_EQ(stats["paths_ended"]["max_bounces"], paths);
}

// advance() moves a tile's paths together, one vertex per step, through Embree stream calls,
// and shades diffuse vertices lit by emitting triangles or spheres four or eight at a time in
// SIMD lanes (diffuse_vertices_lanes.cpp, the templates of light_sample_geometry.h and
// sampling.h instantiated for simd.h's F4 and F8; each width this CPU runs is checked);
// radiance() traces one path alone with single-ray queries and
// the scalar steps (the same templates for float). Both compute the same thing in the same
// order, so every pixel's sums must agree bit for bit. The cases cover the lane kernel's
// branches: mirror and glass spheres (user geometry traced in packets, paths that skip the
// kernel), a point light beside an emitting quad (lanes mixed with scalar light samples) with
// instances, two-sided emitters, no Russian roulette, a bounce limit, and sphere lights
// sampled by their cone (glass-table's one small sphere, glossy-plates' four, one-sided and
// two-sided), glass-table with its ceiling quad emitting too, so that lane sets mix
// triangle and sphere lights, and glass-table with its two-sided light moved and grown to
// enclose the camera, the glass ball and the table's front (through the wall behind the
// camera), so that the points inside it, which sample it by area, keep the scalar steps;
// each 40×24 film has partial tiles.
//
// Mutations of the lane code alone, each of which failed the three sphere-lit cases and
// passed the others (at four lanes, before the eight-lane width existed): simd::cos one ulp up in
// lane 0 (the cone's azimuth); simd's select(L4, D4, D4) inverted (the ray-sphere roots' order, so
// the far root); narrow(L4) always true (the rim-miss tangent fallback never taken: misses by
// rounding do occur here). Passing an all-true `two_sided` to the lanes' sphere_cone_sample failed
// the two one-sided sphere cases; taking the other kind's pdf where a lane set mixes triangle and
// sphere lights failed the mixed case alone; letting LightSampler::lane_emitter take spheres seen
// from on or inside them failed the enclosing-light case alone.
struct WavefrontCase {
  const char* name;
  const char* scene;
  std::map<std::string, std::string> overrides;
  bool two_sided_emitters = false;
  int extra_emitting_shape = -1;  // a shape of the scene made to emit as well
  // > 0: every emitting sphere moved to `emitting_sphere_center` with this radius.
  float emitting_sphere_radius = 0.0f;
  vec3 emitting_sphere_center{0.0f};
};
void PrintTo(const WavefrontCase& c, std::ostream* os) {
  *os << c.name;
}
class TileWavefront : public ::testing::TestWithParam<WavefrontCase> {};

TEST_P(TileWavefront, EqualsTracingEachPathAlone) {
  const WavefrontCase& c = GetParam();
  Scene scene = load_scene(std::string(GIBENCH_SCENES_DIR) + "/" + c.scene);
  scene.camera.width = 40;
  scene.camera.height = 24;
  for (Shape& shape : scene.shapes) shape.two_sided_emission |= c.two_sided_emitters;
  if (c.extra_emitting_shape >= 0)
    scene.shapes.at(static_cast<size_t>(c.extra_emitting_shape)).emission = Color(0.5f);
  for (Shape& shape : scene.shapes) {
    if (c.emitting_sphere_radius > 0.0f && shape.kind == ShapeKind::Sphere && shape.is_emissive()) {
      shape.sphere = Sphere{c.emitting_sphere_center, c.emitting_sphere_radius};
    }
  }
  const SceneView view(scene);
  PathTracer tracer;
  const uint64_t seed = 5;
  const Settings settings = Settings::resolve(PathTracer::info().settings, c.overrides, "path");
  tracer.prepare(view, settings, seed);

  const Camera camera(scene.camera);
  Film alone(40, 24);
  PathTracer::PathCounters counters;
  for (uint64_t s = 0; s < 3; ++s) {
    for (int y = 0; y < 24; ++y) {
      for (int x = 0; x < 40; ++x) {
        Sampler sampler(seed, static_cast<uint64_t>(y) * 40 + static_cast<uint64_t>(x), s);
        const vec2 jitter = sampler.next_2d();
        const Ray ray =
            camera.generate_ray(static_cast<float>(x) + jitter.x, static_cast<float>(y) + jitter.y);
        alone.add_sample(x, y, tracer.radiance(ray, sampler, counters));
      }
    }
  }
  // Every lane width this CPU runs: four, and eight where it has AVX2.
  std::vector<size_t> widths = {4};
  if (PathTracer::cpu_runs_eight_lanes()) widths.push_back(8);
  for (const size_t width : widths) {
    SCOPED_TRACE("lane width " + std::to_string(width));
    tracer.set_lane_width(width);
    tracer.prepare(view, settings, seed);
    Film batched(40, 24);
    tracer.advance(batched, 3);
    for (int y = 0; y < 24; ++y) {
      for (int x = 0; x < 40; ++x) {
        for (int ch = 0; ch < 3; ++ch) {
          ASSERT_EQ(batched.pixel(x, y).sum[ch], alone.pixel(x, y).sum[ch]) << x << "," << y;
          ASSERT_EQ(batched.pixel(x, y).sum_of_squares[ch], alone.pixel(x, y).sum_of_squares[ch]);
        }
      }
    }
    const auto stats = tracer.stats();
    EXPECT_EQ(stats["camera_rays"].get<uint64_t>(), counters.camera_rays);
    EXPECT_EQ(stats["extension_rays"].get<uint64_t>(), counters.extension_rays);
    EXPECT_EQ(stats["shadow_rays"].get<uint64_t>(), counters.shadow_rays);
    EXPECT_EQ(stats["paths_ended"]["escaped"].get<uint64_t>(), counters.ended_escaped);
    EXPECT_EQ(stats["paths_ended"]["max_bounces"].get<uint64_t>(), counters.ended_max_bounces);
    EXPECT_EQ(stats["paths_ended"]["russian_roulette"].get<uint64_t>(), counters.ended_roulette);
    EXPECT_EQ(stats["paths_ended"]["absorbed"].get<uint64_t>(), counters.ended_absorbed);
  }
}

TEST(PathTracer, LaneWidthIsTheWidestTheCpuRuns) {
  PathTracer tracer;
  EXPECT_EQ(tracer.lane_width(), PathTracer::cpu_runs_eight_lanes() ? 8u : 4u);
  tracer.set_lane_width(4);
  EXPECT_EQ(tracer.lane_width(), 4u);
  EXPECT_THROW(tracer.set_lane_width(16), std::invalid_argument);
  EXPECT_THROW(tracer.set_lane_width(1), std::invalid_argument);
  if (!PathTracer::cpu_runs_eight_lanes()) {
    EXPECT_THROW(tracer.set_lane_width(8), std::invalid_argument);
  }
}

INSTANTIATE_TEST_SUITE_P(
    PathTracer, TileWavefront,
    ::testing::Values(WavefrontCase{"CornellSpheres", "cornell-spheres.json", {}},
                      WavefrontCase{"TorusInstancesPointAndQuadLights", "torus-instances.json", {}},
                      WavefrontCase{"TwoSidedEmittersNoRoulette",
                                    "cornell-box.json",
                                    {{"russian_roulette", "false"}},
                                    true},
                      WavefrontCase{"BounceLimitTwo", "cornell-box.json", {{"max_bounces", "2"}}},
                      WavefrontCase{"GlassTableSphereLight", "glass-table.json", {}},
                      WavefrontCase{"GlossyPlatesFourSphereLights", "glossy-plates.json", {}},
                      WavefrontCase{"TwoSidedSphereLightNoRoulette",
                                    "glass-table.json",
                                    {{"russian_roulette", "false"}},
                                    true},
                      WavefrontCase{
                          "SphereAndQuadLightsInOneLaneSet", "glass-table.json", {}, false, 1},
                      WavefrontCase{"ShadingPointsInsideASphereLight",
                                    "glass-table.json",
                                    {},
                                    true,
                                    -1,
                                    1.8f,
                                    vec3(0.35f, 1.2f, -1.2f)}),
    [](const ::testing::TestParamInfo<WavefrontCase>& param) { return param.param.name; });

}  // namespace
}  // namespace gibench
