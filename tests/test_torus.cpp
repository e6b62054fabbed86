// The analytic torus (common/torus_geometry.h): the quartic root finder, the loader, and
// the intersection against certainties and against a finely tessellated torus, from far
// away and at grazing angles. A fixed-step root search (the mutation) must miss hits that
// the derivative-isolation solver finds.
#include <gtest/gtest.h>

#include <cmath>

#include "common/accel.h"
#include "common/input_error.h"
#include "common/rng.h"
#include "common/sampling.h"
#include "common/scene_loader.h"
#include "common/tile_renderer.h"
#include "common/torus_geometry.h"
#include "scene_builders.h"

namespace gibench {
namespace {

using testing::add_material;

const Torus kTorus{vec3(0.25f, -0.5f, 0.125f), 1.0f, 0.25f};

Scene torus_scene(bool tessellated) {
  Scene scene;
  add_material(scene, MaterialKind::Diffuse, Color(0.5f));
  Shape s;
  s.json_path = "test torus";
  if (tessellated) {
    s.kind = ShapeKind::Mesh;
    s.mesh = tessellate_torus(kTorus, 2048, 512);
  } else {
    s.kind = ShapeKind::Torus;
    s.torus = kTorus;
  }
  scene.shapes.push_back(s);
  return scene;
}

TEST(TorusRoots, QuarticWithKnownRoots) {
  // (x − 1)(x − 2)(x + 3)(x − 1.000001): two roots 1e-6 apart are both found.
  const double a = 1.0, b = 2.0, c = -3.0, d = 1.000001;
  const std::array<double, 5> coefficients = {
      a * b * c * d, -(a * b * c + a * b * d + a * c * d + b * c * d),
      a * b + a * c + a * d + b * c + b * d + c * d, -(a + b + c + d), 1.0};
  const std::vector<double> roots = polynomial_roots(coefficients, 4, -10.0, 10.0);
  ASSERT_EQ(roots.size(), 4u);
  EXPECT_NEAR(roots[0], -3.0, 1e-12);
  EXPECT_NEAR(roots[1], 1.0, 1e-9);
  EXPECT_NEAR(roots[2], 1.000001, 1e-9);
  EXPECT_NEAR(roots[3], 2.0, 1e-12);
}

TEST(TorusIntersection, AxisRayMissesAndEquatorRayHitsFourTimes) {
  // Along the axis through the hole: no hit. Along the equator through the centre: the
  // four crossings at ±(R − r) and ±(R + r).
  const Torus t{vec3(0.0f), 1.0f, 0.25f};
  EXPECT_TRUE(intersect_torus(t, vec3(0, -5, 0), vec3(0, 1, 0)).empty());
  const std::vector<double> hits = intersect_torus(t, vec3(-5, 0, 0), vec3(1, 0, 0));
  ASSERT_EQ(hits.size(), 4u);
  EXPECT_NEAR(hits[0], 5.0 - 1.25, 1e-12);
  EXPECT_NEAR(hits[1], 5.0 - 0.75, 1e-12);
  EXPECT_NEAR(hits[2], 5.0 + 0.75, 1e-12);
  EXPECT_NEAR(hits[3], 5.0 + 1.25, 1e-12);
  // A non-unit direction (instanced rays) scales t.
  const std::vector<double> scaled = intersect_torus(t, vec3(-5, 0, 0), vec3(2, 0, 0));
  ASSERT_EQ(scaled.size(), 4u);
  EXPECT_NEAR(scaled[0], 0.5 * (5.0 - 1.25), 1e-12);
}

// How rays are solved: the derivative-isolation solver, or (the mutation) a fixed-step
// search over 16 intervals of the chord that bisects sign changes, as naive ray marchers do.
enum class Solver { Isolation, FixedSteps };

std::optional<double> first_hit(const Torus& torus, const vec3& origin, const vec3& direction,
                                Solver solver) {
  if (solver == Solver::Isolation) {
    const std::vector<double> ts = intersect_torus(torus, origin, direction);
    if (ts.empty()) return std::nullopt;
    return ts.front();
  }
  const TorusQuartic q = torus_quartic(torus, origin, direction);
  if (!q.crosses_bounds) return std::nullopt;
  const auto f = [&](double s) {
    return (((q.c[4] * s + q.c[3]) * s + q.c[2]) * s + q.c[1]) * s + q.c[0];
  };
  constexpr int kSteps = 16;
  for (int i = 0; i < kSteps; ++i) {
    double a = q.s_min + (q.s_max - q.s_min) * i / kSteps;
    double b = q.s_min + (q.s_max - q.s_min) * (i + 1) / kSteps;
    if ((f(a) < 0.0) == (f(b) < 0.0)) continue;
    for (int k = 0; k < 100; ++k) {
      const double m = 0.5 * (a + b);
      ((f(m) < 0.0) == (f(a) < 0.0) ? a : b) = m;
    }
    const double t = (q.s_offset + a) / q.direction_length;
    if (t > 0.0) return t;
  }
  return std::nullopt;
}

struct GrazingResult {
  int rays = 0, missed = 0, off_surface = 0;
};

// Rays that cross the surface at a random point p at `elevation` radians below its tangent
// plane, starting 0.5 r before p (outside the solid): they must hit no later than p, on the
// surface.
GrazingResult grazing_sweep(float elevation, Solver solver) {
  GrazingResult result;
  Sampler sampler(77, static_cast<uint64_t>(elevation * 1e6f), 0);
  for (int i = 0; i < 4000; ++i) {
    const float phi = 2.0f * kPi * sampler.next_1d(), theta = 2.0f * kPi * sampler.next_1d();
    const vec3 p = torus_point(kTorus, phi, theta);
    const vec3 n = torus_normal(phi, theta);
    const vec3 tangent = glm::normalize(glm::cross(n, sampling::uniform_sphere(sampler.next_2d())));
    const vec3 d = glm::normalize(std::cos(elevation) * tangent - std::sin(elevation) * n);
    const float back = 0.5f * kTorus.minor_radius;
    const vec3 origin = p - back * d;
    if (torus_surface_distance(kTorus, glm::dvec3(origin)) <= 0.0) continue;  // started inside
    ++result.rays;
    const auto t = first_hit(kTorus, origin, d, solver);
    // Rounding of p, d and the origin moves the crossing by ~1e-7 / elevation along the ray.
    if (!t || *t > back + 1e-5 / elevation) {
      ++result.missed;
      continue;
    }
    const glm::dvec3 hit = glm::dvec3(origin) + *t * glm::dvec3(d);
    if (std::fabs(torus_surface_distance(kTorus, hit)) > 1e-9) ++result.off_surface;
  }
  return result;
}

TEST(TorusIntersection, GrazingRaysNeverMissAndHitOnTheSurface) {
  // Down to 1e-3 rad: a ray that low dips 1.25e-7 r into the tube, still above the ~3e-8
  // rounding of its float origin and direction; at 1e-4 (1.25e-9) the rounded ray may
  // honestly pass above the surface.
  for (const float elevation : {1e-1f, 1e-2f, 1e-3f}) {
    const GrazingResult r = grazing_sweep(elevation, Solver::Isolation);
    EXPECT_GT(r.rays, 1000) << elevation;
    EXPECT_EQ(r.missed, 0) << "of " << r.rays << " at elevation " << elevation;
    EXPECT_EQ(r.off_surface, 0) << "of " << r.rays << " at elevation " << elevation;
  }
}

TEST(TorusIntersection, MutationFixedStepSearchMissesGrazingHits) {
  int missed = 0;
  for (const float elevation : {1e-2f, 1e-3f})
    missed += grazing_sweep(elevation, Solver::FixedSteps).missed;
  EXPECT_GT(missed, 10);
}

TEST(TorusIntersection, RaysFromFarAwayThroughTheSolidAlwaysHit) {
  // Aimed at points inside the solid torus (half the tube radius from its core): a ray
  // through an interior point must cross the surface before it. Up to 1e4 R away, the
  // float direction's rounding (~1e-7 rad) moves the ray by under 1e-3 R, far less than the
  // 0.125 R margin.
  for (const float distance : {1e1f, 1e2f, 1e3f, 1e4f}) {
    Sampler sampler(99, static_cast<uint64_t>(distance), 0);
    int missed = 0, off_surface = 0;
    for (int i = 0; i < 2000; ++i) {
      const float phi = 2.0f * kPi * sampler.next_1d(), theta = 2.0f * kPi * sampler.next_1d();
      const Torus core{kTorus.center, kTorus.major_radius, 0.5f * kTorus.minor_radius};
      const vec3 target = torus_point(core, phi, theta);
      const vec3 origin = kTorus.center + distance * sampling::uniform_sphere(sampler.next_2d());
      const vec3 d = glm::normalize(target - origin);
      const auto t = first_hit(kTorus, origin, d, Solver::Isolation);
      if (!t || *t > glm::length(target - origin)) {
        ++missed;
        continue;
      }
      const glm::dvec3 hit = glm::dvec3(origin) + *t * glm::dvec3(d);
      if (std::fabs(torus_surface_distance(kTorus, hit)) > 1e-12 * distance + 1e-9) ++off_surface;
    }
    EXPECT_EQ(missed, 0) << distance;
    EXPECT_EQ(off_surface, 0) << distance;
  }
}

// Through the scene view (Embree user geometry): hits agree with a tessellation of
// 2048 × 512 vertices, whose faces are within its sagittas (r (1 − cos(π/512)) ≈ 4.7e-6
// across the tube, R (1 − cos(π/2048)) ≈ 1.2e-6 around the ring) of the surface.
TEST(TorusIntersection, AgreesWithAFinelyTessellatedTorus) {
  FlushDenormalsGuard guard;
  const Scene analytic_scene = torus_scene(false), mesh_scene = torus_scene(true);
  const SceneView analytic(analytic_scene), mesh(mesh_scene);
  Sampler sampler(5, 0, 0);
  int rays = 0, hit_mismatch = 0, distance_mismatch = 0;
  double worst_distance = 0.0;
  for (int i = 0; i < 20000; ++i) {
    // Half the rays from far away (1e3 R) at random points near the torus, half grazing
    // below the tangent plane at a surface point.
    Ray ray;
    float tolerance = 0.0f;  // set once the analytic hit's incidence is known
    if (i % 2 == 0) {
      const vec3 target =
          kTorus.center +
          vec3(1.5f, 0.5f, 1.5f) *
              (2.0f * vec3(sampler.next_1d(), sampler.next_1d(), sampler.next_1d()) - 1.0f);
      ray.origin = kTorus.center + 1e3f * sampling::uniform_sphere(sampler.next_2d());
      ray.direction = glm::normalize(target - ray.origin);
    } else {
      const float phi = 2.0f * kPi * sampler.next_1d(), theta = 2.0f * kPi * sampler.next_1d();
      // Elevations 3e-2 to 1e-1 (under 6 degrees): a ray at elevation e dips e^2 / (2 kappa)
      // = 1.1e-4 r or more below the surface (curvature kappa = 1 / r), well past the
      // tessellation's sagitta; at 1e-3 the dip (1.25e-7) is below the sagitta and the
      // inscribed mesh correctly misses what the analytic torus hits.
      const float elevation = std::pow(10.0f, -1.0f - 0.5f * sampler.next_1d());
      const vec3 n = torus_normal(phi, theta);
      const vec3 tangent =
          glm::normalize(glm::cross(n, sampling::uniform_sphere(sampler.next_2d())));
      ray.direction = glm::normalize(std::cos(elevation) * tangent - std::sin(elevation) * n);
      ray.origin = torus_point(kTorus, phi, theta) - 0.5f * kTorus.minor_radius * ray.direction;
      if (torus_surface_distance(kTorus, glm::dvec3(ray.origin)) <= 1e-4) continue;
    }
    ++rays;
    SurfaceHit a, m;
    const bool hit_a = analytic.intersect(ray, a), hit_m = mesh.intersect(ray, m);
    if (hit_a != hit_m) {
      ++hit_mismatch;
      continue;
    }
    if (!hit_a) continue;
    const double difference = std::fabs(double(a.t) - double(m.t));
    worst_distance = std::max(worst_distance, difference);
    EXPECT_LT(std::fabs(torus_surface_distance(kTorus, glm::dvec3(a.position))), 1e-6)
        << "analytic hit off the surface";
    // The mesh lies within its sagittas (4.7e-6 + 1.2e-6, doubled for margin) of the
    // surface; along the ray that is 1.2e-5 / |cos| at the hit's incidence, plus the float
    // rounding of t itself.
    const double incidence =
        std::max(std::fabs(glm::dot(a.geometric_normal, ray.direction)), 1e-3f);
    tolerance = static_cast<float>(1.2e-5 / incidence + 4e-7 * a.t);
    if (difference > tolerance) {
      ++distance_mismatch;
      continue;
    }
    EXPECT_GT(glm::dot(a.geometric_normal, m.geometric_normal), 0.999f);
  }
  // A ray can only disagree by grazing within the sagitta of the surface: rare.
  EXPECT_LE(hit_mismatch, rays / 1000) << "of " << rays;
  EXPECT_LE(distance_mismatch, rays / 1000) << "of " << rays << ", worst " << worst_distance;
}

TEST(TorusIntersection, SpawnedRaysDoNotHitTheirOwnPoint) {
  FlushDenormalsGuard guard;
  const Scene scene = torus_scene(false);
  const SceneView view(scene);
  Sampler sampler(11, 0, 0);
  int self_hits = 0, hits = 0;
  for (int i = 0; i < 2000; ++i) {
    Ray ray;
    ray.origin = kTorus.center + 5.0f * sampling::uniform_sphere(sampler.next_2d());
    ray.direction = glm::normalize(
        kTorus.center + vec3(1.0f, 0.0f, 0.0f) * (2.0f * sampler.next_1d() - 1.0f) - ray.origin);
    SurfaceHit hit;
    if (!view.intersect(ray, hit)) continue;
    ++hits;
    for (int k = 0; k < 20; ++k) {
      const vec3 d = sampling::uniform_sphere(sampler.next_2d());
      SurfaceHit again;
      if (view.intersect(view.spawn_ray(hit, d), again) && again.t < 1e-4f) ++self_hits;
    }
  }
  EXPECT_GT(hits, 500);
  EXPECT_EQ(self_hits, 0);
}

TEST(TorusLoader, ReadsAndRangeChecks) {
  const auto load_text = [](const std::string& shape) {
    const std::string file = ::testing::TempDir() + "/torus_test.json";
    FILE* f = std::fopen(file.c_str(), "w");
    std::fprintf(f,
                 R"({"format": 1, "camera": {"position": [0, 0, -5], "look_at": [0, 0, 0],
                 "fov_y": 40, "resolution": [8, 8]},
                 "materials": {"white": {"type": "diffuse", "albedo": [0.5, 0.5, 0.5]}},
                 "shapes": [%s]})",
                 shape.c_str());
    std::fclose(f);
    return load_scene(file);
  };
  const Scene scene = load_text(
      R"({"type": "torus", "material": "white", "center": [1, 2, 3], "major_radius": 2,
          "minor_radius": 0.5})");
  ASSERT_EQ(scene.shapes.size(), 1u);
  EXPECT_EQ(scene.shapes[0].kind, ShapeKind::Torus);
  EXPECT_EQ(scene.shapes[0].torus.center, vec3(1, 2, 3));
  EXPECT_EQ(scene.shapes[0].torus.major_radius, 2.0f);
  EXPECT_EQ(scene.shapes[0].torus.minor_radius, 0.5f);
  EXPECT_TRUE(required_features(scene).has(Feature::AnalyticTorus));
  EXPECT_THROW(load_text(R"({"type": "torus", "material": "white", "major_radius": 1,
                             "minor_radius": 1})"),
               InputError);
  EXPECT_THROW(load_text(R"({"type": "torus", "material": "white", "major_radius": -1,
                             "minor_radius": 0.5})"),
               InputError);
  EXPECT_THROW(load_text(R"({"type": "torus", "material": "white", "major_radius": 1,
                             "minor_radius": 0.5, "emission": [1, 1, 1]})"),
               InputError);
  try {
    load_text(R"({"type": "torus", "material": "white", "major_radius": 1, "minr_radius": 0.5})");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("minor_radius"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gibench
