// Radiosity (algorithms/radiosity/) against closed forms (docs/testing.md): form factors of
// configurations with known values, reciprocity and closure, the inside-a-sphere solution,
// the falling residual, convergence to the path tracer as patches shrink, and the feature
// model. Each statistical test is paired with a broken input it must reject.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <optional>

#include "algorithms/radiosity/form_factors.h"
#include "algorithms/radiosity/patch_locator.h"
#include "algorithms/radiosity/progressive_solver.h"
#include "algorithms/radiosity/radiosity.h"
#include "analytic_scenes.h"
#include "common/camera.h"
#include "common/sampling.h"
#include "common/scene_loader.h"
#include "scene_builders.h"
#include "statistical_checks.h"

namespace gibench {
namespace {

using radiosity::ElementPoint;
using radiosity::FormFactorCounters;
using radiosity::PatchHierarchy;
using radiosity::PatchLocator;
using radiosity::ProgressiveSolver;
using testing::add_material;
using testing::critical_z;
using testing::make_camera;
using testing::make_quad;
using testing::make_sphere;
using testing::render;

// Every form-factor z-test in this file shares one family-wise α = 0.01.
constexpr size_t kFormFactorTests = 7;
constexpr uint64_t kRays = 400000;  // 400,000 per configuration (docs/testing.md, "Form factors")

struct Estimate {
  double mean = 0.0, standard_error = 0.0;
};

// A Bernoulli estimate: the fraction of rays that reached the target.
Estimate bernoulli(uint64_t hits, uint64_t rays) {
  const double f = static_cast<double>(hits) / static_cast<double>(rays);
  return {f, std::sqrt(std::max(f * (1.0 - f), 1e-12) / static_cast<double>(rays))};
}

bool within_error(const Estimate& e, double expected) {
  return std::fabs(e.mean - expected) < critical_z(0.01, kFormFactorTests) * e.standard_error;
}

// Surfaces [0, split) form the source, [split, end) the target; every surface is one patch
// per side (target_patches = 1 never subdivides). Rays leave the source's front side,
// spread over its triangles by area.
struct TwoSurfaces {
  Scene scene;
  uint32_t split = 0;
};

// F from the source to the target by hemisphere shooting; `direction` overrides the
// cosine-distributed direction (for mutations).
Estimate shoot_form_factor(const TwoSurfaces& setup, uint64_t rays, uint64_t seed,
                           bool uniform_directions = false) {
  const SceneView view(setup.scene);
  const PatchHierarchy hierarchy(setup.scene, 1);
  const PatchLocator locator(hierarchy);
  FormFactorCounters counters;
  double source_area = 0.0;
  for (uint32_t s = 0; s < setup.split; ++s)
    source_area += hierarchy.element(hierarchy.roots(s, 0)[0]).area;
  uint64_t hits = 0, cast = 0;
  for (uint32_t s = 0; s < setup.split; ++s) {
    const auto& e = hierarchy.element(hierarchy.roots(s, 0)[0]);
    const uint64_t n =
        static_cast<uint64_t>(std::llround(static_cast<double>(rays) * e.area / source_area));
    for (uint64_t r = 0; r < n; ++r) {
      Sampler sampler(seed, s, r);
      const ElementPoint x = hierarchy.sample_point(e, sampler.next_2d());
      const vec2 u = sampler.next_2d();
      vec3 local = sampling::cosine_hemisphere(u);
      if (uniform_directions) {
        local = sampling::uniform_sphere(u);
        local.z = std::fabs(local.z);
      }
      const auto hit = radiosity::shoot_ray_from_point(view, locator, x,
                                                       Frame(x.normal).to_world(local), counters);
      ++cast;
      if (hit.patch >= 0 && hierarchy.patch(static_cast<size_t>(hit.patch)).surface >= setup.split)
        ++hits;
    }
  }
  EXPECT_EQ(counters.unlocated_hits.load(), 0u);
  return bernoulli(hits, cast);
}

TwoSurfaces parallel_unit_squares() {
  TwoSurfaces t;
  add_material(t.scene, MaterialKind::Diffuse, Color(0.5f));
  t.scene.shapes.push_back(
      make_quad(vec3(0, 0, 0), vec3(1, 0, 0), vec3(1, 1, 0), vec3(0, 1, 0), 0));
  t.scene.shapes.push_back(
      make_quad(vec3(0, 0, 1), vec3(0, 1, 1), vec3(1, 1, 1), vec3(1, 0, 1), 0));
  t.split = 2;
  return t;
}

TwoSurfaces perpendicular_unit_squares() {
  TwoSurfaces t;
  add_material(t.scene, MaterialKind::Diffuse, Color(0.5f));
  t.scene.shapes.push_back(
      make_quad(vec3(0, 0, 0), vec3(1, 0, 0), vec3(1, 1, 0), vec3(0, 1, 0), 0));
  // x = 0 plane, sharing the edge x = z = 0, facing +x.
  t.scene.shapes.push_back(
      make_quad(vec3(0, 0, 0), vec3(0, 1, 0), vec3(0, 1, 1), vec3(0, 0, 1), 0));
  t.split = 2;
  return t;
}

// A disk as a fan of `segments` equal triangles, facing +z (or −z when `down`).
Shape disk(vec3 center, float radius, bool down, int segments = 512) {
  Shape s = make_quad(vec3(0), vec3(1, 0, 0), vec3(1, 1, 0), vec3(0, 1, 0), 0);
  s.mesh.positions = {center};
  s.mesh.triangles.clear();
  for (int k = 0; k < segments; ++k) {
    const float phi = kTwoPi * static_cast<float>(k) / static_cast<float>(segments);
    s.mesh.positions.push_back(center + radius * vec3(std::cos(phi), std::sin(phi), 0.0f));
  }
  for (uint32_t k = 0; k < static_cast<uint32_t>(segments); ++k) {
    const uint32_t a = 1 + k, b = 1 + (k + 1) % static_cast<uint32_t>(segments);
    s.mesh.triangles.push_back(down ? glm::uvec3(0, b, a) : glm::uvec3(0, a, b));
  }
  return s;
}

TEST(RadiosityFormFactor, ParallelUnitSquares) {
  const Estimate f = shoot_form_factor(parallel_unit_squares(), kRays, 1);
  EXPECT_TRUE(within_error(f, 0.19982)) << f.mean << " ± " << f.standard_error;
  // Mutation: directions uniform over the hemisphere instead of cosine-weighted (a missing
  // cosine) must be rejected.
  const Estimate broken = shoot_form_factor(parallel_unit_squares(), kRays, 1, true);
  EXPECT_FALSE(within_error(broken, 0.19982)) << broken.mean;
}

TEST(RadiosityFormFactor, PerpendicularSquaresSharingAnEdge) {
  const Estimate f = shoot_form_factor(perpendicular_unit_squares(), kRays, 2);
  EXPECT_TRUE(within_error(f, 0.20004)) << f.mean << " ± " << f.standard_error;
  const Estimate broken = shoot_form_factor(perpendicular_unit_squares(), kRays, 2, true);
  EXPECT_FALSE(within_error(broken, 0.20004)) << broken.mean;
}

TEST(RadiosityFormFactor, CoaxialDisks) {
  TwoSurfaces t;
  add_material(t.scene, MaterialKind::Diffuse, Color(0.5f));
  t.scene.shapes.push_back(disk(vec3(0.0f), 1.0f, false));
  t.scene.shapes.push_back(disk(vec3(0.0f, 0.0f, 1.0f), 1.0f, true));
  t.split = static_cast<uint32_t>(t.scene.shapes[0].mesh.triangles.size());
  const Estimate f = shoot_form_factor(t, kRays, 3);
  EXPECT_TRUE(within_error(f, (3.0 - std::sqrt(5.0)) / 2.0)) << f.mean << " ± " << f.standard_error;
}

TEST(RadiosityFormFactor, DifferentialAreaToCoaxialDisk) {
  Scene scene;
  add_material(scene, MaterialKind::Diffuse, Color(0.5f));
  const float radius = 1.0f, height = 2.0f;
  scene.shapes.push_back(disk(vec3(0.0f, 0.0f, height), radius, true));
  const SceneView view(scene);
  const PatchHierarchy hierarchy(scene, 1);
  const PatchLocator locator(hierarchy);
  FormFactorCounters counters;
  ElementPoint point;
  point.normal = vec3(0.0f, 0.0f, 1.0f);
  uint64_t hits = 0;
  for (uint64_t r = 0; r < kRays; ++r) {
    Sampler sampler(4, 0, r);
    hits += radiosity::shoot_hemisphere_ray_from_point(view, locator, point, sampler.next_2d(),
                                                       counters)
                        .patch >= 0
                ? 1
                : 0;
  }
  const Estimate f = bernoulli(hits, kRays);
  const double expected = radius * radius / (radius * radius + height * height);
  EXPECT_TRUE(within_error(f, expected)) << f.mean << " ± " << f.standard_error;
}

TEST(RadiosityFormFactor, PairEstimatorMatchesParallelSquares) {
  // The point-pair estimator (Lambert's formula to the receiving triangle, point visibility),
  // averaged over many calls.
  const TwoSurfaces t = parallel_unit_squares();
  const SceneView view(t.scene);
  const PatchHierarchy hierarchy(t.scene, 1);
  FormFactorCounters counters;
  double sum = 0.0, sum_sq = 0.0;
  const int calls = 400;
  for (int c = 0; c < calls; ++c) {
    // F from square A to square B: the sum over B's two triangles, averaged over A's.
    double f = 0.0;
    for (uint32_t from = 0; from < 2; ++from)
      for (uint32_t to = 2; to < 4; ++to) {
        Sampler sampler(5, static_cast<uint64_t>(c), from * 4 + to);
        f += 0.5 * radiosity::estimate_pair_form_factor(
                       view, hierarchy, hierarchy.element(hierarchy.roots(from, 0)[0]),
                       hierarchy.element(hierarchy.roots(to, 0)[0]), 1000, sampler, counters)
                       .with_visibility;
      }
    sum += f;
    sum_sq += f * f;
  }
  const double mean = sum / calls;
  const double se = std::sqrt((sum_sq / calls - mean * mean) / (calls - 1));
  EXPECT_TRUE(within_error({mean, se}, 0.19982)) << mean << " ± " << se;
}

TEST(RadiosityFormFactor, Reciprocity) {
  // A unit square and a 2 × 1 rectangle at right angles: A_i F_ij = A_j F_ji.
  TwoSurfaces forward;
  add_material(forward.scene, MaterialKind::Diffuse, Color(0.5f));
  const Shape square = make_quad(vec3(0, 0, 0), vec3(1, 0, 0), vec3(1, 1, 0), vec3(0, 1, 0), 0);
  const Shape wide =
      make_quad(vec3(0, 0, 0.5f), vec3(0, 2, 0.5f), vec3(0, 2, 1.5f), vec3(0, 0, 1.5f), 0);
  forward.scene.shapes = {square, wide};
  forward.split = 2;
  TwoSurfaces backward = forward;
  backward.scene.shapes = {wide, square};
  const Estimate f_ij = shoot_form_factor(forward, kRays, 6);
  const Estimate f_ji = shoot_form_factor(backward, kRays, 7);
  const double a_i = 1.0, a_j = 2.0;
  const double difference = a_i * f_ij.mean - a_j * f_ji.mean;
  const double se = std::hypot(a_i * f_ij.standard_error, a_j * f_ji.standard_error);
  EXPECT_LT(std::fabs(difference), critical_z(0.01, kFormFactorTests) * se)
      << f_ij.mean << " vs " << f_ji.mean;
  EXPECT_GT(f_ij.mean, 0.05);  // the configuration actually exchanges light
}

// A closed box (inward-facing walls) with a block inside, meshed into many patches.
Scene closed_room() {
  Scene scene;
  add_material(scene, MaterialKind::Diffuse, Color(0.5f));
  const auto box = [&](vec3 lo, vec3 hi, bool inward) {
    const vec3 c[8] = {{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z},
                       {lo.x, hi.y, lo.z}, {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z},
                       {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}};
    const int faces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                             {3, 7, 6, 2}, {0, 4, 7, 3}, {1, 2, 6, 5}};  // outward
    for (const auto& f : faces) {
      if (inward) {
        scene.shapes.push_back(make_quad(c[f[3]], c[f[2]], c[f[1]], c[f[0]], 0));
      } else {
        scene.shapes.push_back(make_quad(c[f[0]], c[f[1]], c[f[2]], c[f[3]], 0));
      }
    }
  };
  box(vec3(0.0f), vec3(3.0f, 2.0f, 2.5f), true);
  box(vec3(1.0f, 0.3f, 0.8f), vec3(1.7f, 1.2f, 1.5f), false);  // off the floor
  return scene;
}

TEST(RadiosityMesh, LocatorFindsThePatchOfEveryPoint) {
  // A point drawn on a patch, arriving from the side the patch faces, must be located back
  // in that patch (triangle pieces and sphere cells, several levels deep).
  Scene scene = closed_room();
  scene.shapes.push_back(make_sphere(vec3(2.2f, 1.0f, 1.2f), 0.4f, 0));
  const PatchHierarchy hierarchy(scene, 300);
  const PatchLocator locator(hierarchy);
  size_t wrong = 0;
  for (size_t p = 0; p < hierarchy.patch_count(); ++p) {
    const auto& e = hierarchy.patch(p);
    for (uint64_t k = 0; k < 4; ++k) {
      Sampler sampler(9, p, k);
      const ElementPoint x = hierarchy.sample_point(e, sampler.next_2d());
      if (locator.locate(x.position, -x.normal).patch != static_cast<int32_t>(p)) ++wrong;
    }
  }
  // Points within rounding of a patch edge may land in the neighbour: a handful at most.
  EXPECT_LE(wrong, hierarchy.patch_count() / 100) << "of " << 4 * hierarchy.patch_count();
  EXPECT_GT(hierarchy.patch_count(), 1000u);
}

TEST(RadiosityMesh, InstancesAreMeshedInWorldSpace) {
  // A prototype (a unit quad and a sphere of radius 0.5) placed twice: scaled by 2 and
  // rotated, and translated. Patch areas are world areas; every camera hit is located.
  Scene scene = closed_room();
  Prototype prototype;
  prototype.name = "thing";
  prototype.shapes.push_back(
      make_quad(vec3(0, 0, 0), vec3(0.3f, 0, 0), vec3(0.3f, 0, 0.3f), vec3(0, 0, 0.3f), 0));
  prototype.shapes.push_back(make_sphere(vec3(0.0f), 0.1f, 0));
  prototype.shapes.back().emission = Color(1.0f);
  scene.prototypes.push_back(prototype);
  Instance scaled;
  scaled.object_to_world =
      glm::rotate(glm::translate(mat4(1.0f), vec3(0.5f, 1.5f, 0.5f)), 0.4f, vec3(0, 1, 0)) *
      glm::scale(mat4(1.0f), vec3(2.0f));
  Instance moved;
  moved.object_to_world = glm::translate(mat4(1.0f), vec3(2.3f, 1.6f, 1.9f));
  scene.instances = {scaled, moved};
  scene.camera = make_camera(vec3(1.5f, 1.0f, 0.2f), vec3(0.0f, 0.1f, 1.0f), 70.0f, 24, 24);
  const PatchHierarchy with_instances(scene, 64);
  Scene without = scene;
  without.instances.clear();
  const PatchHierarchy room_only(without, 64);
  const double instanced_area = 2.0 * (4.0 + 1.0) * (0.09 + 4.0 * kPi * 0.01);  // two sides
  EXPECT_NEAR(with_instances.total_area() - room_only.total_area(), instanced_area,
              1e-4 * instanced_area);
  const AlgorithmEntry& entry = find_algorithm("radiosity");
  const SceneView view(scene);
  auto a = entry.create();
  a->prepare(view, Settings::resolve(entry.info().settings, {{"patches", "64"}}, "radiosity"), 2);
  Film film(scene.camera.width, scene.camera.height);
  a->advance(film, 2);
  EXPECT_EQ(a->stats()["unlocated_camera_hits"], 0u);
  EXPECT_EQ(a->stats()["solver_stats"]["unlocated_hits"], 0u);
  EXPECT_GT(a->stats()["residual"].get<double>(), 0.0);
  // An ellipsoid (a sphere under non-uniform scale) is refused, not approximated.
  scene.instances[1].object_to_world = glm::scale(mat4(1.0f), vec3(1.0f, 2.0f, 1.0f));
  EXPECT_THROW(PatchHierarchy(scene, 64), std::runtime_error);
}

TEST(RadiosityMesh, CoincidentCopiesAreMeshedOnce) {
  // The room's first face given three more times, exactly coincident: the same quad,
  // reversed winding, and split along the other diagonal (coincident_surfaces.h).
  const Scene room = closed_room();
  const PatchHierarchy once(room, 300);
  EXPECT_EQ(once.coincident_surfaces(), 0u);  // a quad's halves only touch
  Scene copies = room;
  const auto& p = room.shapes[0].mesh.positions;
  copies.shapes.push_back(room.shapes[0]);
  copies.shapes.push_back(make_quad(p[3], p[2], p[1], p[0], 0));
  copies.shapes.push_back(make_quad(p[1], p[2], p[3], p[0], 0));
  const PatchHierarchy thrice(copies, 300);
  EXPECT_EQ(thrice.coincident_surfaces(), 8u);
  EXPECT_EQ(thrice.unmeshed_surfaces(), 6u);
  // The same mesh as the room alone: same patches, same numbering (and random streams).
  ASSERT_EQ(thrice.patch_count(), once.patch_count());
  EXPECT_EQ(thrice.elements().size(), once.elements().size());
  // A hit on any copy lands in the original's patch.
  const PatchLocator locator(thrice);
  const uint32_t room_primitives = 2 * static_cast<uint32_t>(room.shapes.size());
  size_t wrong = 0, tried = 0;
  for (size_t patch = 0; patch < thrice.patch_count(); ++patch) {
    const auto& e = thrice.patch(patch);
    if (e.surface > 1) continue;  // the first face's two triangles
    Sampler sampler(5, patch, 0);
    const ElementPoint x = thrice.sample_point(e, sampler.next_2d());
    for (uint32_t primitive = room_primitives; primitive < room_primitives + 6; ++primitive) {
      // Only where a ray can hit that copy: inside its triangle.
      const Shape& copy = copies.shapes[room.shapes.size() + (primitive - room_primitives) / 2];
      const glm::uvec3 t = copy.mesh.triangles[(primitive - room_primitives) % 2];
      const vec3 c[3] = {copy.mesh.positions[t.x], copy.mesh.positions[t.y],
                         copy.mesh.positions[t.z]};
      const vec3 face = glm::cross(c[1] - c[0], c[2] - c[0]);
      bool inside = true;
      for (int k = 0; k < 3; ++k)
        inside =
            inside && glm::dot(glm::cross(c[(k + 1) % 3] - c[k], x.position - c[k]), face) > 0.0f;
      if (!inside) continue;
      SurfaceHit hit;
      hit.position = x.position;
      hit.primitive = primitive;
      ++tried;
      if (locator.locate(hit, -x.normal).patch != static_cast<int32_t>(patch)) ++wrong;
    }
  }
  EXPECT_GT(tried, 60u);
  EXPECT_LE(wrong, tried / 100);
  // Mutation: a parallel copy 1e-3 off the face is another surface, meshed on its own.
  Scene offset = room;
  Shape lifted = room.shapes[0];
  const vec3 n = glm::normalize(glm::cross(p[1] - p[0], p[2] - p[0]));
  for (vec3& q : lifted.mesh.positions) q += 1e-3f * n;
  offset.shapes.push_back(lifted);
  const PatchHierarchy apart(offset, 300);
  EXPECT_EQ(apart.coincident_surfaces(), 0u);
  EXPECT_GT(apart.patch_count(), once.patch_count());
  // A copy shifted by half the face along one edge overlaps half of it: coincident, but it
  // owns the other half and is meshed.
  Scene half = room;
  Shape shifted = room.shapes[0];
  const vec3 along = 0.5f * (p[1] - p[0]);
  for (vec3& q : shifted.mesh.positions) q += along;
  half.shapes.push_back(shifted);
  const PatchHierarchy overlapping(half, 300);
  EXPECT_GT(overlapping.coincident_surfaces(), 0u);
  EXPECT_EQ(overlapping.unmeshed_surfaces(), 0u);
}

TEST(RadiosityFormFactor, ClosureInAClosedRoom) {
  // Σ_j F_ij = 1 for every patch inside a closed room: every ray from every patch lands on
  // a patch (no escape through cracks, no hit the locator cannot place).
  const Scene scene = closed_room();
  const SceneView view(scene);
  const PatchHierarchy hierarchy(scene, 128);
  const PatchLocator locator(hierarchy);
  FormFactorCounters counters;
  ASSERT_GT(hierarchy.patch_count(), 400u);
  size_t tested = 0;
  for (size_t p = 0; p < hierarchy.patch_count(); p += 5) {
    const auto& e = hierarchy.patch(p);
    // Inside faces only: the room's front sides and the block's front sides.
    if (e.side != 0) continue;
    uint64_t landed = 0;
    const uint64_t rays = 200;
    for (uint64_t r = 0; r < rays; ++r) {
      Sampler sampler(8, p, r);
      const vec2 a = sampler.next_2d(), b = sampler.next_2d();
      landed += radiosity::shoot_hemisphere_ray(view, hierarchy, locator, e, vec4(a, b), counters)
                            .patch >= 0
                    ? 1
                    : 0;
    }
    EXPECT_EQ(landed, rays) << "patch " << p;
    ++tested;
  }
  EXPECT_GT(tested, 30u);
  EXPECT_EQ(counters.unlocated_hits.load(), 0u);
}

// Inside a closed diffuse sphere F_ij = A_j / A for every pair of patches, so with emission
// Le_i on some patches L_i = Le_i + ρ/(1 − ρ)·(area-mean of Le) (docs/testing.md).
struct SphereRun {
  std::vector<double> radiance;  // L_i of the inside patches
  std::vector<double> expected;
};

SphereRun inside_sphere(float albedo, float closed_form_albedo, uint64_t seed) {
  Scene scene;
  add_material(scene, MaterialKind::Diffuse, Color(albedo));
  scene.shapes.push_back(make_sphere(vec3(0.5f, -1.0f, 2.0f), 3.0f, 0));
  const SceneView view(scene);
  const PatchHierarchy hierarchy(scene, 128);
  const PatchLocator locator(hierarchy);
  ProgressiveSolver::Options options;
  options.rays_per_shot = 1024;
  options.convergence_threshold = 1e-4;
  options.seed = seed;
  // Le = 1 on the inside patches above z = 0.5 (a polar cap of a quarter of the area).
  options.emission.assign(hierarchy.patch_count(), Color(0.0f));
  double emitted_area = 0.0;
  for (size_t p = 0; p < hierarchy.patch_count(); ++p) {
    const auto& e = hierarchy.patch(p);
    if (e.side == 1 && e.z0 >= 0.5f) {
      options.emission[p] = Color(kPi);
      emitted_area += e.area;
    }
  }
  ProgressiveSolver solver(view, hierarchy, locator, options);
  solver.shoot(1000000);
  EXPECT_LE(solver.residual(), 1e-4 * solver.initial_residual());
  const double mean_le = emitted_area / (hierarchy.total_area() / 2.0);
  const double rho = closed_form_albedo;
  SphereRun run;
  for (size_t p = 0; p < hierarchy.patch_count(); ++p) {
    if (hierarchy.patch(p).side != 1) continue;
    run.radiance.push_back(solver.radiosity()[p].g / kPi);
    run.expected.push_back(options.emission[p].g / kPi + rho / (1.0 - rho) * mean_le);
  }
  return run;
}

// Per-patch test over independent solves: each patch's mean over the seeds against its
// closed form, with the spread pooled over all patches (the noise is alike for all).
// Returns the largest |z| and the critical |z| over the patches.
std::pair<double, double> sphere_max_z(float albedo, float closed_form_albedo) {
  const int seeds = 5;
  std::vector<SphereRun> runs;
  for (int s = 0; s < seeds; ++s) runs.push_back(inside_sphere(albedo, closed_form_albedo, 40 + s));
  const size_t n = runs[0].radiance.size();
  double pooled = 0.0;
  std::vector<double> means(n, 0.0);
  for (size_t i = 0; i < n; ++i) {
    for (const SphereRun& r : runs) means[i] += r.radiance[i] / seeds;
    for (const SphereRun& r : runs) pooled += std::pow(r.radiance[i] - means[i], 2.0);
  }
  const double sd = std::sqrt(pooled / static_cast<double>(n * (seeds - 1)));
  double max_z = 0.0;
  for (size_t i = 0; i < n; ++i)
    max_z = std::max(max_z, std::fabs(means[i] - runs[0].expected[i]) / (sd / std::sqrt(seeds)));
  return {max_z, critical_z(0.01, n)};
}

TEST(RadiositySolver, InsideSphereMatchesClosedForm) {
  const auto [max_z, limit] = sphere_max_z(0.5f, 0.5f);
  EXPECT_LT(max_z, limit);
  // Mutation: a 3% darker sphere against the unmodified closed form must fail.
  const auto [broken_z, broken_limit] = sphere_max_z(0.485f, 0.5f);
  EXPECT_GT(broken_z, broken_limit);
}

// A diffuse sphere of albedo ρ in 32 patches per side, for the ambient-term tests: the
// solver's options with the ambient term on, and the area mean of the inside's radiosity.
struct AmbientSphere {
  explicit AmbientSphere(float albedo) {
    add_material(scene, MaterialKind::Diffuse, Color(albedo));
    scene.shapes.push_back(make_sphere(vec3(0.0f), 1.0f, 0));
    view.emplace(scene);
    hierarchy.emplace(scene, 32);
    locator.emplace(*hierarchy);
    options.rays_per_shot = 4096;
    options.ambient_correction = true;
    for (size_t p = 0; p < hierarchy->patch_count(); ++p)
      if (inside(p)) inside_area += hierarchy->patch_area(p);
  }
  bool inside(size_t p) const { return hierarchy->patch(p).side == 1; }
  double inside_mean(const std::vector<Color>& b) const {
    double sum = 0.0;
    for (size_t p = 0; p < b.size(); ++p)
      if (inside(p)) sum += b[p].g * hierarchy->patch_area(p);
    return sum / inside_area;
  }
  ProgressiveSolver solver() const {
    return ProgressiveSolver(*view, *hierarchy, *locator, options);
  }

