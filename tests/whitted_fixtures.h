// What the Whitted ray tracer's tests share: settings, a prepared tracer, renders with their
// stats, surface points and facing quads built in code, a log-log slope for convergence
// rates, and cornell-spheres at a test's resolution.
#pragma once

#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "algorithms/whitted/whitted_ray_tracer.h"
#include "common/frame.h"
#include "common/scene_loader.h"
#include "scene_builders.h"

namespace gibench::testing {

inline constexpr double kPiDouble = 3.14159265358979323846;

inline Settings whitted_settings(const std::map<std::string, std::string>& values) {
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
inline RenderResult render_with_stats(const Scene& scene, int spp, uint64_t seed,
                                      const std::map<std::string, std::string>& values) {
  PreparedTracer prepared(scene, values, seed);
  Film film(scene.camera.width, scene.camera.height);
  prepared.tracer.advance(film, spp);
  return {std::move(film), prepared.tracer.stats()};
}

// A surface point for direct-light estimates without rendering: exact position (zero
// rounding error), one normal for both geometric and shading.
inline SurfaceHit surface_point(const vec3& position, const vec3& normal,
                                const Material& material) {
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
inline Shape facing_quad(const vec3& center, const vec3& normal, float half_size,
                         uint32_t material) {
  const Frame frame(glm::normalize(normal));
  const vec3 s = frame.s * half_size, t = frame.t * half_size;
  Shape quad = make_quad(center - s - t, center + s - t, center + s + t, center - s + t, material);
  const vec3 front = glm::cross(quad.mesh.positions[1] - quad.mesh.positions[0],
                                quad.mesh.positions[2] - quad.mesh.positions[0]);
  if (glm::dot(front, normal) < 0.0f) std::swap(quad.mesh.positions[1], quad.mesh.positions[3]);
  return quad;
}

// Least-squares slope of log(y) against log(x).
inline double log_log_slope(const std::vector<double>& x, const std::vector<double>& y) {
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

// cornell-spheres at resolution × resolution.
inline Scene cornell_spheres(int resolution) {
  Scene scene = load_scene(std::string(GIBENCH_SCENES_DIR) + "/cornell-spheres.json");
  scene.camera.width = resolution;
  scene.camera.height = resolution;
  return scene;
}

}  // namespace gibench::testing
