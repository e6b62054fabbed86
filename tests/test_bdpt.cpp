// Bidirectional path tracing (algorithms/bdpt/, Veach 1997, ch. 10) against closed forms and
// the path tracer: every strategy alone and the MIS combination; and Metropolis light
// transport (algorithms/mlt/), which runs on the same bidirectional sample. Each statistical check
// is paired with a deliberately broken input that it must reject.
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "algorithms/bdpt/mis_weight.h"
#include "algorithms/bdpt/subpath_sampler.h"
#include "algorithms/mlt/path_depth_distribution.h"
#include "algorithms/registry.h"
#include "analytic_scenes.h"
#include "common/film_z_test.h"
#include "common/input_error.h"
#include "common/lights.h"
#include "common/scene_loader.h"
#include "common/statistics.h"
#include "harness/pinned_reference.h"
#include "harness/render_job.h"
#include "scene_builders.h"
#include "statistical_checks.h"

namespace gibench {
namespace {

using testing::add_material;
using testing::furnace;
using testing::make_camera;
using testing::make_sphere;
using testing::pooled_mean;
using testing::render;

// The scene at another resolution as the harness renders it (and the pins were made): the
// field of view kept, the horizontal extent following the aspect ratio.
Scene small_scene(const std::string& file, int width, int height) {
  return load_scene_for_render(std::string(GIBENCH_SCENES_DIR) + "/" + file,
                               std::make_pair(width, height));
}

std::map<std::string, std::string> strategy(int s, int t, int max_bounces) {
  return {{"strategy_s", std::to_string(s)},
          {"strategy_t", std::to_string(t)},
          {"max_bounces", std::to_string(max_bounces)}};
}

TEST(Bdpt, EveryStrategyAloneIsUnbiasedOnTheFurnace) {
  // Strategy (s, t) alone renders exactly the paths of s + t − 2 scatterings: Le ρ^(s+t−2)
  // in every pixel. A 3% albedo error must be rejected for the strategies with a scattering.
  constexpr float kAlbedo = 0.5f;
  const double critical = testing::critical_z(0.01, 20);
  for (int length = 2; length <= 4; ++length) {
    for (int t = 1; t <= length; ++t) {
      const int s = length - t;
      SCOPED_TRACE("s = " + std::to_string(s) + ", t = " + std::to_string(t));
      const double expected = std::pow(kAlbedo, length - 2);
      // Light tracing (t = 1) lands in the 60° image from few light paths: more passes.
      const int passes = t == 1 ? 16384 : 1024;
      const Film film = render(furnace(kAlbedo), "bdpt", passes, 7, strategy(s, t, length - 2));
      ASSERT_EQ(film.total_nonfinite_samples(), 0u);
      const auto got = pooled_mean(film, 1);
      EXPECT_LT(std::fabs(got.z_against(expected)), critical)
          << got.mean << " +- " << got.standard_error << " vs " << expected;
      if (length > 2) {
        const Film broken =
            render(furnace(0.97f * kAlbedo), "bdpt", passes, 7, strategy(s, t, length - 2));
        EXPECT_GT(std::fabs(pooled_mean(broken, 1).z_against(expected)), critical);
      }
    }
  }
}

TEST(Bdpt, CombinationConvergesToTheFurnaceClosedForm) {
  // max_bounces = n: Le (1 − ρ^(n+1)) / (1 − ρ).
  constexpr float kAlbedo = 0.5f;
  const double critical = testing::critical_z(0.01, 2);
  const double expected = (1.0 - std::pow(0.5, 6)) / (1.0 - 0.5);
  const Film film = render(furnace(kAlbedo), "bdpt", 256, 3, {{"max_bounces", "5"}});
  const auto got = pooled_mean(film, 1);
  EXPECT_LT(std::fabs(got.z_against(expected)), critical)
      << got.mean << " +- " << got.standard_error << " vs " << expected;
  const Film broken = render(furnace(0.97f * kAlbedo), "bdpt", 256, 3, {{"max_bounces", "5"}});
  EXPECT_GT(std::fabs(pooled_mean(broken, 1).z_against(expected)), critical);
}

// The pinned references (scenes/references/, docs/references.md): path-traced with 262,144
// samples per pixel at 32 x 32, far sharper than the BDPT film.
static Reference pin(const std::string& scene_file) {
  return load_pinned_reference(std::string(GIBENCH_SCENES_DIR) + "/" + scene_file,
                               std::make_pair(32, 32),
                               std::string(GIBENCH_SCENES_DIR) + "/references");
}

// The per-pixel Z-test against a pin. Where the scene has heavy-tailed pixels (caustics seen
// in mirrors: paths that only unidirectional sampling finds, for BDPT as for the path
// tracer), a few hundred samples underestimate their own variance; as the check gate does
// (docs/check.md), the film's variance is raised to at least the pin's per-sample variance
// over the film's sample count.
FilmZTest against_pin(const Film& film, const Reference& reference, bool heavy_tails) {
  const double pin_samples = reference.provenance.at("passes").get<double>();
  return film_z_test(
      film,
      [&](int x, int y, dvec3& value, dvec3& variance) {
        value = reference.mean.at(x, y);
        variance = reference.variance_of_mean.at(x, y);
        if (heavy_tails) {
          const double n = static_cast<double>(film.pixel(x, y).samples);
          const dvec3 own = film.variance_of_mean(x, y);
          variance +=
              glm::max(dvec3(0.0), reference.variance_of_mean.at(x, y) * pin_samples / n - own);
        }
      },
      0.01, 1e-4);
}

dvec3 image_mean(const Film& film) {
  dvec3 sum(0.0);
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) sum += film.mean(x, y);
  return sum / static_cast<double>(film.pixel_count());
}

TEST(Bdpt, AgreesWithThePathTracerPixelByPixel) {
  // The per-pixel Z-test at family-wise α = 0.01 over the 3072 pixel × channel tests, and the
  // image mean within 1% (measured: within 0.3% on both scenes). The light 3% dimmer must fail
  // the image mean; a wrong MIS weight (every strategy weighted 1: paths counted by several
  // strategies) must fail the pixel test.
  for (const char* file : {"cornell-box.json", "cornell-spheres.json"}) {
    SCOPED_TRACE(file);
    const bool heavy_tails = std::string(file) == "cornell-spheres.json";
    const Reference reference = pin(file);
    dvec3 want(0.0);
    for (const dvec3& p : reference.mean.pixels) want += p;
    want /= static_cast<double>(reference.mean.pixels.size());
    Scene scene = small_scene(file, 32, 32);
    const Film film = render(scene, "bdpt", 256, 2);
    const FilmZTest z = against_pin(film, reference, heavy_tails);
    EXPECT_GT(z.pass_fraction(), 0.998) << "worst |z| " << z.worst_z;
    const dvec3 got = image_mean(film);
    for (int c = 0; c < 3; ++c) EXPECT_LT(std::fabs(got[c] / want[c] - 1.0), 0.01) << c;

    const FilmZTest unweighted =
        against_pin(render(scene, "bdpt", 256, 2, {{"mis", "false"}}), reference, heavy_tails);
    EXPECT_LT(unweighted.pass_fraction(), 0.9) << "MIS weights of 1 went unnoticed";
    for (Shape& shape : scene.shapes) shape.emission *= 0.97f;
    const dvec3 dim = image_mean(render(scene, "bdpt", 256, 2));
    EXPECT_GT(std::fabs(dim.g / want.g - 1.0), 0.01) << "a 3% power error went unnoticed";
  }
}

// A small glossy scene (docs/algorithms.md, "Material model"): a diffuse floor, a rough
// conductor plate behind it, and in front a rough dielectric sphere with a spherical light
// behind it, so that camera paths and light subpaths meet glossy vertices in reflection and
// most pixels of the sphere see the light by transmission through both its surfaces.
Scene glossy_scene(float plate_roughness) {
  Scene scene;
  const uint32_t floor = add_material(scene, MaterialKind::Diffuse, Color(0.6f));
  const uint32_t plate = add_material(scene, MaterialKind::RoughConductor, Color(0.9f, 0.7f, 0.5f));
  scene.materials[plate].roughness = plate_roughness;
  const uint32_t glass = add_material(scene, MaterialKind::RoughDielectric, Color(1.0f), 1.5f);
  scene.materials[glass].roughness = 0.3f;
  const uint32_t lamp = add_material(scene, MaterialKind::Diffuse, Color(0.0f));
  scene.shapes.push_back(
      testing::make_quad(vec3(-2, 0, 2), vec3(2, 0, 2), vec3(2, 0, -2), vec3(-2, 0, -2), floor));
  scene.shapes.push_back(testing::make_quad(vec3(-2, 0, -1.2f), vec3(2, 0, -1.2f),
                                            vec3(2, 2, -1.8f), vec3(-2, 2, -1.8f), plate));
  scene.shapes.push_back(make_sphere(vec3(0.1f, 0.55f, 1.0f), 0.55f, glass));
  Shape light = make_sphere(vec3(-0.3f, 0.9f, -0.3f), 0.25f, lamp);
  light.emission = Color(12.0f);
  scene.shapes.push_back(light);
  scene.camera = make_camera(vec3(0, 1.1f, 4), vec3(0, -0.45f, -4), 45, 24, 24);
  return scene;
}

TEST(Bdpt, AgreesWithThePathTracerOnGlossySurfaces) {
  // Pixel by pixel, bdpt against a path-traced film of 8× its samples (its variance added to
  // the test's), family-wise α = 0.01 over the 1728 pixel × channel tests, and the image mean
  // within 2% (measured: all pixel tests pass, image mean +0.75%; the light seen through the
  // rough glass is the noisiest part). Mutations: MIS weights of 1 (mis = false: 64% of the
  // pixel tests pass) and the plate's α 0.2 rendered as 0.12 (70%) must fail. By hand
  // (docs/testing.md, "Glossy materials"): the connection's BSDF with its arguments swapped
  // (f(ω_i, ω_o) in SubpathSampler::scattering, off by η² through the rough dielectric) failed
  // the image mean (+7.7%). Not detected at this sample count: the reverse pdf of a subpath
  // vertex taken as its forward pdf (pdf_reverse = scattered.pdf in subpath_sampler.cpp), which
  // is wrong for a glossy BSDF but moves the MIS weights too little (image mean +0.3%).
  const Scene scene = glossy_scene(0.2f);
  const Film path = render(scene, "path", 4096, 11);
  const auto against_path = [&](const Film& film) {
    return film_z_test(
        film,
        [&](int x, int y, dvec3& value, dvec3& variance) {
          value = path.mean(x, y);
          variance = path.variance_of_mean(x, y);
        },
        0.01, 1e-6);
  };
  const Film bdpt = render(scene, "bdpt", 512, 12);
  ASSERT_EQ(bdpt.total_nonfinite_samples(), 0u);
  const FilmZTest z = against_path(bdpt);
  EXPECT_GT(z.pass_fraction(), 0.995) << "worst |z| " << z.worst_z;
  const dvec3 want = image_mean(path), got = image_mean(bdpt);
  for (int c = 0; c < 3; ++c) EXPECT_LT(std::fabs(got[c] / want[c] - 1.0), 0.02) << c;
  std::cout << "glossy scene: bdpt/path image mean " << got.g / want.g << ", pixel tests passed "
            << z.pass_fraction() << ", worst |z| " << z.worst_z << "\n";

  const FilmZTest unweighted = against_path(render(scene, "bdpt", 512, 12, {{"mis", "false"}}));
  EXPECT_LT(unweighted.pass_fraction(), 0.95) << "MIS weights of 1 went unnoticed";
  const FilmZTest smoother = against_path(render(glossy_scene(0.12f), "bdpt", 512, 12));
  EXPECT_LT(smoother.pass_fraction(), 0.98) << "a wrong roughness went unnoticed";
  std::cout << "mutations: pixel tests passed with mis = false " << unweighted.pass_fraction()
            << ", with alpha 0.12 " << smoother.pass_fraction() << "\n";
}

TEST(Bdpt, SameImageForOneAndTwoThreadsAndSplitAdvances) {
  // Splats are added in tile order (common/splat_pass.h): the image does not depend on the
  // thread count, and two advances of 4 passes equal one of 8.
  const Scene scene = small_scene("cornell-spheres.json", 20, 20);
  const Film one = render(scene, "bdpt", 8, 5, {}, 1);
  const Film two = render(scene, "bdpt", 8, 5, {}, 2);
  const AlgorithmEntry& entry = find_algorithm("bdpt");
  const SceneView view(scene);
  auto split = entry.create();
  split->prepare(view, Settings::resolve(entry.info().settings, {}, "bdpt"), 5);
  Film film(20, 20);
  split->advance(film, 4);
  split->advance(film, 4);
  EXPECT_EQ(split->stats().at("samples_per_pixel").get<uint64_t>(), 8u);
  // Memory: at least the pass's own-value image and one subpath buffer per thread.
  EXPECT_GE(split->stats().at("peak_bytes").get<uint64_t>(),
            20u * 20u * sizeof(Color) + 2u * sizeof(bdpt::PathVertex));
  for (int y = 0; y < 20; ++y) {
    for (int x = 0; x < 20; ++x) {
      ASSERT_EQ(one.mean(x, y), two.mean(x, y)) << x << "," << y;
      ASSERT_EQ(one.mean(x, y), film.mean(x, y)) << x << "," << y;
      ASSERT_EQ(one.pixel(x, y).samples, 8u);
    }
  }
  EXPECT_EQ(one.total_nonfinite_samples(), 0u);
}

TEST(Bdpt, RefusesHalfAStrategyAndImpossibleOnes) {
  const Scene scene = furnace(0.5f);
  EXPECT_THROW(render(scene, "bdpt", 1, 1, {{"strategy_s", "2"}}), InputError);
  EXPECT_THROW(render(scene, "bdpt", 1, 1, {{"strategy_s", "2"}, {"strategy_t", "0"}}), InputError);
  EXPECT_THROW(render(scene, "bdpt", 1, 1, {{"strategy_s", "0"}, {"strategy_t", "1"}}), InputError);
  EXPECT_NO_THROW(render(scene, "bdpt", 1, 1, {{"strategy_s", "1"}, {"strategy_t", "1"}}));
}

// The image mean of a film and the standard error of it from the per-pixel variances.
struct ImageMean {
  dvec3 mean{0.0}, standard_error{0.0};
};
ImageMean image_mean_with_error(const Film& film) {
  ImageMean out;
  dvec3 variance(0.0);
  for (int y = 0; y < film.height(); ++y) {
    for (int x = 0; x < film.width(); ++x) {
      out.mean += film.mean(x, y);
      variance += film.variance_of_mean(x, y);
    }
  }
  const double n = static_cast<double>(film.pixel_count());
  out.mean /= n;
  out.standard_error = glm::sqrt(variance) / n;
  return out;
}

TEST(Bdpt, LightTracingAloneMatchesNextEventEstimationOnADiffuseScene) {
  // Direct light in cornell-box (paths of one scattering) by light tracing, (s, t) = (2, 1),
  // and by next-event estimation, (1, 2): on a diffuse scene both sample every such path, so
  // their images agree pixel by pixel and in the mean. Light tracing with the light 3%
  // dimmer must be told apart by the mean.
  Scene scene = small_scene("cornell-box.json", 32, 32);
  const Film nee = render(scene, "bdpt", 256, 4, strategy(1, 2, 1));
  const Film traced = render(scene, "bdpt", 1024, 5, strategy(2, 1, 1));
  const FilmZTest z = film_z_test(
      traced,
      [&](int x, int y, dvec3& value, dvec3& variance) {
        value = nee.mean(x, y);
        variance = nee.variance_of_mean(x, y);
      },
      0.01, 1e-4);
  EXPECT_GT(z.pass_fraction(), 0.998) << "worst |z| " << z.worst_z;
  const ImageMean a = image_mean_with_error(nee), b = image_mean_with_error(traced);
  const double critical = testing::critical_z(0.01, 2);
  auto z_mean = [&](const ImageMean& u) {
    return (u.mean.g - a.mean.g) / std::hypot(u.standard_error.g, a.standard_error.g);
  };
  EXPECT_LT(std::fabs(z_mean(b)), critical) << b.mean.g << " vs " << a.mean.g;
  for (Shape& shape : scene.shapes) shape.emission *= 0.97f;
  const ImageMean dim = image_mean_with_error(render(scene, "bdpt", 1024, 5, strategy(2, 1, 1)));
  EXPECT_GT(std::fabs(z_mean(dim)), critical) << dim.mean.g << " vs " << a.mean.g;
}

TEST(Bdpt, EveryStrategyOfTwoScatteringsAgreesWithNextEventEstimation) {
  // On the diffuse cornell-box every strategy (s, t) with s + t = 4 samples every path of two
  // scatterings, so each alone, unweighted, must agree (pixel by pixel where its variance is
  // finite) with next-event
  // estimation (1, 3), the path tracer's own estimator of those paths. Light tracing (3, 1)
  // is the noisiest and gets more passes. The 3% dimmer light must be told apart by the mean.
  Scene scene = small_scene("cornell-box.json", 24, 24);
  const Film nee = render(scene, "bdpt", 512, 4, strategy(1, 3, 2));
  const ImageMean reference = image_mean_with_error(nee);
  const double critical = testing::critical_z(0.01, 4);
  for (int s : {0, 2, 3}) {
    const int t = 4 - s;
    SCOPED_TRACE("s = " + std::to_string(s) + ", t = " + std::to_string(t));
    const Film film = render(scene, "bdpt", s == 0 ? 8192 : 2048, 5, strategy(s, t, 2));
    const FilmZTest z = film_z_test(
        film,
        [&](int x, int y, dvec3& value, dvec3& variance) {
          value = nee.mean(x, y);
          variance = nee.variance_of_mean(x, y);
        },
        0.01, 1e-4);
    // The join (2, 2) alone carries G's 1/d² unweighted: near the room's edges its per-pixel
    // variance is unbounded and its sample variance unreliable, so it is judged by the mean.
    if (s != 2) {
      EXPECT_GT(z.pass_fraction(), 0.998) << "worst |z| " << z.worst_z;
    }
    const ImageMean got = image_mean_with_error(film);
    const double z_mean = (got.mean.g - reference.mean.g) /
                          std::hypot(got.standard_error.g, reference.standard_error.g);
    EXPECT_LT(std::fabs(z_mean), critical) << got.mean.g << " vs " << reference.mean.g;
  }
  for (Shape& shape : scene.shapes) shape.emission *= 0.97f;
  const ImageMean dim = image_mean_with_error(render(scene, "bdpt", 512, 5, strategy(1, 3, 2)));
  EXPECT_GT(std::fabs(dim.mean.g - reference.mean.g) /
                std::hypot(dim.standard_error.g, reference.standard_error.g),
            critical);
}

// The power-heuristic weights of all strategies that can make one path sum to 1 (Veach
// 1997, eq. 10.9). The paths are camera subpaths of cornell-spheres that end on the light
// (mirror and glass make some vertices specular); each is cut at every (s, t), its light
// part rebuilt with the densities the light subpath would have given it, and weighted by
// mis_weight. `scale_density` multiplies the forward density of the first surface vertex
// before weighting: the broken input. Dropping the recursion's earlier sum in
// accumulate_mis_sums (S_j = r_j² m_j) also made this test fail, as it should.
std::vector<double> weight_sums_of_random_paths(float scale_density) {
  Scene scene = small_scene("cornell-spheres.json", 16, 16);
  const SceneView view(scene);
  const Camera camera(scene.camera);
  const LightSampler lights(view);
  const bdpt::SubpathSampler paths(view, camera, lights, false, 1);
  std::vector<double> sums;
  std::vector<bdpt::PathVertex> walk;
  bdpt::WalkCounters counters;
  for (uint64_t i = 0; i < 20000 && sums.size() < 300; ++i) {
    Sampler sampler(11, i, 0);
    paths.camera_subpath(16.0f * sampler.next_1d(), 16.0f * sampler.next_1d(), sampler, walk, 7,
                         counters);
    // The first vertex after the camera's first hit that lies on the light's emitting side.
    size_t end = 0;
    for (size_t k = 2; k < walk.size() && end == 0; ++k) {
      const vec3 back = glm::normalize(walk[k - 1].position() - walk[k].position());
      if (lights.light_of_emitter(walk[k].hit.emitter) >= 0 &&
          !is_black(paths.emitted(walk[k], back)))
        end = k;
    }
    if (end == 0) continue;
    std::vector<bdpt::PathVertex> x(walk.begin(), walk.begin() + static_cast<long>(end) + 1);
    x[1].pdf_forward *= scale_density;
    bdpt::accumulate_mis_sums(x, bdpt::SubpathKind::Camera);
    const int n = static_cast<int>(x.size());
    double sum = 0.0;
    for (int s = 0; s < n; ++s) {
      const int t = n - s;
      std::vector<bdpt::PathVertex> light(static_cast<size_t>(s));
      for (int k = 0; k < s; ++k) light[k] = x[static_cast<size_t>(n - 1 - k)];
      // Reversed, each vertex's predecessor is the other neighbour (PathVertex::to_before).
      for (int k = 1; k < s; ++k) bdpt::link_to_before(light[k], light[k - 1]);
      if (s > 0) {
        light[0].kind = bdpt::PathVertex::Kind::Light;
        light[0].delta = false;
        light[0].light = lights.light_of_emitter(light[0].hit.emitter);
        light[0].pdf_forward = paths.light_origin_pdf(light[0]);
      }
      for (int k = 1; k < s; ++k)
        light[k].pdf_forward =
            light[k - 1].delta
                ? 0.0f
                : paths.pdf(light[k - 1], k >= 2 ? &light[k - 2] : nullptr, light[k]);
      for (int k = 0; k + 2 < s; ++k)
        light[k].pdf_reverse =
            light[k + 1].delta ? 0.0f : paths.pdf(light[k + 1], &light[k + 2], light[k]);
      bdpt::accumulate_mis_sums(light, bdpt::SubpathKind::Light);
      // Strategies that would join at a specular vertex cannot make the path.
      if (s >= 2 && light[s - 1].delta) continue;
      if (t >= 2 && s >= 1 && x[static_cast<size_t>(t - 1)].delta) continue;
      bdpt::ConnectionEdge edge;
      if (s > 0) {
        bdpt::connection_edge(light[static_cast<size_t>(s - 1)], x[static_cast<size_t>(t - 1)],
                              edge);
        if (t == 1) edge.camera_pdf = camera.direction_pdf(-edge.unit);
      }
      sum += bdpt::mis_weight(paths, light.data(), s, x.data(), t, s == 1 ? &light[0] : nullptr,
                              &edge);
    }
    sums.push_back(sum);
  }
  return sums;
}

TEST(BdptMisWeights, SumToOneOverTheStrategiesOfRandomPaths) {
  const std::vector<double> sums = weight_sums_of_random_paths(1.0f);
  ASSERT_GE(sums.size(), 200u);
  for (double sum : sums) EXPECT_NEAR(sum, 1.0, 1e-3);
  // A density that the weights of one strategy see and the others do not.
  double worst = 0.0;
  for (double sum : weight_sums_of_random_paths(2.0f))
    worst = std::max(worst, std::fabs(sum - 1.0));
  EXPECT_GT(worst, 0.05);
}

// on_surface tests the normal's bits: a point (a normal of zeros, of either sign) is not on a
// surface; any other normal, however small, and a NaN one are, as `x != 0 || y != 0 || z != 0`
// says.
TEST(BdptPathVertex, OnSurfaceIsAnyNonZeroNormalComponent) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const auto on_surface = [](float x, float y, float z) {
    bdpt::PathVertex v;
    v.hit.geometric_normal = vec3(x, y, z);
    return v.on_surface();
  };
  EXPECT_FALSE(on_surface(0.0f, 0.0f, 0.0f));
  EXPECT_FALSE(on_surface(-0.0f, 0.0f, -0.0f));
  EXPECT_FALSE(on_surface(-0.0f, -0.0f, -0.0f));
  EXPECT_TRUE(on_surface(0.0f, -1.0f, 0.0f));
  EXPECT_TRUE(on_surface(-0.0f, -0.0f, 0x1p-149f));
  EXPECT_TRUE(on_surface(-0x1p-149f, 0.0f, 0.0f));
  EXPECT_TRUE(on_surface(0.0f, nan, 0.0f));
  EXPECT_TRUE(on_surface(0.6f, 0.0f, -0.8f));
}

