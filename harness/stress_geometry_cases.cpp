// Stress cases on geometry and ray spawning (docs/testing.md, "Numerical robustness"): gaps
// and shells thinner than any fixed epsilon, grazing rays, a light almost on a surface, broken
// meshes, coincident surfaces, and geometry beyond Embree 3's precision.
#include <fmt/format.h>

#include <cmath>

#include "common/camera.h"
#include "common/input_error.h"
#include "common/scene_loader.h"
#include "common/statistics.h"
#include "common/torus_geometry.h"
#include "harness/stress_families.h"
#include "harness/stress_measure.h"

namespace gibench {

namespace {

Shape quad(const vec3& p0, const vec3& p1, const vec3& p2, const vec3& p3, uint32_t material) {
  Shape s;
  s.kind = ShapeKind::Mesh;
  s.json_path = "stress quad";
  s.mesh.positions = {p0, p1, p2, p3};
  s.mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  s.material = material;
  return s;
}

CameraDesc camera(const vec3& position, const vec3& direction, const vec3& up, float tan_half_fov,
                  int size) {
  CameraDesc c;
  c.position = position;
  c.direction = glm::normalize(direction);
  c.up = up;
  c.image_distance = 1.0f;
  c.top = c.right = tan_half_fov;
  c.bottom = c.left = -tan_half_fov;
  c.width = c.height = size;
  return c;
}

StressOutcome z_test_outcome(const FilmComparison& comparison) {
  StressOutcome out;
  out.figure_name = "fraction of pixel tests passing";
  out.figure = comparison.pass_fraction;
  out.threshold = ">= 0.9975";
  out.status = comparison.passed() ? StressStatus::Pass : StressStatus::Fail;
  out.detail = fmt::format("worst z {:.3g}", comparison.worst_z);
  return out;
}

// --- concentric spheres -------------------------------------------------------------------

StressOutcome run_concentric_spheres(const StressContext& context, const std::string& algorithm) {
  Scene scene = load_stress_scene(context, "concentric-spheres.json");
  // Mutation: the emitter just outside the shell, so its light is seen.
  if (context.mutate) scene.shapes[0].sphere.radius = 1.00008f;
  const StressRender render = stress_render(scene, algorithm, context.seed);
  StressOutcome out;
  out.figure_name = "mean image radiance (inner emitter: 100)";
  for (int c = 0; c < 3; ++c) out.figure = std::max(out.figure, film_mean(render.film, c).mean);
  out.threshold = "== 0 (exactly black)";
  out.status = out.figure == 0.0 ? StressStatus::Pass : StressStatus::Fail;
  return out;
}

// --- thin glass shell ---------------------------------------------------------------------

StressOutcome run_thin_shell(const StressContext& context, const std::string& algorithm) {
  Scene thin = load_stress_scene(context, "thin-glass-shell.json");
  Scene thick = thin;
  thick.shapes[1].sphere.radius = 0.999f;  // 1e-3 thick: resolved by any epsilon
  // Mutation: the inner surface missing, as a fixed epsilon larger than 1e-5 skips it.
  if (context.mutate) thin.shapes.erase(thin.shapes.begin() + 1);
  const Film reference = stress_render(thick, algorithm, context.seed).film;
  return z_test_outcome(
      compare_films(stress_render(thin, algorithm, context.seed).film, reference));
}

// --- grazing camera over a large plane ----------------------------------------------------

// A 1e6-wide diffuse plane (ρ = 0.5) under a directional light straight down with E = 2π:
// L = ρ/π · E · cos θ = 1 at every point (docs/testing.md, "Point light over a diffuse plane",
// with the light at infinity). The camera is 1 above it, looking 0.29° below the horizon with a
// field of view of 1.15°, so most rows of pixels meet the plane at under 1°, from 60 units away out
// to the horizon row, 5e5 away.
Scene grazing_scene(const StressContext&) {
  Scene scene;
  Material white;
  white.name = "white";
  white.albedo = Color(0.5f);
  scene.materials.push_back(white);
  const float r = 5e5f;
  scene.shapes.push_back(quad(vec3(-r, 0, -r), vec3(-r, 0, r), vec3(r, 0, r), vec3(r, 0, -r), 0));
  DirectionalLight light;
  light.direction = vec3(0.0f, -1.0f, 0.0f);
  light.irradiance = Color(2.0f * kPi);
  scene.directional_lights.push_back(light);
  scene.camera =
      camera(vec3(0.0f, 1.0f, 0.0f), vec3(0.0f, -0.005f, 1.0f), vec3(0.0f, 1.0f, 0.0f), 0.01f, 32);
  scene.metadata.name = "stress-grazing-plane";
  return scene;
}

StressOutcome run_grazing_plane(const StressContext& context, const std::string& algorithm) {
  Scene scene = grazing_scene(context);
  const StressRender render = stress_render(scene, algorithm, context.seed);
  // Mutation (a wrong light): tilted by 60°, so cos θ = 0.5 where 1 is expected.
  if (context.mutate) {
    scene.directional_lights[0].direction = glm::normalize(vec3(0.0f, -0.5f, std::sqrt(0.75f)));
  }
  const StressRender judged =
      context.mutate ? stress_render(scene, algorithm, context.seed) : render;
  // A pixel is judged when all four corner rays meet the plane well inside its edge
  // (expected 1) or all four point above the horizon (expected 0); the rest are mixed.
  const Camera cam(scene.camera);
  const float inside = 2.0f / 5e5f;  // direction slope that reaches the plane before r / 2
  double worst = 0.0;
  int judged_pixels = 0, grazing_pixels = 0;
  for (int y = 0; y < scene.camera.height; ++y) {
    for (int x = 0; x < scene.camera.width; ++x) {
      bool all_hit = true, all_miss = true;
      float steepest = 0.0f;
      for (int corner = 0; corner < 4; ++corner) {
        const Ray ray = cam.generate_ray(static_cast<float>(x + (corner & 1)),
                                         static_cast<float>(y + (corner >> 1)));
        const float slope = ray.direction.y / glm::length(vec2(ray.direction.x, ray.direction.z));
        all_hit = all_hit && slope < -inside;
        all_miss = all_miss && slope > 0.0f;
        steepest = std::min(steepest, slope);
      }
      if (!all_hit && !all_miss) continue;
      ++judged_pixels;
      if (all_hit && steepest > -0.02f) ++grazing_pixels;  // below ~1.1° to the plane
      const double expected = all_hit ? 1.0 : 0.0;
      const dvec3 mean = judged.film.mean(x, y);
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::fabs(mean[c] - expected));
    }
  }
  StressOutcome out;
  out.figure_name = "largest |pixel - analytic| over judged pixels";
  out.figure = worst;
  out.threshold = "<= 1e-4";
  out.status = worst <= 1e-4 ? StressStatus::Pass : StressStatus::Fail;
  out.detail = fmt::format("{} pixels judged, {} at under 1.1 degrees to the plane", judged_pixels,
                           grazing_pixels);
  return out;
}

// --- point light 1e-4 above a surface -----------------------------------------------------

// L(x, z) = ρ/π · I · cos θ / r² = ρ/π · I · h / r³ on the plane (docs/testing.md, "Point light
// over a diffuse plane"), and ∫∫ h / r³ dA over a rectangle is its solid angle seen from the light,
// with the closed form Ω(x, z) = atan(x z / (h √(x² + z² + h²))) for the rectangle [0, x] × [0, z]
// (the corner under the light). A pixel's expected mean is ρ/π · I · Ω_pixel / A_pixel.
constexpr float kLightHeight = 1e-4f;

Scene point_light_scene(const StressContext&) {
  Scene scene;
  Material white;
  white.name = "white";
  white.albedo = Color(0.5f);
  scene.materials.push_back(white);
  scene.shapes.push_back(quad(vec3(-1, 0, -1), vec3(-1, 0, 1), vec3(1, 0, 1), vec3(1, 0, -1), 0));
  PointLight light;
  light.position = vec3(0.0f, kLightHeight, 0.0f);
  light.intensity = Color(6e-7f);  // peak radiance ρ/π · I / h² ≈ 10
  scene.point_lights.push_back(light);
  // Looking straight down from 0.01: the image covers [-2e-3, 2e-3]² of the plane.
  scene.camera =
      camera(vec3(0.0f, 0.01f, 0.0f), vec3(0.0f, -1.0f, 0.0f), vec3(0.0f, 0.0f, 1.0f), 0.2f, 32);
  scene.metadata.name = "stress-point-light-near-surface";
  return scene;
}

double rectangle_solid_angle(double x, double z, double h) {
  return std::atan(x * z / (h * std::sqrt(x * x + z * z + h * h)));
}

StressOutcome run_point_light_near_surface(const StressContext& context,
                                           const std::string& algorithm) {
  const Scene scene = point_light_scene(context);
  const StressRender render = stress_render(scene, algorithm, context.seed);
  // Mutation (a wrong height): the expectation computed for the light at 2e-4.
  const double h = context.mutate ? 2.0 * kLightHeight : kLightHeight;
  const double intensity = scene.point_lights[0].intensity.x;
  const Camera cam(scene.camera);
  auto plane_point = [&](float px, float py) {
    const Ray ray = cam.generate_ray(px, py);
    const double t = -double(ray.origin.y) / double(ray.direction.y);
    return glm::dvec2(ray.origin.x + t * ray.direction.x, ray.origin.z + t * ray.direction.z);
  };
  const Film& film = render.film;
  const double alpha = stats::sidak_alpha(0.01, film.pixel_count() * 3);
  size_t passed = 0;
  double worst_z = 0.0;
  for (int y = 0; y < film.height(); ++y) {
    for (int x = 0; x < film.width(); ++x) {
      const glm::dvec2 a = plane_point(float(x), float(y)),
                       b = plane_point(float(x + 1), float(y + 1));
      const double omega = rectangle_solid_angle(b.x, b.y, h) - rectangle_solid_angle(a.x, b.y, h) -
                           rectangle_solid_angle(b.x, a.y, h) + rectangle_solid_angle(a.x, a.y, h);
      const double area = (b.x - a.x) * (b.y - a.y);
      const double expected = 0.5 / kPi * intensity * omega / area;
      const dvec3 mean = film.mean(x, y), variance = film.sample_variance(x, y);
      const double n = static_cast<double>(std::max<uint64_t>(film.pixel(x, y).samples, 1));
      for (int c = 0; c < 3; ++c) {
        const double z = std::fabs(mean[c] - expected) / std::sqrt(std::max(variance[c], 1e-4) / n);
        worst_z = std::max(worst_z, z);
        if (stats::normal_two_sided_p(z) > alpha) ++passed;
      }
    }
  }
  FilmComparison comparison;
  comparison.pass_fraction =
      static_cast<double>(passed) / static_cast<double>(film.pixel_count() * 3);
  comparison.worst_z = worst_z;
  return z_test_outcome(comparison);
}

// --- degenerate and sliver triangles; coincident coplanar quads ---------------------------

StressOutcome run_degenerate_triangles(const StressContext& context, const std::string& algorithm) {
  Scene scene = load_stress_scene(context, "degenerate-triangles.json");
  // Mutation: the floor's two real triangles dropped, leaving only the broken ones.
  if (context.mutate) {
    auto& triangles = scene.shapes[0].mesh.triangles;
    triangles.erase(triangles.begin(), triangles.begin() + 2);
  }
  StressOutcome out = z_test_outcome(compare_films(
      stress_render(scene, algorithm, context.seed).film, scale_base_film(context, algorithm)));
  out.detail += fmt::format(", {} zero-area triangles skipped by the loader",
                            scene.load_report.zero_area_triangles_skipped);
  return out;
}

StressOutcome run_coplanar_quads(const StressContext& context, const std::string& algorithm) {
  Scene scene = load_stress_scene(context, "coplanar-quads.json");
  // Mutation: two of the three coincident copies black; Embree reports one copy
  // consistently, so the mutation shows unless that is the third.
  if (context.mutate) {
    Material black;
    black.name = "black";
    black.albedo = Color(0.0f);
    scene.materials.push_back(black);
    scene.shapes[0].material = static_cast<uint32_t>(scene.materials.size() - 1);
    scene.shapes[1].material = scene.shapes[0].material;
  }
  return z_test_outcome(compare_films(stress_render(scene, algorithm, context.seed).film,
                                      scale_base_film(context, algorithm)));
}

// --- the analytic torus --------------------------------------------------------------------

// Camera rays through scenes/stress/torus.json (the torus tilted by an instance) against the
// same scene with the torus replaced by a 2048 × 512 tessellation, whose faces lie within
// 6e-6 of the surface: from its camera 40 units away, from 1e4 units away (the same view),
// and edge-on in the ring's plane, where every ray near the rim grazes the tube. A ray the
// analytic torus hits and the mesh does not is a phantom hit (or a graze within the
// tessellation's sagitta), the reverse a missed one; both hit → the distances agree within
// the sagitta along the ray. The same for every algorithm: it runs once.
StressOutcome run_analytic_torus(const StressContext& context, const std::string&) {
  const Scene analytic = load_stress_scene(context, "torus.json");
  Scene tessellated = analytic;
  for (Prototype& prototype : tessellated.prototypes)
    for (Shape& shape : prototype.shapes)
      if (shape.kind == ShapeKind::Torus) {
        // Mutation: a coarse 32 × 16 tessellation, whose flat facets miss and add hits.
        const int rings = context.mutate ? 32 : 2048, sides = context.mutate ? 16 : 512;
        shape.mesh = tessellate_torus(shape.torus, rings, sides);
        shape.kind = ShapeKind::Mesh;
      }
  const SceneView exact(analytic), mesh(tessellated);
  struct View {
    std::string label;
    CameraDesc camera;
  };
  std::vector<View> views;
  CameraDesc near_camera = analytic.camera;
  near_camera.width = near_camera.height = 256;
  views.push_back({"40 units", near_camera});
  CameraDesc far_camera = near_camera;
  const vec3 target(0.0f, 1.25f, 0.0f);
  far_camera.position = target + 250.0f * (near_camera.position - target);  // ~1e4 away
  for (float* extent : {&far_camera.left, &far_camera.right, &far_camera.top, &far_camera.bottom})
    *extent /= 250.0f;
  views.push_back({"1e4 units", far_camera});
  // The ring's plane contains the x axis (the instance rotates about x): look along x.
  views.push_back({"edge-on", camera(vec3(-8.0f, 1.25f, 0.0f), vec3(1.0f, 0.0f, 0.0f),
                                     vec3(0.0f, 1.0f, 0.0f), 0.2f, 256)});
  uint64_t rays = 0, phantom = 0, missed = 0, distance = 0, torus_hits = 0;
  for (const View& view : views) {
    const Camera cam(view.camera);
    for (int y = 0; y < view.camera.height; ++y)
      for (int x = 0; x < view.camera.width; ++x) {
        const Ray ray =
            cam.generate_ray(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f);
        SurfaceHit a, m;
        const bool hit_a = exact.intersect(ray, a), hit_m = mesh.intersect(ray, m);
        ++rays;
        // Only rays whose first hit is the torus (gold) in either scene are judged.
        const bool torus_a = hit_a && a.material->name == "gold";
        const bool torus_m = hit_m && m.material->name == "gold";
        if (!torus_a && !torus_m) continue;
        ++torus_hits;
        if (torus_a && !torus_m) {
          ++phantom;
        } else if (!torus_a && torus_m) {
          ++missed;
        } else {
          const double incidence =
              std::max(std::fabs(double(glm::dot(a.geometric_normal, ray.direction))), 1e-3);
          if (std::fabs(double(a.t) - double(m.t)) > 1.2e-5 / incidence + 4e-7 * double(a.t))
            ++distance;
        }
      }
  }
  StressOutcome out;
  out.figure_name = "fraction of torus rays that disagree with the tessellation";
  out.figure = static_cast<double>(phantom + missed + distance) /
               static_cast<double>(std::max<uint64_t>(torus_hits, 1));
  out.threshold = "<= 1e-3";
  out.status = out.figure <= 1e-3 ? StressStatus::Pass : StressStatus::Fail;
  out.detail =
      fmt::format("{} rays, {} on the torus: {} phantom, {} missed, {} at a different distance",
                  rays, torus_hits, phantom, missed, distance);
  return out;
}

// --- geometry beyond Embree 3's precision -------------------------------------------------

StressOutcome run_far_away(const StressContext& context, const std::string&) {
  // Mutation: a scene well inside the limit, which must load (so the case fails).
  const std::string file = context.mutate ? "scale-base.json" : "far-away.json";
  StressOutcome out;
  out.figure_name = "refused (1) or loaded (0)";
  out.threshold = "== 1, naming shapes[1] and the 1e10 limit";
  try {
    load_stress_scene(context, file);
    out.figure = 0.0;
    out.detail = file + " loaded";
  } catch (const InputError& e) {
    const std::string message = e.what();
    const bool names_it = message.find("shapes[1]") != std::string::npos &&
                          message.find("1e+10") != std::string::npos;
    out.figure = names_it ? 1.0 : 0.0;
    out.detail = message;
  }
  out.status = out.figure == 1.0 ? StressStatus::Pass : StressStatus::Fail;
  return out;
}

Scene concentric_scene(const StressContext& context) {
  return load_stress_scene(context, "concentric-spheres.json");
}
Scene shell_scene(const StressContext& context) {
  return load_stress_scene(context, "thin-glass-shell.json");
}
Scene degenerate_scene(const StressContext& context) {
  return load_stress_scene(context, "degenerate-triangles.json");
}
Scene coplanar_scene(const StressContext& context) {
  return load_stress_scene(context, "coplanar-quads.json");
}

}  // namespace