  Scene scene;
  std::optional<SceneView> view;
  std::optional<PatchHierarchy> hierarchy;
  std::optional<PatchLocator> locator;
  ProgressiveSolver::Options options;
  double inside_area = 0.0;
};

TEST(RadiositySolver, AmbientTermBringsAnEarlyImageCloserToTheSolution) {
  // Cohen et al. 1988, eq. 7: after a few shots, B + ρ·ambient is nearer the converged
  // area-mean radiosity than B alone.
  AmbientSphere sphere(0.8f);
  sphere.options.emission.assign(sphere.hierarchy->patch_count(), Color(0.0f));
  double emitted = 0.0;
  for (size_t p = 0; p < sphere.hierarchy->patch_count(); ++p) {
    if (sphere.inside(p) && sphere.hierarchy->patch(p).z0 >= 0.5f) {
      sphere.options.emission[p] = Color(1.0f);
      emitted += sphere.hierarchy->patch_area(p);
    }
  }
  ProgressiveSolver solver = sphere.solver();
  solver.shoot(12);
  // Converged area mean inside: mean E / (1 − ρ).
  const double expected = emitted / sphere.inside_area / (1.0 - 0.8);
  const double without = sphere.inside_mean(solver.radiosity());
  const double with = sphere.inside_mean(solver.patch_radiosity());
  EXPECT_LT(std::fabs(with - expected), 0.5 * std::fabs(without - expected))
      << without << " " << with << " " << expected;
}

// A closed sphere emitting on both sides (the white furnace): the outside's emission leaves
// into nothing, so the ambient term must average over the inside only. Averaged over both
// sides, as Cohen et al.'s closed-room formula would, it came out half of what is unshot
// inside, and at ρ = 0.9 after a few shots the image sat near half of L = E / (1 − ρ).
TEST(RadiositySolver, AmbientTermLeavesOutLightThatEscapesAClosedEmitter) {
  AmbientSphere sphere(0.9f);
  sphere.options.emission.assign(sphere.hierarchy->patch_count(), Color(1.0f));  // both sides
  ProgressiveSolver solver = sphere.solver();
  // Every outside patch shoots first (equal power, lower index) and its rays leave; then
  // a few inside patches shoot.
  size_t outside = 0;
  for (size_t p = 0; p < sphere.hierarchy->patch_count(); ++p) outside += !sphere.inside(p);
  solver.shoot(outside + 8);
  const double with = sphere.inside_mean(solver.patch_radiosity());
  const double without = sphere.inside_mean(solver.radiosity());
  const double expected = 1.0 / (1.0 - 0.9);
  EXPECT_LT(without, 0.5 * expected);  // far from converged: the term has work to do
  EXPECT_NEAR(with, expected, 0.02 * expected) << "without the term: " << without;
}

// Point lights are shot directly to the patches: the power they give a square of half-size
// a under a light at height h is ρ·I·Ω, with Ω = 4 asin(a² / (a² + h²)) the square's solid
// angle seen from above its centre.
double point_light_power_on_square(float intensity_scale) {
  Scene scene;
  add_material(scene, MaterialKind::Diffuse, Color(0.6f));
  const float a = 1.0f, h = 0.7f;
  scene.shapes.push_back(
      make_quad(vec3(-a, 0, -a), vec3(-a, 0, a), vec3(a, 0, a), vec3(a, 0, -a), 0));
  scene.point_lights.push_back({vec3(0.0f, h, 0.0f), Color(2.0f * intensity_scale)});
  const SceneView view(scene);
  const PatchHierarchy hierarchy(scene, 256);
  FormFactorCounters counters;
  const std::vector<Color> b =
      radiosity::reflected_point_light_radiosity(view, hierarchy, 16, 3, counters);
  double power = 0.0;
  for (size_t p = 0; p < b.size(); ++p) power += b[p].g * hierarchy.patch_area(p);
  return power;
}

TEST(RadiositySolver, PointLightIsShotDirectlyToPatches) {
  const double a = 1.0, h = 0.7;
  const double solid_angle = 4.0 * std::asin(a * a / (a * a + h * h));
  const double expected = 0.6 * 2.0 * solid_angle;
  EXPECT_NEAR(point_light_power_on_square(1.0f), expected, 0.005 * expected);
  // Mutation: a light 3% too bright is noticed.
  EXPECT_GT(std::fabs(point_light_power_on_square(1.03f) - expected), 0.005 * expected);
}

TEST(RadiositySolver, ResidualFallsEveryStepAtAlbedo099) {
  Scene scene;
  add_material(scene, MaterialKind::Diffuse, Color(0.99f));
  Shape sphere = make_sphere(vec3(0.0f), 1.0f, 0);
  sphere.emission = Color(1.0f);
  sphere.two_sided_emission = true;
  scene.shapes.push_back(sphere);
  const SceneView view(scene);
  const PatchHierarchy hierarchy(scene, 32);
  const PatchLocator locator(hierarchy);
  ProgressiveSolver::Options options;
  options.rays_per_shot = 512;
  options.seed = 3;
  ProgressiveSolver solver(view, hierarchy, locator, options);
  double previous = solver.residual();
  for (int step = 0; step < 400; ++step) {
    solver.shoot(1);
    ASSERT_LT(solver.residual(), previous) << "step " << step;
    previous = solver.residual();
  }
  EXPECT_LT(previous, solver.initial_residual());
}

Scene small_cornell_box() {
  Scene scene = load_scene(std::string(GIBENCH_SCENES_DIR) + "/cornell-box.json");
  scene.camera.width = 32;
  scene.camera.height = 32;
  return scene;
}

double mean_absolute_difference(const Film& a, const Film& b) {
  double sum = 0.0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      const dvec3 d = glm::abs(a.mean(x, y) - b.mean(x, y));
      sum += d.x + d.y + d.z;
    }
  return sum / (3.0 * static_cast<double>(a.pixel_count()));
}

