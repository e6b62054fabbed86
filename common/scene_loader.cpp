#include "common/scene_loader.h"

#include "common/scene_extent.h"

#include <fmt/format.h>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cctype>
#include <cfloat>
#include <cmath>

#include "common/counted.h"
#include "common/input_error.h"
#include "common/json_reader.h"
#include "common/mitsuba_xml_loader.h"
#include "common/nearest_name.h"
#include "common/obj_mesh.h"
#include "common/render_frame.h"

namespace gibench {

namespace {

namespace fs = std::filesystem;

const Range kUnitInterval = Range::closed(0.0, 1.0);
// The GGX width α of the rough materials (docs/scene-format.md). Below 1e-3 the lobe is a
// spike that float D(h) = 1/(πα²) at the pole (3e5 here) and the sampler resolve badly: use a
// mirror or dielectric instead. Above 1 the single-scattering energy loss dominates.
const Range kRoughness = Range::closed(1e-3, 1.0);
const Range kNonNegative = Range::at_least(0.0);

// Below this |w × up| (the sine of the angle between them) the camera basis u = w × v is
// dominated by rounding: up is treated as parallel to the view direction.
constexpr double kMinUpSine = 1e-4;
// Relative tolerance for "this linear map scales uniformly" (a sphere stays a sphere).
constexpr double kConformalTolerance = 1e-5;

enum class ShapeType { Mesh, Quad, Sphere, Torus, Instance };
const std::vector<std::pair<std::string, ShapeType>> kShapeTypes = {
    {"mesh", ShapeType::Mesh},
    {"quad", ShapeType::Quad},
    {"sphere", ShapeType::Sphere},
    {"torus", ShapeType::Torus},
    {"instance", ShapeType::Instance}};

const std::vector<std::pair<std::string, MaterialKind>> kMaterialTypes = {
    {"diffuse", MaterialKind::Diffuse},
    {"mirror", MaterialKind::Mirror},
    {"dielectric", MaterialKind::Dielectric},
    {"rough_conductor", MaterialKind::RoughConductor},
    {"rough_dielectric", MaterialKind::RoughDielectric}};

// Scene and mesh formats people try to pass as scenes, refused by name (load_scene).
const std::pair<const char*, const char*> kUnsupportedSceneFormats[] = {
    {".pbrt", "pbrt"},     {".obj", "bare Wavefront OBJ"},
    {".ply", "bare PLY"},  {".gltf", "glTF"},
    {".glb", "glTF"},      {".fbx", "FBX"},
    {".usd", "USD"},       {".usda", "USD"},
    {".usdc", "USD"},      {".blend", "Blender"},
    {".dae", "COLLADA"},   {".x3d", "X3D"},
    {".lxs", "LuxRender"}, {".stl", "bare STL"}};

std::string lowercase(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

enum class LightType { Point, Directional };
const std::vector<std::pair<std::string, LightType>> kLightTypes = {
    {"point", LightType::Point}, {"directional", LightType::Directional}};

// Built by appending: GCC 12 at -O3 warns falsely (-Wrestrict) on "'" + std::string(s).
std::string single_quoted(std::string_view s) {
  std::string out;
  out.reserve(s.size() + 2);
  out += '\'';
  out += s;
  out += '\'';
  return out;
}

std::string join_quoted(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + single_quoted(n);
  return out;
}

bool all_finite(const glm::dmat4& m) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(m[c][r])) return false;
  return true;
}

// True when the linear part maps spheres to spheres: AᵀA = s²·I (rotation, reflection and
// uniform scale, in any combination).
bool is_conformal(const glm::dmat4& m) {
  const glm::dmat3 a(m);
  const glm::dmat3 gram = glm::transpose(a) * a;
  const double s2 = (gram[0][0] + gram[1][1] + gram[2][2]) / 3.0;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r)
      if (std::fabs(gram[c][r] - (c == r ? s2 : 0.0)) > kConformalTolerance * s2) return false;
  return true;
}