TEST(Bdpt, RendersThePointLightCausticOfTheSppmPin) {
  // caustic-point's pin comes from SPPM (10^9 photons): the point light's caustic through the
  // glass sphere, which the path tracer cannot render. BDPT reaches it by light tracing and
  // joins at the floor. Measured: every pixel test passes, image mean within 0.05%. A 3%
  // dimmer light must fail the image mean, weights of 1 the pixel test.
  const Reference reference = pin("caustic-point.json");
  Scene scene = small_scene("caustic-point.json", 32, 32);
  dvec3 want(0.0);
  for (const dvec3& p : reference.mean.pixels) want += p;
  want /= static_cast<double>(reference.mean.pixels.size());
  const Film film = render(scene, "bdpt", 256, 2);
  const FilmZTest z = against_pin(film, reference, false);
  EXPECT_GT(z.pass_fraction(), 0.998) << "worst |z| " << z.worst_z;
  const dvec3 got = image_mean(film);
  for (int c = 0; c < 3; ++c) EXPECT_LT(std::fabs(got[c] / want[c] - 1.0), 0.01) << c;
  EXPECT_LT(against_pin(render(scene, "bdpt", 256, 2, {{"mis", "false"}}), reference, false)
                .pass_fraction(),
            0.9);
  for (PointLight& light : scene.point_lights) light.intensity *= 0.97f;
  const dvec3 dim = image_mean(render(scene, "bdpt", 256, 2));
  EXPECT_GT(std::fabs(dim.g / want.g - 1.0), 0.01) << "a 3% power error went unnoticed";
}