// Squared bias of `image` against `reference`, per pixel and channel: E[(a − b)²] minus both
// images' variances of the mean, so the reference's own noise does not set a floor. Pixels
// that see the light (radiance > 1) are left out: at its edge a pixel's samples are 0 or 17,
// and that anti-aliasing noise would swamp the meshing error being measured.
double noise_corrected_mse(const Film& image, const Film& reference) {
  double sum = 0.0;
  size_t count = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const double brightest = std::max(max_component(Color(image.mean(x, y))),
                                        max_component(Color(reference.mean(x, y))));
      if (brightest > 1.0) continue;
      ++count;
      const dvec3 d = image.mean(x, y) - reference.mean(x, y);
      const dvec3 noise = image.variance_of_mean(x, y) + reference.variance_of_mean(x, y);
      sum += glm::dot(d, d) - (noise.x + noise.y + noise.z);
    }
  return sum / (3.0 * static_cast<double>(count));
}

TEST(Radiosity, CornellBoxErrorShrinksWithPatches) {
  const Scene scene = small_cornell_box();
  const Film reference = render(scene, "path", 512, 1);
  std::vector<double> errors;
  for (const char* patches : {"16", "64", "256"}) {
    const Film film = render(
        scene, "radiosity", 16, 2,
        {{"patches", patches}, {"shots_per_pass", "100000"}, {"convergence_threshold", "0.01"}});
    EXPECT_EQ(film.total_nonfinite_samples(), 0u);
    errors.push_back(noise_corrected_mse(film, reference));
  }
  EXPECT_LT(errors[1], errors[0]) << errors[0] << " " << errors[1] << " " << errors[2];
  EXPECT_LT(errors[2], errors[1]) << errors[0] << " " << errors[1] << " " << errors[2];
  EXPECT_LT(errors[2], 0.7 * errors[0]);
}