void add_geometry_cases(std::vector<StressCase>& cases) {
  cases.push_back({"concentric-spheres",
                   "geometry",
                   "emitter of radius 1 inside a diffuse shell of radius 1 + 4e-5: no light "
                   "leaks out (image exactly black)",
                   concentric_scene,
                   {},
                   run_concentric_spheres});
  cases.push_back({"thin-glass-shell",
                   "geometry",
                   "glass shell 1e-5 thick renders like the same shell 1e-3 thick (Z-test)",
                   shell_scene,
                   {},
                   run_thin_shell});
  cases.push_back({"grazing-plane",
                   "geometry",
                   "camera 1 above a 1e6-wide plane up to its horizon: every pixel fully on the "
                   "plane is the analytic 1, every pixel above the horizon 0 (|error| <= 1e-4)",
                   grazing_scene,
                   {},
                   run_grazing_plane});
  cases.push_back(
      {"point-light-1e-4",
       "geometry",
       "point light 1e-4 above a plane: pixels match the closed-form rho/pi I Omega/A (Z-test)",
       point_light_scene,
       {},
       run_point_light_near_surface,
       {{"radiosity",
         "radiosity shows one flat radiosity per patch (64 patches on the 2x2 plane, each 0.25 "
         "wide), which cannot resolve a 1/r^3 peak 1e-4 wide: meshing bias by design"}}});
  cases.push_back({"degenerate-triangles",
                   "geometry",
                   "zero-area and 1e7-aspect sliver triangles in the floor mesh: no NaN, image "
                   "matches the clean floor (Z-test)",
                   degenerate_scene,
                   {},
                   run_degenerate_triangles});
  cases.push_back({"coplanar-quads",
                   "geometry",
                   "floor given three times, exactly coincident: image matches a single floor "
                   "(Z-test)",
                   coplanar_scene,
                   {},
                   run_coplanar_quads});
  cases.push_back({"analytic-torus",
                   "geometry",
                   "analytic torus (quartic roots): camera rays from 40 and 1e4 units and "
                   "edge-on agree with a 2048x512 tessellation (<= 0.1% disagree)",
                   nullptr,
                   {},
                   run_analytic_torus});
  cases.push_back({"far-away-1e11",
                   "loader",
                   "geometry 1e11 from the origin is refused with a message naming the shape and "
                   "the limit",
                   nullptr,
                   {},
                   run_far_away});
}

}  // namespace gibench