// Metropolis light transport (algorithms/mlt/) over the same bidirectional sample.
struct MltRun {
  Film film{1, 1};
  nlohmann::json stats;
};
MltRun render_mlt(const Scene& scene, int passes, uint64_t seed,
                  const std::map<std::string, std::string>& settings = {}, int threads = 0) {
  std::unique_ptr<tbb::global_control> limit;
  if (threads > 0)
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                  static_cast<size_t>(threads));
  const AlgorithmEntry& entry = find_algorithm("mlt");
  const SceneView view(scene);
  auto a = entry.create();
  a->prepare(view, Settings::resolve(entry.info().settings, settings, "mlt"), seed);
  MltRun run;
  run.film = Film(scene.camera.width, scene.camera.height);
  a->advance(run.film, passes);
  run.stats = a->stats();
  return run;
}

double luminance(const dvec3& c) {
  return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
}

// The pins' test of one kernel: the per-pixel Z-test with the film's own variance (a batch
// mean over the independent chains, metropolis_light_transport.h), the image mean, and b,
// each required to reject the image or b scaled by 0.97 (what a 3% error in b does).
//
// The image mean's error is not the per-pixel variances summed: one chain's pixels share its
// b̂_c and its path through the states, so they are correlated. The luminance of chain c's
// image mean is b̂_c itself (each mutation records weights that sum to 1 over y), so the
// luminance of the film's mean is the mean of b̂_c over the chains, and its standard error
// is their spread over √chains (stats.b_standard_error, chains − 1 degrees of freedom).
// Measured on the multiplexed kernel, 8 seeds: the per-pixel sum gave z with a spread of
// 2.0 over the seeds on caustic-point (3.4 at seed 3: a false alarm); the chains' spread is
// the honest error.
void expect_converges_to_the_pins(const std::map<std::string, std::string>& settings, int passes) {
  constexpr double kAlphaPerTest = 0.01 / 4;
  for (const char* file : {"cornell-box.json", "caustic-point.json"}) {
    SCOPED_TRACE(file);
    const Reference reference = pin(file);
    const Scene scene = small_scene(file, 32, 32);
    const MltRun run = render_mlt(scene, passes, 3, settings);
    ASSERT_EQ(run.film.total_nonfinite_samples(), 0u);
    const FilmZTest z = against_pin(run.film, reference, false);
    EXPECT_GT(z.pass_fraction(), 0.995) << "worst |z| " << z.worst_z;
    dvec3 want(0.0), want_variance(0.0);
    for (const dvec3& p : reference.mean.pixels) want += p;
    for (const dvec3& v : reference.variance_of_mean.pixels) want_variance += v;
    const double n = static_cast<double>(reference.mean.pixels.size());
    want /= n;
    const double got = luminance(image_mean_with_error(run.film).mean);
    const double got_error = run.stats.at("b_standard_error").get<double>();
    const double want_error =
        std::sqrt(0.2126 * 0.2126 * want_variance.r + 0.7152 * 0.7152 * want_variance.g +
                  0.0722 * 0.0722 * want_variance.b) /
        n;
    const double degrees = run.stats.at("chains").get<double>() - 1.0;
    auto p_mean = [&](double scale) {
      const double t = (scale * got - luminance(want)) /
                       std::sqrt(scale * scale * got_error * got_error + want_error * want_error);
      return stats::student_t_two_sided_p(t, degrees);
    };
    EXPECT_GT(p_mean(1.0), kAlphaPerTest) << got << " vs " << luminance(want);
    EXPECT_LT(p_mean(0.97), kAlphaPerTest) << "a 3% error in b went unnoticed";
    // b = ∫ y(u) du: the mean luminance of one sample of either kernel, which is the image's
    // mean luminance. The chains' bootstraps and large steps sample y independently; their
    // mean has a standard error of about the image's own.
    const double b = run.stats.at("b_estimate").get<double>();
    const double expected_b = luminance(want);
    EXPECT_NEAR(b, got, 1e-4 * got) << "the image's luminance is the chains' mean b";
    EXPECT_LT(std::fabs(b / expected_b - 1.0), 0.01) << b << " vs " << expected_b;
    EXPECT_GT(std::fabs(0.97 * b / expected_b - 1.0), 0.01);
    // The chain's acceptance is recorded: large steps are accepted less often than small.
    const double accepted = run.stats.at("acceptance_rate").get<double>();
    EXPECT_GT(accepted, 0.05);
    EXPECT_LT(accepted, 1.0);
    EXPECT_LT(run.stats.at("large_step_acceptance_rate").get<double>(),
              run.stats.at("small_step_acceptance_rate").get<double>());
  }
}