// Mean and RMS of the per-pixel difference a − b over pixels that do not see the light,
// relative to the mean of b.
std::pair<double, double> relative_difference(const Film& a, const Film& b) {
  double difference = 0.0, squared = 0.0, reference = 0.0;
  size_t count = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      if (std::max(max_component(Color(a.mean(x, y))), max_component(Color(b.mean(x, y)))) > 1.0)
        continue;
      const dvec3 d = a.mean(x, y) - b.mean(x, y);
      difference += (d.x + d.y + d.z) / 3.0;
      squared += glm::dot(d, d) / 3.0;
      reference += glm::dot(b.mean(x, y), dvec3(1.0 / 3.0));
      ++count;
    }
  const double mean = reference / static_cast<double>(count);
  return {difference / static_cast<double>(count) / mean,
          std::sqrt(squared / static_cast<double>(count)) / mean};
}

TEST(Radiosity, HierarchicalAgreesWithProgressive) {
  const Scene scene = small_cornell_box();
  // Direct light per pixel for both, so the comparison is of the solvers' indirect light
  // rather than of the progressive solver's shooting noise in the direct light.
  const std::map<std::string, std::string> common = {
      {"patches", "128"}, {"convergence_threshold", "0.002"}, {"direct_lighting", "true"}};
  auto progressive_settings = common;
  progressive_settings["shots_per_pass"] = "100000";
  auto hierarchical_settings = common;
  hierarchical_settings["solver"] = "hierarchical";
  hierarchical_settings["samples_per_pair"] = "16";
  const Film progressive = render(scene, "radiosity", 20, 3, progressive_settings);
  const Film hierarchical = render(scene, "radiosity", 20, 3, hierarchical_settings);
  const auto [mean_difference, rms_difference] = relative_difference(hierarchical, progressive);
  EXPECT_LT(std::fabs(mean_difference), 0.03);
  EXPECT_LT(rms_difference, 0.10);
  EXPECT_EQ(hierarchical.total_nonfinite_samples(), 0u);
  // Mutation: the same comparison must notice a 10% darker room.
  Scene darker = scene;
  for (Material& m : darker.materials) m.albedo *= 0.9f;
  const Film dark = render(darker, "radiosity", 20, 3, hierarchical_settings);
  EXPECT_GT(std::fabs(relative_difference(dark, progressive).first), 0.03);
}