class SceneReader {
 public:
  explicit SceneReader(const fs::path& file)
      : file_name_(file.string()), base_dir_(file.parent_path()) {
    scene_.source_file = file_name_;
    scene_.metadata.name = file.stem().string();
  }

  Scene read(const nlohmann::json& root_json) {
    JsonObject root = JsonValue(root_json, file_name_).as_object();
    // The version first: a file from a newer format should say so, not fail on a new key.
    const JsonValue format = root.required("format", "the format version, 1");
    if (format.as_int() != 1)
      format.fail(fmt::format("expected 1 (the only scene format version this build reads), got {}",
                              describe_json_value(format.json())));

    if (auto v = root.optional("name")) scene_.metadata.name = v->as_nonempty_string();
    scene_.metadata.description = root.get_string_or("description", "");
    if (auto v = root.optional("reference_algorithm"))
      scene_.metadata.reference_algorithm = v->as_nonempty_string();

    read_camera(root.required("camera", "an object"));
    scene_.background = root.get_vec3_or("background", vec3(0.0f), kNonNegative);
    if (auto v = root.optional("materials")) read_materials(*v);
    if (auto v = root.optional("prototypes")) read_prototypes(*v);
    if (auto v = root.optional("shapes")) read_shapes(v->as_array(), scene_.shapes, nullptr);
    if (auto v = root.optional("lights")) read_lights(*v);
    root.finish();
    place_in_render_frame();
    return std::move(scene_);
  }

 private:
  // --- camera ----------------------------------------------------------------------------

  void read_camera(const JsonValue& value) {
    JsonObject o = value.as_object();
    CameraDesc& cam = scene_.camera;
    camera_position_ = o.get_dvec3("position");

    if (o.exactly_one_of({"look_at", "direction"}) == "look_at") {
      const JsonValue target = o.required("look_at");
      const dvec3 d = target.as_dvec3() - camera_position_;
      const double length = std::sqrt(glm::dot(d, d));
      if (!(length > 0.0) || !std::isfinite(length))
        target.fail("expected a point different from camera.position");
      cam.direction = vec3(d / length);
    } else {
      cam.direction = o.get_direction("direction");
    }

    if (auto up = o.optional("up")) {
      const vec3 v = up->as_direction();
      const double sine = glm::length(glm::cross(dvec3(cam.direction), dvec3(v)));
      if (sine < kMinUpSine)
        up->fail(fmt::format("expected a vector not parallel to the view direction ({}, {}, {})",
                             cam.direction.x, cam.direction.y, cam.direction.z));
      cam.up = up->as_vec3();  // as given; Camera orthogonalises it
    } else {
      const double sine = glm::length(glm::cross(dvec3(cam.direction), dvec3(cam.up)));
      if (sine < kMinUpSine)
        o.fail("the default up [0, 1, 0] is parallel to the view direction: give camera.up");
    }

    const Range pixels = Range::closed(1, kMaxResolution);
    const JsonValue res =
        o.required("resolution", fmt::format("[width, height], integers{}", pixels.describe()));
    const auto wh = res.as_array(2, 2);
    cam.width = wh[0].as_int(pixels);
    cam.height = wh[1].as_int(pixels);

    if (o.exactly_one_of({"fov_y", "image_plane"}) == "fov_y") {
      const double fov = o.get_double("fov_y", Range::open(0.0, 180.0));
      const double top = std::tan(0.5 * fov * 3.14159265358979323846 / 180.0);
      const double aspect = static_cast<double>(cam.width) / cam.height;
      cam.image_distance = 1.0f;
      cam.top = static_cast<float>(top);
      cam.bottom = -cam.top;
      cam.right = static_cast<float>(top * aspect);
      cam.left = -cam.right;
    } else {
      JsonObject p = o.required("image_plane").as_object();
      cam.image_distance = p.get_float("distance", Range::greater_than(0.0));
      cam.left = p.get_float("left");
      cam.right = p.get_float("right");
      cam.top = p.get_float("top");
      cam.bottom = p.get_float("bottom");
      if (!(cam.right > cam.left))
        p.required("right").fail(fmt::format("expected right > left ({})", cam.left));
      if (!(cam.top > cam.bottom))
        p.required("top").fail(fmt::format("expected top > bottom ({})", cam.bottom));
      p.finish();
    }
    o.finish();
  }

