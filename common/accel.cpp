#include "common/accel.h"

#include <cstring>
#include <stdexcept>

#include "common/embree_device.h"
#include "common/ray_spawn.h"
#include "common/sphere_geometry.h"
#include "common/torus_geometry.h"

namespace gibench {

namespace {

RTCRay to_embree(const Ray& ray) {
  RTCRay out;
  out.org_x = ray.origin.x;
  out.org_y = ray.origin.y;
  out.org_z = ray.origin.z;
  out.tnear = ray.t_min;
  out.dir_x = ray.direction.x;
  out.dir_y = ray.direction.y;
  out.dir_z = ray.direction.z;
  out.time = 0.0f;
  out.tfar = ray.t_max;
  out.mask = 0xffffffffu;
  out.id = 0;
  out.flags = 0;
  return out;
}

}  // namespace

// Everything fill_hit needs about one Embree geometry, in one place: a hit costs one record
// lookup instead of a walk through the scene's vectors.
struct SceneView::GeometryRecord {
  const Shape* shape = nullptr;  // a shape of this layer, or
  int32_t instance = -1;         // the instance this top-level geometry places
  const Material* material = nullptr;
  // Index of the shape's first primitive in emitters_, or -1 (top-level shapes only: a
  // prototype's shapes have one per instance, in first_emitter_).
  int32_t first_emitter = -1;
  uint32_t first_primitive = 0;  // likewise, of SurfaceHit::primitive
  // Unit geometric normal per triangle, (p1 − p0) × (p2 − p0) normalised once at build time
  // rather than at every hit (object space for prototype shapes).
  std::vector<vec3> unit_normals;
};

struct SceneView::Layer {
  RTCScene scene = nullptr;
  std::vector<GeometryRecord> records;  // indexed by Embree geometry ID
  ~Layer() {
    if (scene) rtcReleaseScene(scene);
  }
};

Color SurfaceHit::emitted_radiance(const vec3& towards_viewer,
                                   const std::vector<Emitter>& emitters) const {
  if (emitter < 0) return Color(0.0f);
  const Emitter& e = emitters[static_cast<size_t>(emitter)];
  if (e.two_sided || glm::dot(towards_viewer, geometric_normal) > 0.0f) return e.radiance;
  return Color(0.0f);
}

SceneView::SceneView(const Scene& scene, const std::string& embree_config)
    : scene_(scene), device_(std::make_unique<EmbreeDevice>(embree_config)) {
  for (const Prototype& prototype : scene.prototypes) {
    auto layer = std::make_unique<Layer>();
    build_layer(*layer, prototype.shapes);
    prototypes_.push_back(std::move(layer));
  }
  top_ = std::make_unique<Layer>();
  build_layer(*top_, scene.shapes);

  for (size_t i = 0; i < scene.instances.size(); ++i) {
    const Instance& instance = scene.instances[i];
    RTCGeometry geometry = rtcNewGeometry(device_->get(), RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(geometry, prototypes_.at(instance.prototype)->scene);
    rtcSetGeometryTransform(geometry, 0, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR,
                            &instance.object_to_world[0][0]);
    rtcCommitGeometry(geometry);
    const unsigned id = static_cast<unsigned>(top_->records.size());
    rtcAttachGeometryByID(top_->scene, geometry, id);
    rtcReleaseGeometry(geometry);
    GeometryRecord record;
    record.instance = static_cast<int32_t>(i);
    top_->records.push_back(std::move(record));
    const mat4 to_object = glm::inverse(instance.object_to_world);
    instance_transforms_.push_back(
        InstanceTransform{instance.object_to_world, to_object, glm::transpose(mat3(to_object))});
  }
  rtcCommitScene(top_->scene);
  device_->throw_if_error("building the top-level scene");

  RTCBounds bounds;
  rtcGetSceneBounds(top_->scene, &bounds);
  const vec3 lower(bounds.lower_x, bounds.lower_y, bounds.lower_z);
  const vec3 upper(bounds.upper_x, bounds.upper_y, bounds.upper_z);
  if (glm::all(glm::lessThanEqual(lower, upper))) {
    bounds_center_ = 0.5f * (lower + upper);
    bounds_radius_ = 0.5f * glm::length(upper - lower);
  }
  collect_emitters();
}

SceneView::~SceneView() {
  top_.reset();
  prototypes_.clear();
}

void SceneView::build_layer(Layer& layer, const std::vector<Shape>& shapes) {
  layer.scene = rtcNewScene(device_->get());
  rtcSetSceneFlags(layer.scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(layer.scene, RTC_BUILD_QUALITY_HIGH);
  for (const Shape& shape : shapes) {
    RTCGeometry geometry = nullptr;
    if (shape.kind == ShapeKind::Sphere) {
      geometry = create_sphere_geometry(device_->get(), &shape.sphere);
    } else if (shape.kind == ShapeKind::Torus) {
      geometry = create_torus_geometry(device_->get(), &shape.torus);
    } else {
      const TriangleMesh& mesh = shape.mesh;
      geometry = rtcNewGeometry(device_->get(), RTC_GEOMETRY_TYPE_TRIANGLE);
      // Embree-owned copies: Embree's SIMD loads may read past the last vertex, which its
      // own buffers pad for.
      auto* vertices = static_cast<float*>(
          rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                  3 * sizeof(float), mesh.positions.size()));
      auto* indices = static_cast<unsigned*>(
          rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                  3 * sizeof(unsigned), mesh.triangles.size()));
      if (vertices == nullptr || indices == nullptr)
        device_->throw_if_error("allocating mesh buffers for " + shape.json_path);
      std::memcpy(vertices, mesh.positions.data(), mesh.positions.size() * sizeof(vec3));
      std::memcpy(indices, mesh.triangles.data(), mesh.triangles.size() * sizeof(glm::uvec3));
      geometry_bytes_ +=
          mesh.positions.size() * sizeof(vec3) + mesh.triangles.size() * sizeof(glm::uvec3);
    }
    rtcCommitGeometry(geometry);
    const unsigned id = static_cast<unsigned>(layer.records.size());
    rtcAttachGeometryByID(layer.scene, geometry, id);
    rtcReleaseGeometry(geometry);
    GeometryRecord record;
    record.shape = &shape;
    record.material = &scene_.materials[shape.material];
    if (shape.kind == ShapeKind::Mesh) {
      record.unit_normals.reserve(shape.mesh.triangles.size());
      for (const glm::uvec3& tri : shape.mesh.triangles) {
        const vec3& p0 = shape.mesh.positions[tri.x];
        record.unit_normals.push_back(glm::normalize(
            glm::cross(shape.mesh.positions[tri.y] - p0, shape.mesh.positions[tri.z] - p0)));
      }
      geometry_bytes_ += record.unit_normals.size() * sizeof(vec3);
    }
    layer.records.push_back(std::move(record));
    device_->throw_if_error("adding " + shape.json_path);
  }
  rtcCommitScene(layer.scene);
  device_->throw_if_error("building the acceleration structure");
}

void SceneView::collect_emitters() {
  // Key 0: top-level shapes; key 1 + i: the shapes of instance i's prototype.
  first_emitter_.assign(1 + scene_.instances.size(), {});
  auto add_shape = [&](const Shape& shape, const mat4& to_world, std::vector<int32_t>& firsts) {
    if (!shape.is_emissive()) {
      firsts.push_back(-1);
      return;
    }
    firsts.push_back(static_cast<int32_t>(emitters_.size()));
    if (shape.kind == ShapeKind::Sphere) {
      Emitter e;
      e.kind = Emitter::Kind::Sphere;
      e.center = vec3(to_world * vec4(shape.sphere.center, 1.0f));
      // The loader only admits uniform scales for emissive spheres.
      e.radius = shape.sphere.radius * glm::length(vec3(to_world[0]));
      e.radiance = shape.emission;
      e.two_sided = shape.two_sided_emission;
      e.area = 4.0f * kPi * e.radius * e.radius;
      emitters_.push_back(e);
      return;
    }
    for (const glm::uvec3& tri : shape.mesh.triangles) {
      Emitter e;
      e.kind = Emitter::Kind::Triangle;
      e.p0 = vec3(to_world * vec4(shape.mesh.positions[tri.x], 1.0f));
      e.p1 = vec3(to_world * vec4(shape.mesh.positions[tri.y], 1.0f));
      e.p2 = vec3(to_world * vec4(shape.mesh.positions[tri.z], 1.0f));
      e.radiance = shape.emission;
      e.two_sided = shape.two_sided_emission;
      const vec3 cross = glm::cross(e.p1 - e.p0, e.p2 - e.p0);
      e.area = 0.5f * glm::length(cross);
      e.normal = cross / (2.0f * e.area);
      emitters_.push_back(e);
    }
  };
  for (const Shape& shape : scene_.shapes) add_shape(shape, mat4(1.0f), first_emitter_[0]);
  // Canonical primitive indices, in the same key order.
  first_primitive_.assign(1 + scene_.instances.size(), {});
  uint32_t next_primitive = 0;
  auto add_primitives = [&](const Shape& shape, std::vector<uint32_t>& firsts) {
    firsts.push_back(next_primitive);
    // An analytic shape is one primitive.
    next_primitive +=
        shape.kind == ShapeKind::Mesh ? static_cast<uint32_t>(shape.mesh.triangles.size()) : 1u;
  };
  for (const Shape& shape : scene_.shapes) add_primitives(shape, first_primitive_[0]);
  for (size_t i = 0; i < scene_.instances.size(); ++i)
    for (const Shape& shape : scene_.prototypes[scene_.instances[i].prototype].shapes)
      add_primitives(shape, first_primitive_[1 + i]);
  for (size_t g = 0; g < scene_.shapes.size(); ++g) {
    top_->records[g].first_emitter = first_emitter_[0][g];
    top_->records[g].first_primitive = first_primitive_[0][g];
  }
  for (size_t i = 0; i < scene_.instances.size(); ++i) {
    const Instance& instance = scene_.instances[i];
    for (const Shape& shape : scene_.prototypes[instance.prototype].shapes)
      add_shape(shape, instance.object_to_world, first_emitter_[1 + i]);
  }
}

namespace {
RTCIntersectContext intersect_context(bool coherent) {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags =
      coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  return context;
}

// A ray record for rtcIntersect1 / rtcIntersect1M: the ray, and a hit marked "none".
RTCRayHit embree_ray_hit(const Ray& ray) {
  RTCRayHit rayhit;
  rayhit.ray = to_embree(ray);
  rayhit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rayhit.hit.primID = RTC_INVALID_GEOMETRY_ID;
  for (unsigned level = 0; level < RTC_MAX_INSTANCE_LEVEL_COUNT; ++level)
    rayhit.hit.instID[level] = RTC_INVALID_GEOMETRY_ID;
  return rayhit;
}

void trace(RTCScene scene, const Ray& ray, bool coherent, RTCRayHit& rayhit) {
  RTCIntersectContext context = intersect_context(coherent);
  rayhit = embree_ray_hit(ray);
  rtcIntersect1(scene, &context, &rayhit);
}
}  // namespace

float SceneView::nearest_hit_distance(const Ray& ray, bool coherent) const {
  RTCRayHit rayhit;
  trace(top_->scene, ray, coherent, rayhit);
  return rayhit.hit.geomID == RTC_INVALID_GEOMETRY_ID ? kInfinity : rayhit.ray.tfar;
}

bool SceneView::intersect(const Ray& ray, SurfaceHit& hit, bool coherent) const {
  RTCRayHit rayhit;
  trace(top_->scene, ray, coherent, rayhit);
  if (rayhit.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  fill_hit(ray, rayhit, hit);
  return true;
}

namespace {
void trace_stream(RTCScene scene, const Ray* rays, size_t n, bool coherent,
                  std::vector<RTCRayHit>& scratch) {
  scratch.resize(n);
  if (n == 0) return;
  RTCIntersectContext context = intersect_context(coherent);
  for (size_t i = 0; i < n; ++i) scratch[i] = embree_ray_hit(rays[i]);
  rtcIntersect1M(scene, &context, scratch.data(), static_cast<unsigned>(n), sizeof(RTCRayHit));
}
}  // namespace

void SceneView::intersect_stream(const Ray* rays, size_t n, bool coherent,
                                 std::vector<RTCRayHit>& scratch, SurfaceHit* hits,
                                 uint8_t* found) const {
  trace_stream(top_->scene, rays, n, coherent, scratch);
  for (size_t i = 0; i < n; ++i) {
    found[i] = scratch[i].hit.geomID != RTC_INVALID_GEOMETRY_ID;
    if (found[i]) fill_hit(rays[i], scratch[i], hits[i]);
  }
}

void SceneView::nearest_hit_distances(const Ray* rays, size_t n, bool coherent,
                                      std::vector<RTCRayHit>& scratch, float* distances) const {
  trace_stream(top_->scene, rays, n, coherent, scratch);
  for (size_t i = 0; i < n; ++i)
    distances[i] =
        scratch[i].hit.geomID == RTC_INVALID_GEOMETRY_ID ? kInfinity : scratch[i].ray.tfar;
}

void SceneView::occluded_stream(const Ray* rays, size_t n, std::vector<RTCRay>& scratch,
                                uint8_t* blocked) const {
  if (n == 0) return;
  RTCIntersectContext context = intersect_context(false);
  scratch.resize(n);
  for (size_t i = 0; i < n; ++i) scratch[i] = to_embree(rays[i]);
  rtcOccluded1M(top_->scene, &context, scratch.data(), static_cast<unsigned>(n), sizeof(RTCRay));
  for (size_t i = 0; i < n; ++i) blocked[i] = scratch[i].tfar < 0.0f;
}

bool SceneView::occluded(const Ray& ray) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay embree_ray = to_embree(ray);
  rtcOccluded1(top_->scene, &context, &embree_ray);
  return embree_ray.tfar < 0.0f;
}

void SceneView::fill_hit(const Ray& ray, const RTCRayHit& rayhit, SurfaceHit& hit) const {
  const unsigned instance_geometry = rayhit.hit.instID[0];
  const GeometryRecord* record = nullptr;
  const InstanceTransform* transform = nullptr;
  int32_t first_emitter = -1;
  uint32_t first_primitive = 0;
  if (instance_geometry != RTC_INVALID_GEOMETRY_ID) {
    const int32_t i = top_->records[instance_geometry].instance;
    const Instance& instance = scene_.instances[static_cast<size_t>(i)];
    record = &prototypes_[instance.prototype]->records[rayhit.hit.geomID];
    transform = &instance_transforms_[static_cast<size_t>(i)];
    first_emitter = first_emitter_[1 + static_cast<size_t>(i)][rayhit.hit.geomID];
    first_primitive = first_primitive_[1 + static_cast<size_t>(i)][rayhit.hit.geomID];
  } else {
    record = &top_->records[rayhit.hit.geomID];
    first_emitter = record->first_emitter;
    first_primitive = record->first_primitive;
  }
  const Shape* shape = record->shape;

  vec3 p_object, ng_object, ns_object, error_object;
  bool has_shading_normal = false;
  if (shape->kind == ShapeKind::Sphere) {
    // Recompute the object-space hit from the object-space ray and project it onto the
    // sphere: the hit point is then as accurate as the sphere's own representation.
    vec3 origin = ray.origin, direction = ray.direction;
    if (transform) {
      origin = vec3(transform->world_to_object * vec4(origin, 1.0f));
      direction = vec3(transform->world_to_object * vec4(direction, 0.0f));
    }
    const vec3 raw = origin + rayhit.ray.tfar * direction;
    const vec3 offset = raw - shape->sphere.center;
    const float length = glm::length(offset);
    ng_object = length > 0.0f ? offset / length : vec3(0.0f, 0.0f, 1.0f);
    p_object = shape->sphere.center + shape->sphere.radius * ng_object;
    error_object = sphere_point_error(p_object);
  } else if (shape->kind == ShapeKind::Torus) {
    // Rebuilt from the hit's torus angles, which Embree stores in (u, v): as accurate as
    // float angles, independent of how far the ray travelled (torus_geometry.h).
    p_object = torus_point(shape->torus, rayhit.hit.u, rayhit.hit.v);
    ng_object = torus_normal(rayhit.hit.u, rayhit.hit.v);
    // Like the sphere's re-projection, plus the cos/sin of the angles: γ7 |p|.
    error_object = gamma_bound(7) * glm::abs(p_object) +
                   gamma_bound(7) * vec3(glm::abs(shape->torus.center) + shape->torus.major_radius +
                                         shape->torus.minor_radius);
  } else {
    const TriangleMesh& mesh = shape->mesh;
    const glm::uvec3 tri = mesh.triangles[rayhit.hit.primID];
    const float u = rayhit.hit.u, v = rayhit.hit.v, w = 1.0f - u - v;
    const vec3& p0 = mesh.positions[tri.x];
    const vec3& p1 = mesh.positions[tri.y];
    const vec3& p2 = mesh.positions[tri.z];
    // The hit point from barycentrics, not origin + t·direction (docs/testing.md, "Ray spawning by
    // error bounds").
    p_object = w * p0 + u * p1 + v * p2;
    error_object = barycentric_point_error(vec3(w, u, v), p0, p1, p2);
    ng_object = record->unit_normals[rayhit.hit.primID];
    if (!mesh.normals.empty()) {
      ns_object = w * mesh.normals[tri.x] + u * mesh.normals[tri.y] + v * mesh.normals[tri.z];
      has_shading_normal = true;
    }
  }

  hit.t = rayhit.ray.tfar;
  if (transform) {
    // Points go to world space by the instance matrix, normals by its inverse transpose.
    hit.position = vec3(transform->object_to_world * vec4(p_object, 1.0f));
    hit.position_error =
        transformed_point_error(transform->object_to_world, p_object, error_object);
    hit.geometric_normal = glm::normalize(transform->normal_to_world * ng_object);
    if (has_shading_normal) ns_object = transform->normal_to_world * ns_object;
  } else {
    hit.position = p_object;
    hit.position_error = error_object;
    hit.geometric_normal = ng_object;  // already unit
  }
  hit.shading_normal = hit.geometric_normal;
  if (has_shading_normal) {
    const float len = glm::length(ns_object);
    if (len > 0.0f && std::isfinite(len)) {
      vec3 ns = ns_object / len;
      if (glm::dot(ns, hit.geometric_normal) < 0.0f) ns = -ns;
      hit.shading_normal = ns;
    }
  }
  hit.material = record->material;
  hit.primitive = first_primitive + (shape->kind == ShapeKind::Mesh ? rayhit.hit.primID : 0u);
  hit.emitter = first_emitter < 0
                    ? -1
                    : first_emitter + static_cast<int32_t>(
                                          shape->kind == ShapeKind::Mesh ? rayhit.hit.primID : 0);
}

}  // namespace gibench