TEST(Radiosity, BothSolversMatchTheFurnace) {
  // Closed sphere of albedo 0.5 emitting Le = 1: L = Le / (1 − ρ) = 2 on every patch.
  const Scene scene = load_scene(std::string(GIBENCH_SCENES_DIR) + "/furnace.json");
  for (const char* solver : {"progressive", "hierarchical"}) {
    const Film film = render(scene, "radiosity", 20, 4,
                             {{"solver", solver},
                              {"patches", "128"},
                              {"convergence_threshold", "1e-4"},
                              {"shots_per_pass", "100000"}});
    const auto m = testing::pooled_mean(film, 1);
    EXPECT_NEAR(m.mean, 2.0, 0.02) << solver;
  }
}

TEST(Radiosity, HierarchicalResidualFallsAndLinksAreRecorded) {
  const Scene scene = small_cornell_box();
  const AlgorithmEntry& entry = find_algorithm("radiosity");
  const SceneView view(scene);
  auto a = entry.create();
  a->prepare(view,
             Settings::resolve(
                 entry.info().settings,
                 {{"patches", "64"}, {"solver", "hierarchical"}, {"convergence_threshold", "0"}},
                 "radiosity"),
             5);
  Film film(scene.camera.width, scene.camera.height);
  a->advance(film, 6);
  const auto stats = a->stats();
  const auto history = stats["residual_history"].get<std::vector<double>>();
  ASSERT_EQ(history.size(), 6u);
  for (size_t i = 2; i < history.size(); ++i) EXPECT_LT(history[i], history[i - 1]) << i;
  EXPECT_GT(stats["solver_stats"]["links"].get<uint64_t>(), 0u);
  EXPECT_GT(stats["solver_stats"]["links_added_by_refinement"].get<uint64_t>(), 0u);
  EXPECT_EQ(stats["solver"], "hierarchical");
}