  // --- materials -------------------------------------------------------------------------

  void read_materials(const JsonValue& value) {
    JsonObject o = value.as_object();
    for (const auto& [name, v] : o.members()) {
      if (name.empty()) v.fail("a material name must not be empty");
      JsonObject m = v.as_object();
      Material mat;
      mat.name = name;
      mat.kind = m.get_enum("type", kMaterialTypes);
      switch (mat.kind) {
        case MaterialKind::Diffuse:
          mat.albedo = m.get_vec3("albedo", kUnitInterval);
          break;
        case MaterialKind::Mirror:
          mat.albedo = m.get_vec3_or("reflectance", vec3(1.0f), kUnitInterval);
          break;
        case MaterialKind::Dielectric:
          mat.ior = m.get_float("ior", Range::left_open(0.0, 10.0));
          mat.albedo = vec3(1.0f);  // clear glass; there is no tint in the format
          break;
        case MaterialKind::RoughConductor:
          mat.albedo = m.get_vec3("reflectance", kUnitInterval);
          mat.roughness = m.get_float("roughness", kRoughness);
          break;
        case MaterialKind::RoughDielectric:
          mat.ior = m.get_float("ior", Range::left_open(0.0, 10.0));
          mat.roughness = m.get_float("roughness", kRoughness);
          mat.albedo = vec3(1.0f);
          break;
      }
      m.finish();
      material_names_.push_back(name);
      scene_.materials.push_back(std::move(mat));
    }
  }

  uint32_t material_index(const JsonValue& value) const {
    const std::string name = value.as_string();
    for (size_t i = 0; i < material_names_.size(); ++i)
      if (material_names_[i] == name) return static_cast<uint32_t>(i);
    value.fail("unknown material " + single_quoted(name) + did_you_mean(name, material_names_) +
               (material_names_.empty() ? "; the scene defines no materials"
                                        : "; defined materials: " + join_quoted(material_names_)));
  }

  // --- prototypes and shapes -------------------------------------------------------------

  void read_prototypes(const JsonValue& value) {
    JsonObject o = value.as_object();
    for (const auto& [name, v] : o.members()) {
      if (name.empty()) v.fail("a prototype name must not be empty");
      JsonObject p = v.as_object();
      Prototype proto;
      proto.name = name;
      read_shapes(p.required("shapes", "an array of shapes").as_array(1), proto.shapes, &name);
      p.finish();
      prototype_names_.push_back(name);
      scene_.prototypes.push_back(std::move(proto));
    }
  }

  // A shape as read: everything but its points, which are kept in double until the render
  // frame is known (common/render_frame.h).
  struct ShapeInput {
    Shape shape;
    std::vector<dvec3> points;  // mesh positions, or the centre of a sphere or torus
    JsonValue triangles;        // where the triangles were given, for the zero-area check
  };

  // `prototype` is null for the top-level list, where instances are allowed.
  void read_shapes(const std::vector<JsonValue>& list, std::vector<Shape>& out,
                   const std::string* prototype) {
    for (const JsonValue& element : list) {
      JsonObject o = element.as_object();
      const ShapeType type = o.get_enum("type", kShapeTypes);
      if (type == ShapeType::Instance) {
        if (prototype)
          o.required("type").fail("an instance cannot be part of prototype " +
                                  single_quoted(*prototype) +
                                  ": instances are allowed only in the top-level shapes array");
        read_instance(o);
      } else {
        ShapeInput input = read_geometry(o, type);
        // Prototypes are in object space: their points are stored as given. Top-level
        // shapes wait for the render frame.
        if (prototype)
          out.push_back(placed(std::move(input), dvec3(0.0)));
        else
          pending_shapes_.push_back(std::move(input));
      }
      o.finish();
    }
  }

