// Stress cases on light transport and solvers (docs/testing.md, "Analytic scenes" and
// "Accumulation in double"): a furnace that almost never absorbs, extreme refractive indices, a
// million samples in one pixel, radiosity at ρ → 1 and with one patch, and photon maps at
// both ends of their size.
#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "algorithms/photon/photon_memory.h"
#include "common/input_error.h"
#include "common/scene_loader.h"
#include "common/statistics.h"
#include "common/stopwatch.h"
#include "harness/stress_families.h"
#include "harness/stress_measure.h"

namespace gibench {

namespace {

// The closed-sphere furnace (scenes/furnace.json): camera at the centre of a diffuse sphere
// of albedo ρ emitting Le = 1 on both sides, so L = Le / (1 − ρ) everywhere.
Scene furnace(const StressContext& context, float albedo, int size) {
  Scene scene = load_scene(context.scenes_folder / "furnace.json");
  scene.materials[0].albedo = Color(albedo);
  scene.camera.width = scene.camera.height = size;
  return scene;
}

StressOutcome mean_z_outcome(const Film& film, double expected, double seconds) {
  StressOutcome out;
  double worst = 0.0;
  for (int c = 0; c < 3; ++c) {
    const FilmMean m = film_mean(film, c);
    worst = std::max(worst, std::fabs(m.mean - expected) / std::max(m.standard_error, 1e-12));
    out.detail = fmt::format("image mean {:.6g} +- {:.2g} (expected {:g}), {:.2f} s", m.mean,
                             m.standard_error, expected, seconds);
  }
  const double critical = stats::normal_quantile(1.0 - 0.5 * stats::sidak_alpha(0.01, 3));
  out.figure_name = "|z| of the image mean against Le/(1 - rho)";
  out.figure = worst;
  out.threshold = fmt::format("<= {:.3f} (Sidak alpha 0.01 over 3 channels)", critical);
  out.status = worst <= critical ? StressStatus::Pass : StressStatus::Fail;
  return out;
}

// --- furnace at ρ = 0.999, no depth limit -------------------------------------------------

StressOutcome run_deep_furnace(const StressContext& context, const std::string& algorithm) {
  // Mutation: the sphere absorbs a little more (0.998) than the expectation assumes.
  const Scene scene = furnace(context, context.mutate ? 0.998f : 0.999f, 16);
  const StressRender render =
      stress_render(scene, algorithm, context.seed, {{"max_bounces", "-1"}}, 4);
  StressOutcome out = mean_z_outcome(render.film, 1.0 / (1.0 - 0.999), render.seconds);
  if (render.seconds > 60.0) {
    out.status = StressStatus::Fail;
    out.detail += " (over the 60 s limit)";
  }
  return out;
}

// --- refractive indices 1.0001 and 4.0 ----------------------------------------------------

// The smooth-dielectric furnace (docs/testing.md): a non-absorbing glass sphere under a uniform
// background of radiance 1 renders as exactly 1 everywhere, whatever its index; at n = 4
// most light is trapped by total internal reflection (critical angle 14.5°), at 1.0001 the
// Fresnel reflectance is ~1e-9 and refraction bends by under 0.01°.
Scene glass_furnace(float ior) {
  Scene scene;
  Material glass;
  glass.name = "glass";
  glass.kind = MaterialKind::Dielectric;
  glass.albedo = Color(1.0f);
  glass.ior = ior;
  scene.materials.push_back(glass);
  Shape sphere;
  sphere.kind = ShapeKind::Sphere;
  sphere.json_path = "stress glass sphere";
  sphere.sphere = {vec3(0.0f), 1.0f};
  scene.shapes.push_back(sphere);
  scene.background = Color(1.0f);
  CameraDesc& c = scene.camera;
  c.position = vec3(0.0f, 0.0f, -4.0f);
  c.direction = vec3(0.0f, 0.0f, 1.0f);
  c.top = c.right = 0.3f;
  c.bottom = c.left = -0.3f;
  c.width = c.height = 16;
  scene.metadata.name = "stress-glass-furnace";
  return scene;
}

StressOutcome run_extreme_ior(const StressContext& context, const std::string& algorithm) {
  StressOutcome out;
  out.figure_name = "lowest fraction of pixel tests passing (expected 1 everywhere)";
  out.threshold = ">= 0.9975";
  out.figure = 1.0;
  for (const float ior : {1.0001f, 4.0f}) {
    const Scene scene = glass_furnace(ior);
    const StressRender render = stress_render(scene, algorithm, context.seed);
    const Film& film = render.film;
    // Mutation (a wrong answer): expect 1.02 instead of 1.
    const double expected = context.mutate ? 1.02 : 1.0;
    const double alpha = stats::sidak_alpha(0.01, film.pixel_count() * 3);
    size_t passed = 0;
    double worst_error = 0.0;
    for (int y = 0; y < film.height(); ++y)
      for (int x = 0; x < film.width(); ++x) {
        const dvec3 mean = film.mean(x, y), variance = film.sample_variance(x, y);
        const double n = static_cast<double>(std::max<uint64_t>(film.pixel(x, y).samples, 1));
        for (int c = 0; c < 3; ++c) {
          // The variance floor is 1e-6 here, not 1e-4: the answer is exact, and with n = 16
          // the 1e-4 floor would accept a 5% error.
          const double z =
              std::fabs(mean[c] - expected) / std::sqrt(std::max(variance[c], 1e-6) / n);
          if (stats::normal_two_sided_p(z) > alpha) ++passed;
          worst_error = std::max(worst_error, std::fabs(mean[c] - expected));
        }
      }
    const double fraction =
        static_cast<double>(passed) / static_cast<double>(film.pixel_count() * 3);
    out.parts.push_back({{"ior", ior}, {"pass_fraction", fraction}, {"worst_error", worst_error}});
    if (fraction <= out.figure) {
      out.figure = fraction;
      out.detail = fmt::format("worst: ior {:g}, largest |pixel - 1| = {:.3g}", ior, worst_error);
    }
  }
  out.status = out.figure >= 0.9975 ? StressStatus::Pass : StressStatus::Fail;
  return out;
}

// --- a million samples in one pixel -------------------------------------------------------

// The film's double accumulation (common/film.h) against a Neumaier-compensated sum of the
// same samples (Neumaier 1974, improving Kahan 1965): one pixel seeing the whole base scene
// (its lamp at 1e4 times the walls) gets 1e6 samples, one pass at a time so every sample's
// value is known.
class NeumaierSum {
 public:
  void add(double x) {
    const double t = sum_ + x;
    compensation_ += std::fabs(sum_) >= std::fabs(x) ? (sum_ - t) + x : (x - t) + sum_;
    sum_ = t;
  }
  double value() const { return sum_ + compensation_; }