TEST(Mlt, ConvergesToThePinsAndItsNormalisationIsTheImageLuminance) {
  // Every strategy per mutation (the default).
  // Measured (256 passes, 32 x 32, 16 chains): image means 0.02% and 0.15% off the pins, b
  // 0.01% and 0.13% off the pins' mean luminance, 99.97% and 99.93% of the pixel tests pass
  // (worst |z| 5.1 and 5.7: 16 chains give the variance 15 degrees of freedom), acceptance
  // 0.91 and 0.83. Chains that share their random numbers are not independent, and their
  // spread understates the variance: with every chain on chain 0's mutation and acceptance
  // streams, caustic-point's pixel tests pass only 94.0% (worst |z| 10.6), and the test fails.
  expect_converges_to_the_pins({}, 256);
}

TEST(Mlt, MultiplexedConvergesToThePins) {
  // One strategy of one depth per mutation (Hachisuka et al. 2014), its contribution times
  // (d + 2) / p(d). A pass is about eight times cheaper and its samples of y far noisier
  // (one strategy, not the MIS combination of all), so b̂ needs more of them: at 2048 passes
  // the chains' spread of b̂ on caustic-point was too wide to reject the 3% error
  // (p = 0.049); 6144 passes take about 12 s on two cores. Mutations run by hand, each
  // failed: without the 1/p(d) factor (image 67% and 76% dark, 32% and 9% of the pixel tests
  // pass); with p(d) 10% too high at depth 1 alone (the image 2.3% and 3.2% dark: the image
  // mean and b tests fail on both scenes).
  expect_converges_to_the_pins({{"strategies_per_mutation", "one"}}, 6144);
}