  ShapeInput read_geometry(JsonObject& o, ShapeType type) {
    Shape s;
    std::vector<dvec3> points;
    JsonValue triangles = o.value();
    s.json_path = o.path();
    s.material = material_index(o.required("material", "the name of a material"));
    s.emission = o.get_vec3_or("emission", vec3(0.0f), kNonNegative);
    s.two_sided_emission = o.get_bool_or("two_sided_emission", false);
    switch (type) {
      case ShapeType::Sphere:
        s.kind = ShapeKind::Sphere;
        points.push_back(o.get_dvec3("center"));
        s.sphere.radius = o.get_float("radius", Range::greater_than(0.0));
        break;
      case ShapeType::Torus:
        // No light sampling exists for a torus: an emissive one would be an area light
        // that only camera-side hits could find.
        if (!is_black(s.emission))
          o.fail(
              "a torus cannot emit (emission must be black or absent): no algorithm can "
              "sample it as a light");
        s.kind = ShapeKind::Torus;
        if (auto centre = o.optional("center"))
          points.push_back(centre->as_dvec3());
        else
          points.push_back(dvec3(0.0));
        s.torus.major_radius = o.get_float("major_radius", Range::greater_than(0.0));
        s.torus.minor_radius =
            o.get_float("minor_radius", Range::open(0.0, double(s.torus.major_radius)));
        break;
      case ShapeType::Quad: {
        s.kind = ShapeKind::Mesh;
        const JsonValue vertices = o.required("vertices", "an array of 4 points");
        for (const JsonValue& p : vertices.as_array(4, 4)) points.push_back(p.as_dvec3());
        // Both halves share the winding of (v1 - v0) × (v2 - v0).
        s.mesh.triangles = {{0u, 1u, 2u}, {0u, 2u, 3u}};
        triangles = vertices;
        break;
      }
      case ShapeType::Mesh:
        s.kind = ShapeKind::Mesh;
        if (o.exactly_one_of({"file", "positions"}) == "file") {
          s.mesh = read_mesh_file(o.required("file"));
          // OBJ files hold single precision: their points are exact in double.
          points.assign(s.mesh.positions.begin(), s.mesh.positions.end());
          triangles = o.required("file");
        } else {
          read_inline_mesh(o, s.mesh, points);
          triangles = o.required("triangles");
        }
        break;
      case ShapeType::Instance:
        break;  // handled by the caller
    }
    return {std::move(s), std::move(points), triangles};
  }

  void read_inline_mesh(JsonObject& o, TriangleMesh& mesh, std::vector<dvec3>& points) {
    for (const JsonValue& p : o.required("positions", "an array of points [x, y, z]").as_array(3))
      points.push_back(p.as_dvec3());
    const size_t n = points.size();
    const Range index_range = Range::closed(0.0, static_cast<double>(n - 1));
    for (const JsonValue& t :
         o.required("triangles", "an array of index triples [i, j, k]").as_array(1)) {
      const auto corners = t.as_array(3, 3);
      glm::uvec3 tri;
      for (int c = 0; c < 3; ++c)
        tri[c] = static_cast<uint32_t>(corners[static_cast<size_t>(c)].as_int(index_range));
      mesh.triangles.push_back(tri);
    }
    if (auto normals = o.optional("normals")) {
      // One normal per position, like the positions they shade; each must have a direction.
      for (const JsonValue& v : normals->as_array(n, n)) mesh.normals.push_back(v.as_direction());
    }
  }

  TriangleMesh read_mesh_file(const JsonValue& value) {
    fs::path path(value.as_nonempty_string());
    if (path.is_relative()) path = base_dir_ / path;
    const std::string display = path.lexically_normal().string();
    std::string why;
    const auto text = try_read_text_file(path, &why);
    if (!text) value.fail("cannot read mesh file '" + display + "': " + why);
    ObjMesh obj;
    try {
      obj = parse_obj_mesh(*text, display);
    } catch (const InputError& e) {
      // The OBJ file is the one at fault; say where the scene refers to it.
      throw InputError(e.file(), e.where(),
                       e.detail() + " (mesh for " + file_name_ + ": " + value.path() + ")");
    }
    for (const std::string& w : obj.warnings)
      scene_.load_report.warnings.push_back(display + ": " + w + " (" + value.path() + ")");
    return std::move(obj.mesh);
  }