TEST(Radiosity, HierarchicalLinksGrowNearLinearly) {
  // Hanrahan et al.'s claim: links grow about linearly in the patch count (a full pairing
  // grows quadratically). 16× the patches may at most give 2 × 16× the links.
  const Scene scene = small_cornell_box();
  std::vector<double> links, patches;
  for (const char* target : {"64", "1024"}) {
    const AlgorithmEntry& entry = find_algorithm("radiosity");
    const SceneView view(scene);
    auto a = entry.create();
    a->prepare(view,
               Settings::resolve(entry.info().settings,
                                 {{"patches", target}, {"solver", "hierarchical"}}, "radiosity"),
               1);
    Film film(scene.camera.width, scene.camera.height);
    a->advance(film, 8);
    links.push_back(a->stats()["solver_stats"]["links"].get<double>());
    patches.push_back(a->stats()["patches"].get<double>());
  }
  const double patch_ratio = patches[1] / patches[0], link_ratio = links[1] / links[0];
  EXPECT_GT(patch_ratio, 10.0);
  EXPECT_LT(link_ratio, 2.0 * patch_ratio) << links[0] << " → " << links[1];
}

TEST(Radiosity, SameImageForOneAndTwoThreads) {
  Scene scene = small_cornell_box();
  scene.camera.width = scene.camera.height = 24;
  const std::map<std::string, std::string> settings = {{"patches", "64"}, {"shots_per_pass", "40"}};
  const Film one = render(scene, "radiosity", 3, 11, settings, 1);
  const Film two = render(scene, "radiosity", 3, 11, settings, 2);
  for (int y = 0; y < one.height(); ++y)
    for (int x = 0; x < one.width(); ++x)
      for (int c = 0; c < 3; ++c) {
        ASSERT_EQ(one.pixel(x, y).sum[c], two.pixel(x, y).sum[c]) << x << "," << y;
        ASSERT_EQ(one.pixel(x, y).sum_of_squares[c], two.pixel(x, y).sum_of_squares[c]);
      }
  const Film other = render(scene, "radiosity", 3, 12, settings, 2);
  EXPECT_NE(mean_absolute_difference(one, other), 0.0);
  // The hierarchical solver too.
  auto hierarchical = settings;
  hierarchical["solver"] = "hierarchical";
  const Film h1 = render(scene, "radiosity", 3, 11, hierarchical, 1);
  const Film h2 = render(scene, "radiosity", 3, 11, hierarchical, 2);
  EXPECT_EQ(mean_absolute_difference(h1, h2), 0.0);
}