 private:
  double sum_ = 0.0, compensation_ = 0.0;
};

StressOutcome run_million_samples(const StressContext& context, const std::string& algorithm) {
  Scene scene = load_stress_scene(context, "scale-base.json");
  scene.shapes[2].emission = Color(8e4f);
  scene.camera.width = scene.camera.height = 1;
  PreparedAlgorithm runner(scene, algorithm, context.seed);
  constexpr int kSamples = 1000000;
  Film accumulated(1, 1), one(1, 1);
  NeumaierSum reference;
  float naive = 0.0f;  // the mutation: a single-precision accumulator
  for (int i = 0; i < kSamples; ++i) {
    one.clear();
    runner.advance(one, 1);
    const double value = one.mean(0, 0).x;
    accumulated.add_sample(0, 0, Color(static_cast<float>(value)));
    reference.add(static_cast<double>(static_cast<float>(value)));
    naive += static_cast<float>(value);
  }
  const double expected = reference.value() / kSamples;
  const double got =
      context.mutate ? static_cast<double>(naive) / kSamples : accumulated.mean(0, 0).x;
  StressOutcome out;
  out.figure_name = "relative error of the film mean against the compensated sum";
  out.figure = std::fabs(got - expected) / std::fabs(expected);
  out.threshold = "<= 1e-12";
  out.status = out.figure <= 1e-12 ? StressStatus::Pass : StressStatus::Fail;
  out.detail = fmt::format(
      "mean {:.9g} over {} samples; a float accumulator is off by {:.2g}", expected, kSamples,
      std::fabs(static_cast<double>(naive) / kSamples - expected) / std::fabs(expected));
  return out;
}

// --- radiosity at ρ → 1 and with a single patch -------------------------------------------

// One emitting quad of one patch filling the view: F_11 = 0 for a flat patch, so B = E and
// every pixel shows Le = 1 exactly (nothing to divide by zero, no interreflection to solve).
Scene single_patch_scene() {
  Scene scene;
  Material white;
  white.name = "white";
  white.albedo = Color(0.5f);
  scene.materials.push_back(white);
  Shape quad;
  quad.kind = ShapeKind::Mesh;
  quad.json_path = "stress single patch";
  quad.mesh.positions = {vec3(-2, -2, 0), vec3(-2, 2, 0), vec3(2, 2, 0), vec3(2, -2, 0)};
  quad.mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  quad.emission = Color(1.0f);  // front side (p1 − p0) × (p2 − p0) = −z, towards the camera
  scene.shapes.push_back(quad);
  CameraDesc& c = scene.camera;
  c.position = vec3(0.0f, 0.0f, -2.0f);
  c.direction = vec3(0.0f, 0.0f, 1.0f);
  c.top = c.right = 0.5f;
  c.bottom = c.left = -0.5f;
  c.width = c.height = 8;
  return scene;
}

StressOutcome run_radiosity_limit(const StressContext& context, const std::string& algorithm) {
  StressOutcome out;
  out.figure_name = "largest relative error of the image mean";
  out.figure = 0.0;
  // ρ = 0.999 (expected Le/(1 − ρ) = 1000): progressive shooting needs ~7000 rounds to bring
  // the unshot power to 1e-3 of its start; Cohen's ambient term (Cohen et al. 1988, eq. 7)
  // stands for the unshot light and is exact in a closed sphere, where every form factor
  // is A_j / A. One patch: B = E exactly.
  struct Variant {
    Scene scene;
    std::map<std::string, std::string> settings;
    double expected, tolerance;
    std::string label;
  };
  // Mutation: the expectations for an albedo 0.1% lower and an emission 0.1% higher.
  const double rho = context.mutate ? 0.998 : 0.999;
  const std::vector<Variant> variants = {
      {furnace(context, 0.999f, 8),
       {{"patches", "64"}, {"ambient_correction", "true"}},
       1.0 / (1.0 - rho),
       1e-2,
       "rho 0.999, 64 patches, ambient term"},
      {single_patch_scene(),
       {{"patches", "1"}},
       context.mutate ? 1.001 : 1.0,
       1e-6,
       "one quad, one patch"},
  };
  out.threshold = "<= 1e-2 (rho 0.999) and <= 1e-6 (one patch)";
  bool all = true;
  double worst_ratio = -1.0;
  for (const Variant& v : variants) {
    const StressRender render = stress_render(v.scene, algorithm, context.seed, v.settings);
    const double mean = film_mean(render.film, 0).mean;
    const double error = std::fabs(mean - v.expected) / v.expected;
    out.parts.push_back({{"variant", v.label},
                         {"image_mean", mean},
                         {"expected", v.expected},
                         {"relative_error", error},
                         {"seconds", render.seconds},
                         {"relative_residual", render.stats.value("relative_residual", -1.0)}});
    all = all && error <= v.tolerance;
    if (error / v.tolerance > worst_ratio) {
      worst_ratio = error / v.tolerance;
      out.figure = error;
      out.detail =
          fmt::format("worst: {}: image mean {:.6g}, expected {:.6g}", v.label, mean, v.expected);
    }
  }
  out.status = all ? StressStatus::Pass : StressStatus::Fail;
  return out;
}

// --- photon maps with one photon and with more than memory holds --------------------------

std::string photon_setting(const std::string& algorithm) {
  return algorithm == "sppm" ? "photons_per_pass" : "global_photons";
}

StressOutcome run_one_photon(const StressContext& context, const std::string& algorithm) {
  const Scene scene = load_stress_scene(context, "scale-base.json");
  std::map<std::string, std::string> settings = {{photon_setting(algorithm), "1"}};
  if (algorithm == "photon") settings["caustic_photons"] = "1";
  // Mutation: zero photons, which the settings must refuse (so the case fails).
  if (context.mutate) settings[photon_setting(algorithm)] = "0";
  StressOutcome out;
  out.figure_name = "finite, non-negative image from one photon (1) or not (0)";
  out.threshold = "== 1";
  try {
    const StressRender render = stress_render(scene, algorithm, context.seed, settings);
    double lowest = 0.0;
    for (int y = 0; y < render.film.height(); ++y)
      for (int x = 0; x < render.film.width(); ++x) {
        const dvec3 m = render.film.mean(x, y);
        lowest = std::min({lowest, m.x, m.y, m.z});
      }
    out.figure = lowest >= 0.0 ? 1.0 : 0.0;
    out.detail = fmt::format("stats {}", render.stats.dump());
  } catch (const std::exception& e) {
    out.figure = 0.0;
    out.detail = e.what();
  }
  if (out.detail.size() > 300) out.detail = out.detail.substr(0, 300) + "...";
  out.status = out.figure == 1.0 ? StressStatus::Pass : StressStatus::Fail;
  return out;
}

StressOutcome run_too_many_photons(const StressContext& context, const std::string& algorithm) {
  const Scene scene = load_stress_scene(context, "scale-base.json");
  // Ten times what the machine could hold (at least 1e9), so the estimate must refuse it;
  // the mutation asks for 1000 photons, which must not be refused.
  const uint64_t available = available_memory_bytes();
  const uint64_t too_many = std::max<uint64_t>(1000000000, 10 * (available / kPhotonPeakBytes + 1));
  const std::string count = context.mutate ? "1000" : std::to_string(too_many);
  StressOutcome out;
  out.figure_name = "refused up front with the estimate (1) or not (0)";
  out.threshold = "== 1, in under 1 s";
  const Stopwatch stopwatch;
  try {
    stress_render(scene, algorithm, context.seed, {{photon_setting(algorithm), count}}, 1);
    out.figure = 0.0;
    out.detail = count + " photons were not refused";
  } catch (const InputError& e) {
    const double seconds = stopwatch.seconds();
    const std::string message = e.what();
    const bool explained =
        message.find("GB") != std::string::npos && message.find("available") != std::string::npos;
    out.figure = explained && seconds < 1.0 ? 1.0 : 0.0;
    out.detail = message;
  }
  out.status = out.figure == 1.0 ? StressStatus::Pass : StressStatus::Fail;
  return out;
}

Scene furnace_scene(const StressContext& context) {
  return furnace(context, 0.999f, 16);
}
Scene glass_scene(const StressContext&) {
  return glass_furnace(4.0f);
}
Scene base_scene(const StressContext& context) {
  return load_stress_scene(context, "scale-base.json");
}

}  // namespace

void add_transport_cases(std::vector<StressCase>& cases) {
  cases.push_back({"furnace-0.999-unlimited",
                   "transport",
                   "closed furnace, albedo 0.999, max_bounces = -1: image mean = 1000 (Z-test), "
                   "in under 60 s",
                   furnace_scene,
                   {"path"},
                   run_deep_furnace});
  cases.push_back({"ior-1.0001-and-4",
                   "transport",
                   "glass sphere of index 1.0001 and 4 under a uniform sky of 1: every pixel 1 "
                   "(per-pixel Z-test)",
                   glass_scene,
                   {},
                   run_extreme_ior,
                   {{"whitted",
                     "Whitted truncates the ray tree at max_depth = 16 and at weights below "
                     "min_contribution = 1e-3 (biased by design); at n = 4 most light is "
                     "trapped inside for many more bounces"}}});
  cases.push_back({"million-samples-one-pixel",
                   "transport",
                   "1e6 samples in one pixel: film mean = Neumaier-compensated sum (relative "
                   "<= 1e-12)",
                   base_scene,
                   {"path"},
                   run_million_samples});
  cases.push_back({"radiosity-rho-0.999-and-one-patch",
                   "solver",
                   "sphere furnace at rho 0.999 with the ambient term within 1% of Le/(1 - rho); "
                   "a single patch shows exactly B = E",
                   furnace_scene,
                   {"radiosity"},
                   run_radiosity_limit});
  cases.push_back({"one-photon",
                   "solver",
                   "photon maps from a single photon: a finite, non-negative image",
                   base_scene,
                   {"photon", "sppm"},
                   run_one_photon});
  cases.push_back({"photons-beyond-memory",
                   "solver",
                   "more photons than memory holds: refused up front naming the estimate and "
                   "the available memory",
                   base_scene,
                   {"photon", "sppm"},
                   run_too_many_photons});
}

}  // namespace gibench
