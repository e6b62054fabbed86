// The scene view every algorithm uses: an Embree 3 device and scene owned through RAII,
// built once from an immutable Scene, offering intersect / occluded / spawn-ray in one place.
//
// Geometry: triangle meshes as Embree triangle geometry; analytic spheres as Embree user
// geometry intersected as the quadratic (sphere_geometry.cpp); prototypes as child scenes
// placed by Embree instances. The scene is built with RTC_SCENE_FLAG_ROBUST.
// Every Embree error becomes a std::runtime_error carrying Embree's message.
#pragma once

#include <embree3/rtcore.h>

#include <memory>
#include <string>
#include <vector>

#include "common/math.h"
#include "common/ray.h"
#include "common/ray_spawn.h"
#include "common/scene.h"

namespace gibench {

// One emitting primitive in world space: a triangle (instance transforms applied) or a sphere.
struct Emitter {
  enum class Kind { Triangle, Sphere } kind = Kind::Triangle;
  vec3 p0{0.0f}, p1{0.0f}, p2{0.0f};  // triangle vertices (kind == Triangle)
  vec3 normal{0.0f};                  // unit (p1 − p0) × (p2 − p0) (kind == Triangle)
  vec3 center{0.0f};                  // sphere (kind == Sphere)
  float radius = 0.0f;
  Color radiance{0.0f};
  bool two_sided = false;
  float area = 0.0f;
};

// What an algorithm needs to know about a ray's first hit, in world space.
struct SurfaceHit {
  float t = kInfinity;
  vec3 position{0.0f};
  vec3 position_error{0.0f};    // conservative per-component bound of position's rounding
  vec3 geometric_normal{0.0f};  // unit, as the shape orients it (never flipped to the ray)
  vec3 shading_normal{0.0f};    // unit, interpolated where the mesh has normals, on the same
                                // side as geometric_normal
  const Material* material = nullptr;
  int32_t emitter = -1;  // index into SceneView::emitters(), or -1
  // The hit primitive in the scene's canonical order: every triangle of every top-level
  // shape in order (a sphere counts as one primitive), then for each instance in order the
  // primitives of its prototype's shapes likewise. Lets an algorithm map a hit to its own
  // per-primitive data without searching (radiosity's patch locator).
  uint32_t primitive = 0;

  // Emitted radiance towards a viewer in direction `towards_viewer` (unit, pointing away
  // from the surface): front side only unless the emitter is two-sided.
  Color emitted_radiance(const vec3& towards_viewer, const std::vector<Emitter>& emitters) const;
};

class EmbreeDevice;

class SceneView {
 public:
  // `embree_config` is Embree's device configuration (rtcNewDevice): empty for its defaults,
  // which run the widest instruction set the CPU has; "isa=sse4.2", "isa=avx2", ... cap it
  // (tests run every query kind on every ISA the CPU has).
  explicit SceneView(const Scene& scene, const std::string& embree_config = {});
  ~SceneView();
  SceneView(const SceneView&) = delete;
  SceneView& operator=(const SceneView&) = delete;

  const Scene& scene() const { return scene_; }

  // First hit along the ray within [t_min, t_max]. `coherent` marks camera rays, whose
  // neighbouring rays travel together (RTC_INTERSECT_CONTEXT_FLAG_COHERENT).
  bool intersect(const Ray& ray, SurfaceHit& hit, bool coherent = false) const;
  // Distance to the first hit (kInfinity when none) without building a SurfaceHit: the bare
  // Embree query, for visibility tests and for measuring Embree's own ray rate.
  float nearest_hit_distance(const Ray& ray, bool coherent = false) const;
  // Whether anything blocks the ray within [t_min, t_max].
  bool occluded(const Ray& ray) const;
  // `intersect` for n rays in one Embree stream call (rtcIntersect1M); found[i] says whether
  // hits[i] holds a hit. `scratch` is the caller's buffer for Embree's ray records, reused
  // between calls. Coherent streams (camera rays in tile order) let Embree trace packets.
  void intersect_stream(const Ray* rays, size_t n, bool coherent, std::vector<RTCRayHit>& scratch,
                        SurfaceHit* hits, uint8_t* found) const;
  // `occluded` for n rays in one rtcOccluded1M call: blocked[i] = 1 when ray i is blocked.
  // Always an incoherent stream: flagged coherent, Embree 3.13.5 traced shadow rays as
  // packets more slowly (docs/performance.md) and, in one test scene with instanced analytic
  // shapes, never returned.
  void occluded_stream(const Ray* rays, size_t n, std::vector<RTCRay>& scratch,
                       uint8_t* blocked) const;
  // The bare stream query, for measuring Embree's own rate: first-hit distances.
  void nearest_hit_distances(const Ray* rays, size_t n, bool coherent,
                             std::vector<RTCRayHit>& scratch, float* distances) const;

