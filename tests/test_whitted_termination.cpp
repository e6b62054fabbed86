// The Whitted-style ray tracer's termination criteria and their counters, determinism for any
// thread count and pass split, and its settings (algorithms/whitted/; the lecture's RayTrace).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "algorithms/whitted/whitted_ray_tracer.h"
#include "common/camera.h"
#include "common/input_error.h"
#include "common/scene_loader.h"
#include "scene_builders.h"
#include "whitted_fixtures.h"

namespace gibench {
namespace {

using testing::add_material;
using testing::cornell_spheres;
using testing::facing_quad;
using testing::make_camera;
using testing::PreparedTracer;
using testing::render;
using testing::render_with_stats;
using testing::RenderResult;
using testing::whitted_settings;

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