// The solvers count their rays per parallel task and add each task's count once. Whatever
// the thread count, the totals must be the same and complete: every progressive shot casts
// exactly rays_per_shot rays (cornell-box has no point light), and every hierarchical link
// estimate at most samples_per_link, plus the point-light pass's rays.
TEST(Radiosity, RayCountsAreCompleteForAnyThreadCount) {
  const auto solver_stats = [](const Scene& scene, const std::string& solver, int threads) {
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                                    static_cast<size_t>(threads));
    const AlgorithmEntry& entry = find_algorithm("radiosity");
    const SceneView view(scene);
    auto a = entry.create();
    a->prepare(view,
               Settings::resolve(entry.info().settings, {{"patches", "64"}, {"solver", solver}},
                                 "radiosity"),
               3);
    Film film(scene.camera.width, scene.camera.height);
    a->advance(film, 3);
    return a->stats()["solver_stats"];
  };
  const Scene room = small_cornell_box();
  ASSERT_TRUE(room.point_lights.empty());
  const auto progressive = solver_stats(room, "progressive", 2);
  EXPECT_GT(progressive["shots"].get<uint64_t>(), 0u);
  EXPECT_EQ(progressive["form_factor_rays"].get<uint64_t>(),
            progressive["shots"].get<uint64_t>() * progressive["rays_per_shot"].get<uint64_t>());
  EXPECT_EQ(progressive["form_factor_rays"],
            solver_stats(room, "progressive", 1)["form_factor_rays"]);

  Scene lit = room;
  lit.point_lights.push_back({vec3(278.0f, 400.0f, 279.0f), Color(1e4f)});
  const auto one = solver_stats(lit, "hierarchical", 1);
  const auto two = solver_stats(lit, "hierarchical", 2);
  EXPECT_EQ(one["visibility_rays"], two["visibility_rays"]);
  EXPECT_EQ(one["form_factor_estimates"], two["form_factor_estimates"]);
  const auto without_light = solver_stats(room, "hierarchical", 2);
  const uint64_t link_rays = without_light["visibility_rays"].get<uint64_t>();
  EXPECT_GT(link_rays, 0u);
  EXPECT_LE(link_rays, without_light["form_factor_estimates"].get<uint64_t>() *
                           without_light["samples_per_link"].get<uint64_t>());
  EXPECT_GT(two["visibility_rays"].get<uint64_t>(), link_rays);  // the point-light pass counted
}