TEST(Mlt, TheDepthDistributionsSharesOfTheUnitIntervalAreItsProbabilities) {
  // p(d) is what the multiplexed contribution divides by, so it must be exactly the measure
  // of the u that select d (path_depth_distribution.h): counted on a grid of 2^20 u, with
  // the pilot's light at depths 0, 2 and 3 only, for a limit of 6 bounces and for none.
  // Mutation run by hand: probability() with the floor of the next depth, φ(d + 1), fails
  // the shares for unlimited bounces.
  constexpr int kGrid = 1 << 20;
  for (const int64_t max_bounces : {int64_t{6}, int64_t{-1}}) {
    SCOPED_TRACE(max_bounces);
    const PathDepthDistribution depths({3.0, 0.0, 1.0, 0.5}, max_bounces);
    std::vector<double> share(64, 0.0);
    for (int i = 0; i < kGrid; ++i) {
      const auto choice = depths.sample((static_cast<float>(i) + 0.5f) / kGrid);
      ASSERT_GE(choice.depth, 0);
      ASSERT_LT(choice.depth, 64);
      if (max_bounces >= 0) {
        ASSERT_LE(choice.depth, max_bounces);
      }
      ASSERT_EQ(choice.probability, depths.probability(choice.depth));
      share[static_cast<size_t>(choice.depth)] += 1.0 / kGrid;
    }
    double total = 0.0;
    for (int64_t d = 0; d < 64; ++d) {
      EXPECT_NEAR(share[static_cast<size_t>(d)], depths.probability(d), 1e-5) << d;
      EXPECT_GT(depths.probability(d), max_bounces < 0 || d <= max_bounces ? 0.0 : -1.0) << d;
      total += depths.probability(d);
    }
    EXPECT_NEAR(total, 1.0, 1e-6);
    // The pilot's part: 90% of the choices in proportion to its luminance.
    EXPECT_NEAR(depths.probability(0) - depths.probability(1),
                0.9 * 3.0 / 4.5 + 0.1 * (max_bounces < 0 ? 0.25 - 0.1875 : 0.0), 1e-9);
  }
  EXPECT_EQ(PathDepthDistribution({}, 2).probability(3), 0.0);
  EXPECT_NEAR(PathDepthDistribution({}, 2).probability(1), 1.0 / 3.0, 1e-12);
}