  // A triangle whose float edge cross product (what Embree computes as Ng) is zero, subnormal
  // (flushed to zero under FTZ/DAZ) or not finite has no usable normal: it is skipped and
  // reported rather than turned into NaN shading.
  void drop_zero_area_triangles(TriangleMesh& mesh, const JsonValue& where) {
    std::vector<glm::uvec3> kept;
    kept.reserve(mesh.triangles.size());
    for (const glm::uvec3& t : mesh.triangles) {
      const vec3 p0 = mesh.positions[t.x], p1 = mesh.positions[t.y], p2 = mesh.positions[t.z];
      const vec3 c = glm::cross(p1 - p0, p2 - p0);
      const bool usable = is_finite(c) && max_component(glm::abs(c)) >= FLT_MIN;
      if (usable) kept.push_back(t);
    }
    const size_t skipped = mesh.triangles.size() - kept.size();
    if (skipped == 0) return;
    if (kept.empty())
      where.fail(
          fmt::format("expected at least one triangle with non-zero area; all {} are "
                      "degenerate",
                      mesh.triangles.size()));
    scene_.load_report.zero_area_triangles_skipped += skipped;
    scene_.load_report.warnings.push_back(fmt::format("{}: skipped {} of {}", where.path(),
                                                      counted(skipped, "zero-area triangle"),
                                                      mesh.triangles.size()));
    mesh.triangles = std::move(kept);
  }

  // --- instances -------------------------------------------------------------------------

  void read_instance(JsonObject& o) {
    Instance inst;
    inst.json_path = o.path();
    const JsonValue proto = o.required("prototype", "the name of a prototype");
    const std::string name = proto.as_string();
    const auto it = std::find(prototype_names_.begin(), prototype_names_.end(), name);
    if (it == prototype_names_.end())
      proto.fail("unknown prototype " + single_quoted(name) + did_you_mean(name, prototype_names_) +
                 (prototype_names_.empty()
                      ? "; the scene defines no prototypes"
                      : "; defined prototypes: " + join_quoted(prototype_names_)));
    inst.prototype = static_cast<uint32_t>(it - prototype_names_.begin());

    glm::dmat4 object_to_world(1.0);
    std::optional<JsonValue> transform = o.optional("transform");
    if (transform) object_to_world = read_transform(*transform);
    scene_.instances.push_back(std::move(inst));
    pending_instances_.push_back({object_to_world, transform});
  }

  // Stores `input` with its points relative to `origin`, and drops the triangles that have no
  // area in the coordinates actually stored.
  Shape placed(ShapeInput input, const dvec3& origin) {
    Shape& s = input.shape;
    if (s.kind == ShapeKind::Sphere) {
      s.sphere.center = vec3(input.points[0] - origin);
    } else if (s.kind == ShapeKind::Torus) {
      s.torus.center = vec3(input.points[0] - origin);
    } else {
      s.mesh.positions.resize(input.points.size());
      for (size_t i = 0; i < input.points.size(); ++i)
        s.mesh.positions[i] = vec3(input.points[i] - origin);
      drop_zero_area_triangles(s.mesh, input.triangles);
    }
    return std::move(s);
  }