// Direct mode counts the shadow rays it traces: one per camera ray that hits and whose light
// sample the surface can reflect, none for a ray that escapes or a light below the surface
// (docs/algorithms.md, radiosity's counters).
TEST(Radiosity, DirectModeCountsOnlyTheShadowRaysItTraces) {
  const auto stats = [](const Scene& scene) {
    const AlgorithmEntry& entry = find_algorithm("radiosity");
    const SceneView view(scene);
    auto a = entry.create();
    a->prepare(view,
               Settings::resolve(entry.info().settings,
                                 {{"patches", "16"}, {"direct_lighting", "true"}}, "radiosity"),
               5);
    Film film(scene.camera.width, scene.camera.height);
    a->advance(film, 2);
    return a->stats();
  };
  const testing::PlaneSetup plane = testing::point_light_over_plane(1.0f);
  const auto all_hit = stats(plane.scene);  // every camera ray meets the lit plane
  EXPECT_GT(all_hit["shadow_rays"].get<uint64_t>(), 0u);
  EXPECT_EQ(all_hit["shadow_rays"], all_hit["camera_rays"]);

  Scene below = plane.scene;
  below.point_lights[0].position.y = -1.2f;
  EXPECT_EQ(stats(below)["shadow_rays"].get<uint64_t>(), 0u);

  Scene horizon = plane.scene;  // the upper part of the image sees the background
  horizon.camera = make_camera(vec3(0.0f, 2.0f, -2.5f), vec3(0.0f, 0.0f, 1.0f), 50.0f, 24, 24);
  const auto half = stats(horizon);
  EXPECT_GT(half["shadow_rays"].get<uint64_t>(), 0u);
  EXPECT_LT(half["shadow_rays"].get<uint64_t>(), half["camera_rays"].get<uint64_t>());
  EXPECT_EQ(half["rays_cast"].get<uint64_t>(),
            half["camera_rays"].get<uint64_t>() + half["shadow_rays"].get<uint64_t>() +
                half["solver_stats"].value("form_factor_rays", uint64_t{0}) +
                half["solver_stats"].value("visibility_rays", uint64_t{0}));
}

TEST(Radiosity, FilmShowsTheCurrentSolutionAndRecordsResiduals) {
  const Scene scene = small_cornell_box();
  const AlgorithmEntry& entry = find_algorithm("radiosity");
  const SceneView view(scene);
  auto a = entry.create();
  a->prepare(
      view,
      Settings::resolve(entry.info().settings,
                        {{"patches", "32"}, {"shots_per_pass", "20"}, {"display", "interpolated"}},
                        "radiosity"),
      5);
  Film film(scene.camera.width, scene.camera.height);
  a->advance(film, 3);
  const auto stats = a->stats();
  ASSERT_EQ(stats["residual_history"].size(), 3u);
  const auto history = stats["residual_history"].get<std::vector<double>>();
  EXPECT_LT(history[1], history[0]);
  EXPECT_LT(history[2], history[1]);
  EXPECT_EQ(stats["patches"], static_cast<const Radiosity&>(*a).hierarchy().patch_count());
  EXPECT_EQ(stats["render_mode"], "interpolated");
  EXPECT_EQ(stats["unlocated_camera_hits"], 0u);
  EXPECT_EQ(film.total_nonfinite_samples(), 0u);
  // While solving, every pixel holds all samples so far, re-shaded with the latest solution.
  EXPECT_EQ(film.pixel(5, 5).samples, 3u);
}

TEST(Radiosity, RefusesAMirrorSceneNamingIt) {
  const Scene scene = load_scene(std::string(GIBENCH_SCENES_DIR) + "/cornell-spheres.json");
  const AlgorithmInfo info = find_algorithm("radiosity").info();
  const std::vector<std::string> missing =
      required_features(scene).missing_from(info.supported).names();
  EXPECT_NE(std::find(missing.begin(), missing.end(), "mirror_material"), missing.end());
  // And the diffuse Cornell box is accepted.
  EXPECT_TRUE(required_features(small_cornell_box()).missing_from(info.supported).empty());
  // Prepared anyway (bypassing the harness), it refuses rather than approximating.
  const SceneView view(scene);
  auto a = find_algorithm("radiosity").create();
  EXPECT_THROW(a->prepare(view, Settings::resolve(info.settings, {}, "radiosity"), 1),
               std::runtime_error);
}

}  // namespace
}  // namespace gibench