TEST(Mlt, SameImageForOneAndTwoThreadsAndSplitAdvances) {
  for (const char* strategies : {"all", "one"}) {
    SCOPED_TRACE(strategies);
    const std::map<std::string, std::string> settings = {{"strategies_per_mutation", strategies}};
    const Scene scene = small_scene("cornell-spheres.json", 20, 20);
    const Film one = render_mlt(scene, 6, 5, settings, 1).film;
    const Film two = render_mlt(scene, 6, 5, settings, 2).film;
    const AlgorithmEntry& entry = find_algorithm("mlt");
    const SceneView view(scene);
    auto split = entry.create();
    split->prepare(view, Settings::resolve(entry.info().settings, settings, "mlt"), 5);
    Film film(20, 20);
    split->advance(film, 2);
    split->advance(film, 4);
    // Memory: at least the chains' histograms, one colour in double precision per pixel each.
    EXPECT_GE(split->stats().at("peak_bytes").get<uint64_t>(), 16u * 20u * 20u * sizeof(dvec3));
    for (int y = 0; y < 20; ++y) {
      for (int x = 0; x < 20; ++x) {
        ASSERT_EQ(one.mean(x, y), two.mean(x, y)) << x << "," << y;
        ASSERT_EQ(one.mean(x, y), film.mean(x, y)) << x << "," << y;
        ASSERT_EQ(one.pixel(x, y).samples, 16u) << "one sample per chain";
        ASSERT_EQ(one.pixel(x, y).sum_of_squares[1], film.pixel(x, y).sum_of_squares[1]);
      }
    }
  }
}

