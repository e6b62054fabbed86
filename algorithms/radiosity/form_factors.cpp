#include "algorithms/radiosity/form_factors.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <array>
#include <numbers>

#include "common/sampling.h"
#include "common/tile_renderer.h"

namespace gibench::radiosity {

namespace {

// SceneView spawns rays from a SurfaceHit; only the point, its error and the geometric
// normal are read for that.
SurfaceHit as_hit(const ElementPoint& p) {
  SurfaceHit hit;
  hit.position = p.position;
  hit.position_error = p.error;
  hit.geometric_normal = p.normal;
  hit.shading_normal = p.normal;
  return hit;
}

PatchHit trace_to_patch(const SceneView& view, const PatchLocator& locator, const Ray& ray,
                        FormFactorCounters& counters) {
  counters.rays.fetch_add(1, std::memory_order_relaxed);
  SurfaceHit hit;
  if (!view.intersect(ray, hit)) return {};
  const PatchHit patch = locator.locate(hit, ray.direction);
  if (patch.patch < 0) counters.unlocated_hits.fetch_add(1, std::memory_order_relaxed);
  return patch;
}

}  // namespace

PatchHit shoot_ray_from_point(const SceneView& view, const PatchLocator& locator,
                              const ElementPoint& from, const vec3& direction,
                              FormFactorCounters& counters) {
  return trace_to_patch(view, locator, view.spawn_ray(as_hit(from), direction), counters);
}

PatchHit shoot_hemisphere_ray_from_point(const SceneView& view, const PatchLocator& locator,
                                         const ElementPoint& from, vec2 u,
                                         FormFactorCounters& counters) {
  const vec3 direction = Frame(from.normal).to_world(sampling::cosine_hemisphere(u));
  return shoot_ray_from_point(view, locator, from, direction, counters);
}

PatchHit shoot_hemisphere_ray(const SceneView& view, const PatchHierarchy& hierarchy,
                              const PatchLocator& locator, const Element& from, vec4 u,
                              FormFactorCounters& counters) {
  const ElementPoint origin = hierarchy.sample_point(from, vec2(u.x, u.y));
  return shoot_hemisphere_ray_from_point(view, locator, origin, vec2(u.z, u.w), counters);
}

namespace {

// Unoccluded form factor from a differential area at x (unit normal n) to a triangle, by
// Lambert's contour formula (Baum, Rushmeier & Winget 1989, "Improving radiosity solutions
// through the use of analytically determined form-factors", eq. 3):
//   F = 1/(2π) Σ_edges γ_e · n·(v_e × v_e+1)/|v_e × v_e+1|,
// after clipping the triangle to the half-space in front of x (Sutherland–Hodgman), so a
// receiver partly behind x's plane counts only where x can see it. Bounded by 1 even for a
// triangle that touches x's surface, which is why adjacent patches need no special case.
double point_to_triangle_form_factor(const vec3& x, const vec3& n, const vec3 (&corner)[3]) {
  std::array<dvec3, 4> polygon;
  int count = 0;
  const dvec3 origin(x), normal(n);
  for (int i = 0; i < 3; ++i) {
    const dvec3 a = dvec3(corner[i]) - origin, b = dvec3(corner[(i + 1) % 3]) - origin;
    const double da = glm::dot(a, normal), db = glm::dot(b, normal);
    if (da >= 0.0) polygon[static_cast<size_t>(count++)] = a;
    if ((da >= 0.0) != (db >= 0.0))
      polygon[static_cast<size_t>(count++)] = a + (da / (da - db)) * (b - a);
  }
  if (count < 3) return 0.0;
  double sum = 0.0;
  for (int i = 0; i < count; ++i) {
    const dvec3 a = glm::normalize(polygon[static_cast<size_t>(i)]);
    const dvec3 b = glm::normalize(polygon[static_cast<size_t>((i + 1) % count)]);
    const dvec3 c = glm::cross(a, b);
    const double length = glm::length(c);
    if (!(length > 0.0)) continue;
    const double gamma = std::atan2(length, glm::dot(a, b));
    sum += gamma * glm::dot(normal, c) / length;
  }
  return std::fabs(sum) / (2.0 * std::numbers::pi);
}

}  // namespace

PairFormFactor estimate_pair_form_factor(const SceneView& view, const PatchHierarchy& hierarchy,
                                         const Element& from, const Element& to, int samples,
                                         Sampler& sampler, FormFactorCounters& counters) {
  // F_ij = 1/A_i ∫_i F(dx → j) V dx: x uniform on i; to a triangle piece the inner integral
  // is Lambert's formula times the visibility of one point y on j; to a sphere cell it is
  // the point pair's kernel A_j cosθ_x cosθ_y / (π r²), which is bounded between points of
  // one sphere (cosθ_x = cosθ_y = r / 2R inside it).
  PairFormFactor out;
  const Surface& target = hierarchy.surfaces()[to.surface];
  const bool to_triangle = target.kind == Surface::Kind::Triangle;
  const vec3 target_normal =
      to_triangle ? (to.side == 0 ? target.normal : -target.normal) : vec3(0.0f);
  double visible = 0.0, unoccluded = 0.0;
  for (int s = 0; s < samples; ++s) {
    const ElementPoint x = hierarchy.sample_point(from, sampler.next_2d());
    const ElementPoint y = hierarchy.sample_point(to, sampler.next_2d());
    double term = 0.0;
    if (to_triangle) {
      // x must be in front of the receiving side of j.
      if (glm::dot(target_normal, x.position - to.corner[0]) <= 0.0f) continue;
      term = point_to_triangle_form_factor(x.position, x.normal, to.corner);
    } else {
      const vec3 d = y.position - x.position;
      const float r2 = glm::dot(d, d);
      if (!(r2 > 0.0f)) continue;
      const vec3 w = d / std::sqrt(r2);
      const float cos_x = glm::dot(x.normal, w), cos_y = -glm::dot(y.normal, w);
      if (cos_x <= 0.0f || cos_y <= 0.0f) continue;
      term = static_cast<double>(cos_x * cos_y * to.area) / static_cast<double>(kPi * r2);
    }
    if (!(term > 0.0)) continue;
    unoccluded += term;
    counters.rays.fetch_add(1, std::memory_order_relaxed);
    if (!view.occluded(view.spawn_ray_to(as_hit(x), y.position, y.normal, y.error)))
      visible += term;
  }
  out.with_visibility = static_cast<float>(visible / samples);
  out.unoccluded = static_cast<float>(unoccluded / samples);
  return out;
}

Color point_light_irradiance(const SceneView& view, const PatchHierarchy& hierarchy,
                             const Element& e, const PointLight& light, int samples,
                             Sampler& sampler, FormFactorCounters& counters) {
  double sum = 0.0;
  for (int s = 0; s < samples; ++s) {
    const ElementPoint y = hierarchy.sample_point(e, sampler.next_2d());
    const vec3 d = light.position - y.position;
    const float r2 = glm::dot(d, d);
    if (!(r2 > 0.0f)) continue;
    const float cos_y = glm::dot(y.normal, d) / std::sqrt(r2);
    if (cos_y <= 0.0f) continue;
    counters.rays.fetch_add(1, std::memory_order_relaxed);
    if (!view.occluded(view.spawn_ray_to(as_hit(y), light.position)))
      sum += static_cast<double>(cos_y / r2);
  }
  return light.intensity * static_cast<float>(sum / samples);
}

std::vector<Color> reflected_point_light_radiosity(const SceneView& view,
                                                   const PatchHierarchy& hierarchy, int samples,
                                                   uint64_t seed, FormFactorCounters& counters) {
  constexpr uint64_t kPointLightStream = 0x504c;
  const auto& lights = view.scene().point_lights;
  std::vector<Color> out(hierarchy.patch_count(), Color(0.0f));
  if (lights.empty()) return out;
  tbb::parallel_for(
      tbb::blocked_range<size_t>(0, out.size()), [&](const tbb::blocked_range<size_t>& r) {
        FlushDenormalsGuard guard;
        // Counted per task and added once: one counter shared by every ray of every thread
        // costs the threads a cache-line transfer per ray.
        FormFactorCounters task;
        for (size_t p = r.begin(); p != r.end(); ++p) {
          Color irradiance(0.0f);
          for (size_t l = 0; l < lights.size(); ++l) {
            Sampler sampler(seed, p, l, kPointLightStream);
            irradiance += point_light_irradiance(view, hierarchy, hierarchy.patch(p), lights[l],
                                                 samples, sampler, task);
          }
          out[p] = hierarchy.patch_albedo(p) * irradiance;
        }
        counters.rays.fetch_add(task.rays.load(), std::memory_order_relaxed);
        counters.unlocated_hits.fetch_add(task.unlocated_hits.load(), std::memory_order_relaxed);
      });
  return out;
}

}  // namespace gibench::radiosity