  // The world bounds of everything placed in the scene (not the camera), in double.
  WorldBounds world_bounds() const {
    WorldBounds bounds;
    for (const ShapeInput& input : pending_shapes_) {
      const Shape& s = input.shape;
      if (s.kind == ShapeKind::Sphere)
        bounds.add(input.points[0], s.sphere.radius);
      else if (s.kind == ShapeKind::Torus)
        bounds.add(input.points[0], double(s.torus.major_radius) + s.torus.minor_radius);
      else
        for (const dvec3& p : input.points) bounds.add(p);
    }
    for (size_t i = 0; i < scene_.instances.size(); ++i) {
      const glm::dmat4& m = pending_instances_[i].object_to_world;
      for (const Shape& s : scene_.prototypes[scene_.instances[i].prototype].shapes) {
        std::vector<dvec3> corners;
        if (s.kind == ShapeKind::Mesh) {
          corners.assign(s.mesh.positions.begin(), s.mesh.positions.end());
        } else {
          const dvec3 c =
              s.kind == ShapeKind::Sphere ? dvec3(s.sphere.center) : dvec3(s.torus.center);
          const double r = s.kind == ShapeKind::Sphere
                               ? double(s.sphere.radius)
                               : double(s.torus.major_radius) + s.torus.minor_radius;
          for (int k = 0; k < 8; ++k)
            corners.push_back(c + r * dvec3(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1));
        }
        for (const dvec3& p : corners) bounds.add(dvec3(m * glm::dvec4(p, 1.0)));
      }
    }
    for (const dvec3& p : point_light_positions_) bounds.add(p);
    return bounds;
  }

  // Chooses the render frame (common/render_frame.h) and stores every world position
  // relative to it, subtracted in double and rounded to float once.
  void place_in_render_frame() {
    const dvec3 origin = choose_render_origin(camera_position_, world_bounds());
    scene_.world_origin = origin;
    scene_.camera.position = vec3(camera_position_ - origin);
    scene_.shapes.reserve(pending_shapes_.size());
    for (ShapeInput& input : pending_shapes_)
      scene_.shapes.push_back(placed(std::move(input), origin));
    pending_shapes_.clear();
    const glm::dmat4 to_frame = glm::translate(glm::dmat4(1.0), -origin);
    for (size_t i = 0; i < scene_.instances.size(); ++i)
      place_instance(scene_.instances[i], to_frame * pending_instances_[i].object_to_world,
                     pending_instances_[i].transform);
    for (size_t i = 0; i < point_light_positions_.size(); ++i)
      scene_.point_lights[i].position = vec3(point_light_positions_[i] - origin);
  }

  void place_instance(Instance& inst, const glm::dmat4& object_to_frame,
                      const std::optional<JsonValue>& transform) {
    inst.object_to_world = mat4(object_to_frame);
    if (transform) {
      // Stored in float: check the matrix that will actually be used.
      const glm::dmat4 used(inst.object_to_world);
      const double det = glm::determinant(glm::dmat3(used));
      if (!std::isnormal(det) || !all_finite(glm::inverse(used)))
        transform->fail(
            fmt::format("expected an invertible transform; the composed matrix has "
                        "determinant {}",
                        det));
      if (!is_conformal(used)) {
        for (const Shape& s : scene_.prototypes[inst.prototype].shapes)
          if (s.kind == ShapeKind::Sphere && s.is_emissive())
            transform->fail("expected a uniform scale: prototype " +
                            single_quoted(scene_.prototypes[inst.prototype].name) +
                            " has an emissive sphere (" + s.json_path +
                            ") and a non-uniform scale or shear makes it an ellipsoid, "
                            "which cannot be sampled as a spherical light");
      }
    }
  }