// door-ajar's point (its description): the light is out of the camera room's sight, so
// direct light (one bounce) reaches only the few pixels lit straight through the gap, while
// with every bounce the whole room is lit. With the door taken out of its frame, direct light
// through the open doorway reaches far more of the image.
double fraction_of_lit_pixels(const Film& film) {
  int lit = 0;
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) lit += luminance(film.mean(x, y)) > 0.0f;
  return static_cast<double>(lit) / (film.width() * film.height());
}

TEST(DoorAjar, TheLightReachesTheCameraRoomOnlyThroughTheGap) {
  const Scene scene = small_scene("door-ajar.json", 32, 32);
  const double direct =
      fraction_of_lit_pixels(render(scene, "path", 16, 1, {{"max_bounces", "1"}}));
  const double all = fraction_of_lit_pixels(render(scene, "bdpt", 32, 1));
  EXPECT_LT(direct, 0.15);
  EXPECT_GT(all, 0.98);  // the rest are pixels of the dark corners not yet reached
  Scene open = scene;
  std::erase_if(open.shapes,
                [&](const Shape& shape) { return open.materials[shape.material].name == "door"; });
  ASSERT_EQ(open.shapes.size() + 5, scene.shapes.size());
  const double open_direct =
      fraction_of_lit_pixels(render(open, "path", 16, 1, {{"max_bounces", "1"}}));
  EXPECT_GT(open_direct, 0.15) << "the door no longer makes a difference";
}

}  // namespace
}  // namespace gibench