  // A ray leaving `hit` in `direction`, its origin offset to the side it leaves towards.
  Ray spawn_ray(const SurfaceHit& hit, const vec3& direction) const;
  // A shadow ray from `hit` to `target`; the ray stops just short of it. Where the target
  // lies on a surface, pass its normal and error bound so it is pulled off that surface too.
  Ray spawn_ray_to(const SurfaceHit& hit, const vec3& target) const;
  Ray spawn_ray_to(const SurfaceHit& hit, const vec3& target, const vec3& target_normal,
                   const vec3& target_error) const;
  // The same three, writing the ray into `out` (a slot of the next stream call's buffer, or
  // a ray that already exists) instead of returning it. Assigning a returned Ray to an
  // existing one copies it through memory, written in narrow stores and read back in wider
  // loads that wait for them (a failed store-to-load forward, docs/performance.md, round 8):
  // on a hot path, use these.
  void spawn_ray(const SurfaceHit& hit, const vec3& direction, Ray& out) const;
  void spawn_ray_to(const SurfaceHit& hit, const vec3& target, Ray& out) const;
  void spawn_ray_to(const SurfaceHit& hit, const vec3& target, const vec3& target_normal,
                    const vec3& target_error, Ray& out) const;

  const std::vector<Emitter>& emitters() const { return emitters_; }
  // Centre and radius of a sphere bounding all geometry (directional lights, photon
  // emission).
  vec3 bounds_center() const { return bounds_center_; }
  float bounds_radius() const { return bounds_radius_; }
  // Bytes of geometry gibench itself holds for Embree (vertex and index buffers).
  size_t geometry_bytes() const { return geometry_bytes_; }

 private:
  struct GeometryRecord;
  struct InstanceTransform {
    mat4 object_to_world, world_to_object;
    mat3 normal_to_world;  // inverse transpose of the linear part
  };
  struct Layer;  // one Embree scene: the top level or a prototype
  void build_layer(Layer& layer, const std::vector<Shape>& shapes);
  void collect_emitters();
  void fill_hit(const Ray& ray, const RTCRayHit& rayhit, SurfaceHit& hit) const;

  const Scene& scene_;
  std::unique_ptr<EmbreeDevice> device_;
  std::unique_ptr<Layer> top_;
  std::vector<std::unique_ptr<Layer>> prototypes_;
  std::vector<InstanceTransform> instance_transforms_;
  std::vector<Emitter> emitters_;
  // first_emitter_[layer key][geometry] = index of the geometry's first primitive in
  // emitters_, or -1. Key 0 is the top level, key 1 + i is instance i.
  std::vector<std::vector<int32_t>> first_emitter_;
  // first_primitive_[layer key][geometry]: the canonical index (SurfaceHit::primitive) of the
  // geometry's first primitive, keyed like first_emitter_.
  std::vector<std::vector<uint32_t>> first_primitive_;
  vec3 bounds_center_{0.0f};
  float bounds_radius_ = 0.0f;
  size_t geometry_bytes_ = 0;
};

// The ray-spawn routines, inline: every path vertex calls them.
inline void SceneView::spawn_ray(const SurfaceHit& hit, const vec3& direction, Ray& out) const {
  out.origin = offset_ray_origin(hit.position, hit.position_error, hit.geometric_normal, direction);
  out.direction = direction;
  out.t_min = 0.0f;
  out.t_max = kInfinity;
}

inline void SceneView::spawn_ray_to(const SurfaceHit& hit, const vec3& target, Ray& out) const {
  const vec3 origin = offset_ray_origin(hit.position, hit.position_error, hit.geometric_normal,
                                        target - hit.position);
  ray_between(origin, target, out);
}

inline void SceneView::spawn_ray_to(const SurfaceHit& hit, const vec3& target,
                                    const vec3& target_normal, const vec3& target_error,
                                    Ray& out) const {
  // Each end is offset towards the other end's computed point, so the two offsets do not
  // wait on each other.
  const vec3 origin = offset_ray_origin(hit.position, hit.position_error, hit.geometric_normal,
                                        target - hit.position);
  const vec3 pulled = offset_ray_origin(target, target_error, target_normal, hit.position - target);
  ray_between(origin, pulled, out);
}

inline Ray SceneView::spawn_ray(const SurfaceHit& hit, const vec3& direction) const {
  Ray ray;
  spawn_ray(hit, direction, ray);
  return ray;
}

inline Ray SceneView::spawn_ray_to(const SurfaceHit& hit, const vec3& target) const {
  Ray ray;
  spawn_ray_to(hit, target, ray);
  return ray;
}

inline Ray SceneView::spawn_ray_to(const SurfaceHit& hit, const vec3& target,
                                   const vec3& target_normal, const vec3& target_error) const {
  Ray ray;
  spawn_ray_to(hit, target, target_normal, target_error, ray);
  return ray;
}

}  // namespace gibench