  // Ops apply to object points in the order listed: [scale, translate] scales first.
  glm::dmat4 read_transform(const JsonValue& value) {
    glm::dmat4 m(1.0);
    for (const JsonValue& op_value : value.as_array()) {
      JsonObject op = op_value.as_object();
      const std::string kind = op.exactly_one_of({"translate", "scale", "rotate", "matrix"});
      glm::dmat4 step(1.0);
      if (kind == "translate") {
        step = glm::translate(glm::dmat4(1.0), op.get_dvec3("translate"));
      } else if (kind == "scale") {
        const JsonValue s = op.required("scale");
        if (!s.json().is_number() && !s.json().is_array())
          s.fail_expected("a number or an array of 3 numbers, all non-zero");
        const vec3 factors = s.json().is_number() ? vec3(s.as_float()) : s.as_vec3();
        if (factors.x == 0.0f || factors.y == 0.0f || factors.z == 0.0f)
          s.fail("expected non-zero scale factors, got " + s.json().dump());
        step = glm::scale(glm::dmat4(1.0), dvec3(factors));
      } else if (kind == "rotate") {
        JsonObject r = op.required("rotate").as_object();
        const dvec3 axis(r.get_direction("axis"));
        const double degrees = r.get_double("degrees");
        r.finish();
        step = glm::rotate(glm::dmat4(1.0), glm::radians(degrees), axis);
      } else {
        const JsonValue matrix = op.required("matrix");
        const auto rows = matrix.as_array(4, 4);
        for (int r = 0; r < 4; ++r) {
          const auto row = rows[static_cast<size_t>(r)].as_array(4, 4);
          // JSON lists rows; glm indexes [column][row].
          for (int c = 0; c < 4; ++c) step[c][r] = row[static_cast<size_t>(c)].as_double();
        }
        if (step[0][3] != 0.0 || step[1][3] != 0.0 || step[2][3] != 0.0 || step[3][3] != 1.0)
          rows[3].fail_expected("[0, 0, 0, 1] (the matrix must be affine)");
      }
      op.finish();
      m = step * m;
    }
    return m;
  }

  // --- lights ----------------------------------------------------------------------------

  void read_lights(const JsonValue& value) {
    for (const JsonValue& element : value.as_array()) {
      JsonObject o = element.as_object();
      switch (o.get_enum("type", kLightTypes)) {
        case LightType::Point: {
          PointLight l;
          point_light_positions_.push_back(o.get_dvec3("position"));
          l.intensity = o.get_vec3("intensity", kNonNegative);
          scene_.point_lights.push_back(l);
          break;
        }
        case LightType::Directional: {
          DirectionalLight l;
          l.direction = o.get_direction("direction");
          l.irradiance = o.get_vec3("irradiance", kNonNegative);
          scene_.directional_lights.push_back(l);
          break;
        }
      }
      o.finish();
    }
  }

  std::string file_name_;
  fs::path base_dir_;
  Scene scene_;
  std::vector<std::string> material_names_;   // index = Scene::materials index
  std::vector<std::string> prototype_names_;  // index = Scene::prototypes index

  // World positions in double, waiting for place_in_render_frame.
  struct InstanceInput {
    glm::dmat4 object_to_world;
    std::optional<JsonValue> transform;  // where it was given, for messages
  };
  dvec3 camera_position_{0.0};
  std::vector<ShapeInput> pending_shapes_;
  std::vector<InstanceInput> pending_instances_;  // index = Scene::instances index
  std::vector<dvec3> point_light_positions_;      // index = Scene::point_lights index
};

}  // namespace

Scene load_scene(const std::filesystem::path& file) {
  const std::string extension = lowercase(file.extension().string());
  if (extension == ".xml") return load_mitsuba_xml_scene(file);
  for (const auto& [other, name] : kUnsupportedSceneFormats)
    if (extension == other)
      throw InputError(file.string(), "",
                       std::string("cannot load ") + name +
                           " scenes; supported: gibench's JSON format (.json, "
                           "docs/scene-format.md) and a Mitsuba 3 XML subset (.xml); a mesh "
                           "file goes inside a scene (a JSON \"mesh\" shape, or a Mitsuba "
                           "\"obj\"/\"ply\" shape)");
  return parse_scene(read_text_file(file), file);
}

Scene parse_scene(std::string_view json_text, const std::filesystem::path& file) {
  return build_scene(parse_json_text(json_text, file.string()), file);
}

Scene build_scene(const nlohmann::json& root, const std::filesystem::path& file) {
  Scene scene = SceneReader(file).read(root);
  check_scene_extent(scene, file.string());
  return scene;
}

}  // namespace gibench
