#include "common/mitsuba_xml_export.h"

#include <fmt/format.h>
#include <pugixml.hpp>

#include <bit>
#include <cmath>
#include <cstring>
#include <set>
#include <sstream>
#include <system_error>

#include "common/image_io.h"
#include "common/input_error.h"

namespace gibench {

namespace {

namespace fs = std::filesystem;

static_assert(std::endian::native == std::endian::little,
              "the PLY writer copies floats and integers byte for byte as little-endian");

// Relative tolerances for "the window is centred" and "pixels are square": a window the JSON
// loader derives from fov_y is exact to float rounding (about 1e-7).
constexpr double kCentredTolerance = 1e-6;
constexpr double kSquarePixelTolerance = 1e-5;
constexpr double kPi = 3.14159265358979323846;

// The `<default>` parameters (common/mitsuba_xml_export.h).
constexpr int kDefaultSamplesPerPixel = 64;
constexpr int kDefaultMaxDepth = 65;
constexpr int kDefaultRussianRouletteDepth = 5;

// Shortest text that reads back as the same float (or double): fmt's "{}" is the shortest
// round-trip representation, so the importer's double parse rounds back to the stored float.
std::string number(float v) {
  return fmt::format("{}", v);
}
std::string number(double v) {
  return fmt::format("{}", v);
}
std::string rgb_text(const Color& c) {
  return fmt::format("{}, {}, {}", c.r, c.g, c.b);
}

std::string triple_text(const vec3& v) {
  return fmt::format("({}, {}, {})", v.x, v.y, v.z);
}

// Row by row, as Mitsuba's <matrix value="..."> reads it.
std::string matrix_text(const glm::dmat4& m) {
  std::string out;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) {
      if (!out.empty()) out += ' ';
      out += number(m[c][r]);
    }
  return out;
}

const char* mitsuba_bsdf_type(MaterialKind kind) {
  switch (kind) {
    case MaterialKind::Diffuse:
      return "diffuse";
    case MaterialKind::Mirror:
      return "conductor";
    case MaterialKind::RoughConductor:
      return "roughconductor";
    case MaterialKind::Dielectric:
      return "dielectric";
    case MaterialKind::RoughDielectric:
      return "roughdielectric";
  }
  return "";
}

bool is_opaque(MaterialKind kind) {
  return kind == MaterialKind::Diffuse || kind == MaterialKind::Mirror ||
         kind == MaterialKind::RoughConductor;
}

// --- obstacles ----------------------------------------------------------------------------

void camera_obstacles(const CameraDesc& c, std::vector<std::string>& out) {
  const double width = static_cast<double>(c.right) - c.left;
  const double height = static_cast<double>(c.top) - c.bottom;
  if (std::fabs(static_cast<double>(c.left) + c.right) > kCentredTolerance * width ||
      std::fabs(static_cast<double>(c.top) + c.bottom) > kCentredTolerance * height)
    out.push_back(fmt::format(
        "camera: the image window is off-centre (left {}, right {}, top {}, bottom {}): "
        "Mitsuba would need principal_point_offset_x/y, which gibench's importer refuses, so "
        "the export could not be checked by reading it back",
        c.left, c.right, c.top, c.bottom));
  const double window_aspect = width / height;
  const double pixel_aspect = static_cast<double>(c.width) / c.height;
  if (std::fabs(window_aspect - pixel_aspect) > kSquarePixelTolerance * pixel_aspect)
    out.push_back(fmt::format(
        "camera: non-square pixels (the window's aspect {} differs from the resolution's "
        "{}x{} = {}): Mitsuba's perspective sensor has square pixels",
        window_aspect, c.width, c.height, pixel_aspect));
}

void shape_obstacles(const Shape& shape, const std::string& where, bool in_prototype,
                     std::vector<std::string>& out) {
  if (shape.kind == ShapeKind::Torus)
    out.push_back(fmt::format(
        "{}{}: an analytic torus: Mitsuba 3 has no torus shape (and a tessellation would not "
        "render the same image)",
        where, shape.json_path));
  if (!shape.is_emissive()) return;
  if (in_prototype)
    out.push_back(fmt::format(
        "{}{}: an emitter inside a prototype: Mitsuba does not allow emitters in a shapegroup",
        where, shape.json_path));
  if (shape.two_sided_emission)
    out.push_back(fmt::format(
        "{}{}: two-sided emission: Mitsuba's area emitter radiates from the front side only", where,
        shape.json_path));
  if (shape.kind == ShapeKind::Mesh && !shape.mesh.normals.empty())
    out.push_back(fmt::format(
        "{}{}: an emitting mesh with shading normals: Mitsuba's area emitter takes its "
        "emitting side and its cosines from the interpolated shading normal, gibench from the "
        "geometric normal",
        where, shape.json_path));
}

// A '$' in a value Mitsuba reads as a `<default>` parameter reference.
void name_obstacle(const std::string& name, const std::string& what,
                   std::vector<std::string>& out) {
  if (name.find('$') != std::string::npos)
    out.push_back(fmt::format(
        "{} '{}': contains '$', which Mitsuba reads as a reference to a <default> parameter", what,
        name));
}

// The materials some shape uses, in index order: only those are written.
std::vector<uint32_t> used_materials(const Scene& scene) {
  std::set<uint32_t> used;
  for (const Shape& s : scene.shapes) used.insert(s.material);
  for (const Prototype& p : scene.prototypes)
    for (const Shape& s : p.shapes) used.insert(s.material);
  return {used.begin(), used.end()};
}

// --- binary PLY -----------------------------------------------------------------------------

template <typename T>
void append_bytes(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

// Stanford PLY, binary_little_endian 1.0: float x, y, z (and nx, ny, nz when the mesh has
// shading normals) per vertex, one uchar-counted int list of three indices per triangle, in
// the stored winding so that Mitsuba's face normal (p1 - p0) × (p2 - p0) is gibench's.
std::string ply_bytes(const TriangleMesh& mesh) {
  const bool normals = !mesh.normals.empty();
  std::string out = fmt::format(
      "ply\nformat binary_little_endian 1.0\ncomment written by gibench export\n"
      "element vertex {}\nproperty float x\nproperty float y\nproperty float z\n",
      mesh.positions.size());
  if (normals) out += "property float nx\nproperty float ny\nproperty float nz\n";
  out += fmt::format("element face {}\nproperty list uchar int vertex_indices\nend_header\n",
                     mesh.triangles.size());
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    for (int a = 0; a < 3; ++a) append_bytes(out, mesh.positions[i][a]);
    if (normals)
      for (int a = 0; a < 3; ++a) append_bytes(out, mesh.normals[i][a]);
  }
  for (const glm::uvec3& t : mesh.triangles) {
    append_bytes(out, static_cast<uint8_t>(3));
    for (int a = 0; a < 3; ++a) append_bytes(out, static_cast<int32_t>(t[a]));
  }
  return out;
}

// --- XML ------------------------------------------------------------------------------------

struct MeshFile {
  fs::path path;  // beside the XML
  std::string bytes;
};

// An XML comment cannot contain "--".
std::string comment_text(std::string text) {
  for (size_t at = text.find("--"); at != std::string::npos; at = text.find("--", at))
    text.replace(at, 2, "- -");
  return text;
}

pugi::xml_node add_value(pugi::xml_node parent, const char* tag, const char* name,
                         const std::string& value) {
  pugi::xml_node node = parent.append_child(tag);
  node.append_attribute("name") = name;
  node.append_attribute("value") = value.c_str();
  return node;
}

void add_xyz(pugi::xml_node parent, const char* tag, const char* name, const vec3& v) {
  pugi::xml_node node = parent.append_child(tag);
  node.append_attribute("name") = name;
  node.append_attribute("x") = number(v.x).c_str();
  node.append_attribute("y") = number(v.y).c_str();
  node.append_attribute("z") = number(v.z).c_str();
}

class MitsubaXmlWriter {
 public:
  MitsubaXmlWriter(const Scene& scene, const fs::path& xml_file)
      : scene_(scene),
        mesh_folder_name_(xml_file.stem().string() + "-meshes"),
        mesh_folder_(xml_file.parent_path() / mesh_folder_name_) {}

  std::string write_document() {
    pugi::xml_document doc;
    pugi::xml_node declaration = doc.append_child(pugi::node_declaration);
    declaration.append_attribute("version") = "1.0";
    declaration.append_attribute("encoding") = "utf-8";
    doc.append_child(pugi::node_comment).set_value(comment_text(header_comment()).c_str());
    pugi::xml_node root = doc.append_child("scene");
    root.append_attribute("version") = "3.0.0";
    add_default(root, "spp", kDefaultSamplesPerPixel);
    add_default(root, "max_depth", kDefaultMaxDepth);
    add_default(root, "rr_depth", kDefaultRussianRouletteDepth);

    pugi::xml_node integrator = root.append_child("integrator");
    integrator.append_attribute("type") = "path";
    add_value(integrator, "integer", "max_depth", "$max_depth");
    add_value(integrator, "integer", "rr_depth", "$rr_depth");

    write_sensor(root);
    for (const uint32_t m : used_materials(scene_)) write_material(root, m);
    for (size_t i = 0; i < scene_.shapes.size(); ++i)
      write_shape(root, scene_.shapes[i], fmt::format("shape-{}.ply", i));
    write_instances(root);
    write_lights(root);

    std::ostringstream text;
    doc.save(text, "  ");  // pugixml escapes names and paths in attribute values
    return text.str();
  }

  const std::vector<MeshFile>& meshes() const { return meshes_; }

 private:
  std::string header_comment() const {
    const dvec3 o = scene_.world_origin;
    std::string text = fmt::format(
        " Written by gibench's Mitsuba export from {} (scene '{}'); docs/scene-format.md, "
        "\"Exporting to Mitsuba 3\", says what maps to what. ",
        scene_.source_file, scene_.metadata.name);
    if (o != dvec3(0.0))
      text += fmt::format(
          "Every position is in gibench's render frame: the world position minus ({}, {}, {}), "
          "the same image with smaller coordinates. ",
          o.x, o.y, o.z);
    return text;
  }

  static void add_default(pugi::xml_node root, const char* name, int value) {
    pugi::xml_node node = root.append_child("default");
    node.append_attribute("name") = name;
    node.append_attribute("value") = std::to_string(value).c_str();
  }

  // Mitsuba's camera looks along its local +z with +y up and +x to the image's left
  // (common/mitsuba_xml_loader.cpp reads it so); gibench's right is u = w × v, so local +x
  // is -u = v × w, and local +y the up vector made perpendicular to w as common/camera.cpp
  // does. The field of view is vertical: the importer hands it to the JSON loader's fov_y,
  // which rebuilds top = tan(fov_y / 2) and right = top · width / height at distance 1.
  void write_sensor(pugi::xml_node root) {
    const CameraDesc& c = scene_.camera;
    const dvec3 w = glm::normalize(dvec3(c.direction));
    const dvec3 left = glm::normalize(glm::cross(dvec3(c.up), w));
    const dvec3 up = glm::cross(w, left);
    glm::dmat4 to_world(1.0);
    to_world[0] = glm::dvec4(left, 0.0);
    to_world[1] = glm::dvec4(up, 0.0);
    to_world[2] = glm::dvec4(w, 0.0);
    to_world[3] = glm::dvec4(dvec3(c.position), 1.0);
    const double half_height =
        0.5 * (static_cast<double>(c.top) - c.bottom) / static_cast<double>(c.image_distance);
    const double fov_y = 2.0 * std::atan(half_height) * 180.0 / kPi;

    pugi::xml_node sensor = root.append_child("sensor");
    sensor.append_attribute("type") = "perspective";
    add_value(sensor, "float", "fov", number(fov_y));
    add_value(sensor, "string", "fov_axis", "y");
    pugi::xml_node transform = sensor.append_child("transform");
    transform.append_attribute("name") = "to_world";
    transform.append_child("matrix").append_attribute("value") = matrix_text(to_world).c_str();
    pugi::xml_node sampler = sensor.append_child("sampler");
    sampler.append_attribute("type") = "independent";
    add_value(sampler, "integer", "sample_count", "$spp");
    pugi::xml_node film = sensor.append_child("film");
    film.append_attribute("type") = "hdrfilm";
    add_value(film, "integer", "width", std::to_string(c.width));
    add_value(film, "integer", "height", std::to_string(c.height));
    add_value(film, "string", "pixel_format", "rgb");
    film.append_child("rfilter").append_attribute("type") = "box";
  }

  // gibench's diffuse, mirror and rough conductor reflect on both sides (common/bsdf.cpp
  // flips the normals towards wo); Mitsuba's opaque BSDFs are black from behind unless
  // wrapped in `twosided`. Dielectrics are two-sided in both.
  void write_material(pugi::xml_node root, uint32_t index) {
    const Material& m = scene_.materials[index];
    pugi::xml_node outer = root.append_child("bsdf");
    pugi::xml_node bsdf = outer;
    if (is_opaque(m.kind)) {
      outer.append_attribute("type") = "twosided";
      bsdf = outer.append_child("bsdf");
    }
    bsdf.append_attribute("type") = mitsuba_bsdf_type(m.kind);
    outer.append_attribute("id") = m.name.c_str();
    switch (m.kind) {
      case MaterialKind::Diffuse:
        add_value(bsdf, "rgb", "reflectance", rgb_text(m.albedo));
        break;
      case MaterialKind::Mirror:
        add_value(bsdf, "string", "material", "none");
        add_value(bsdf, "rgb", "specular_reflectance", rgb_text(m.albedo));
        break;
      case MaterialKind::RoughConductor:
        // F0 = 1 (checked as an obstacle): Schlick's Fresnel is then 1 at every angle,
        // Mitsuba's ideal reflector (material "none").
        add_value(bsdf, "string", "distribution", "ggx");
        add_value(bsdf, "float", "alpha", number(m.roughness));
        add_value(bsdf, "string", "material", "none");
        break;
      case MaterialKind::Dielectric:
        add_value(bsdf, "float", "int_ior", number(m.ior));
        add_value(bsdf, "float", "ext_ior", "1");
        break;
      case MaterialKind::RoughDielectric:
        add_value(bsdf, "string", "distribution", "ggx");
        add_value(bsdf, "float", "alpha", number(m.roughness));
        add_value(bsdf, "float", "int_ior", number(m.ior));
        add_value(bsdf, "float", "ext_ior", "1");
        break;
    }
  }

  void write_shape(pugi::xml_node parent, const Shape& shape, const std::string& mesh_name) {
    pugi::xml_node node = parent.append_child("shape");
    if (shape.kind == ShapeKind::Sphere) {
      node.append_attribute("type") = "sphere";
      add_xyz(node, "point", "center", shape.sphere.center);
      add_value(node, "float", "radius", number(shape.sphere.radius));
    } else {
      node.append_attribute("type") = "ply";
      const fs::path relative = fs::path(mesh_folder_name_) / mesh_name;
      add_value(node, "string", "filename", relative.generic_string());
      // Without this Mitsuba (and the importer, reading what Mitsuba reads) would give a mesh
      // without normals smooth vertex normals; gibench shades it flat.
      if (shape.mesh.normals.empty()) add_value(node, "boolean", "face_normals", "true");
      meshes_.push_back({mesh_folder_ / mesh_name, ply_bytes(shape.mesh)});
    }
    node.append_child("ref").append_attribute("id") = scene_.materials[shape.material].name.c_str();
    if (shape.is_emissive()) {
      pugi::xml_node emitter = node.append_child("emitter");
      emitter.append_attribute("type") = "area";
      add_value(emitter, "rgb", "radiance", rgb_text(shape.emission));
    }
  }

  // Prototypes as shapegroups, placed by instances (Mitsuba's `shapegroup` and `instance`
  // shapes); ids that no material uses.
  void write_instances(pugi::xml_node root) {
    std::set<std::string> ids;
    for (const uint32_t m : used_materials(scene_)) ids.insert(scene_.materials[m].name);
    std::vector<std::string> group_ids;
    for (size_t p = 0; p < scene_.prototypes.size(); ++p) {
      std::string id = "shapegroup-" + scene_.prototypes[p].name;
      while (ids.count(id)) id += "'";
      ids.insert(id);
      group_ids.push_back(id);
    }
    std::vector<bool> placed(scene_.prototypes.size(), false);
    for (const Instance& instance : scene_.instances) placed[instance.prototype] = true;
    for (size_t p = 0; p < scene_.prototypes.size(); ++p) {
      if (!placed[p]) continue;
      pugi::xml_node group = root.append_child("shape");
      group.append_attribute("type") = "shapegroup";
      group.append_attribute("id") = group_ids[p].c_str();
      const Prototype& prototype = scene_.prototypes[p];
      for (size_t s = 0; s < prototype.shapes.size(); ++s)
        write_shape(group, prototype.shapes[s], fmt::format("prototype-{}-shape-{}.ply", p, s));
    }
    for (const Instance& instance : scene_.instances) {
      pugi::xml_node node = root.append_child("shape");
      node.append_attribute("type") = "instance";
      node.append_child("ref").append_attribute("id") = group_ids[instance.prototype].c_str();
      pugi::xml_node transform = node.append_child("transform");
      transform.append_attribute("name") = "to_world";
      transform.append_child("matrix").append_attribute("value") =
          matrix_text(glm::dmat4(instance.object_to_world)).c_str();
    }
  }

  void write_lights(pugi::xml_node root) {
    for (const PointLight& light : scene_.point_lights) {
      pugi::xml_node e = root.append_child("emitter");
      e.append_attribute("type") = "point";
      add_xyz(e, "point", "position", light.position);
      add_value(e, "rgb", "intensity", rgb_text(light.intensity));
    }
    for (const DirectionalLight& light : scene_.directional_lights) {
      pugi::xml_node e = root.append_child("emitter");
      e.append_attribute("type") = "directional";
      // Both name the direction the light travels.
      add_xyz(e, "vector", "direction", light.direction);
      add_value(e, "rgb", "irradiance", rgb_text(light.irradiance));
    }
    if (!is_black(scene_.background)) {
      pugi::xml_node e = root.append_child("emitter");
      e.append_attribute("type") = "constant";
      add_value(e, "rgb", "radiance", rgb_text(scene_.background));
    }
  }

  const Scene& scene_;
  std::string mesh_folder_name_;
  fs::path mesh_folder_;
  std::vector<MeshFile> meshes_;
};

}  // namespace

std::vector<std::string> mitsuba_export_obstacles(const Scene& scene) {
  std::vector<std::string> out;
  camera_obstacles(scene.camera, out);
  for (const uint32_t index : used_materials(scene)) {
    const Material& m = scene.materials[index];
    name_obstacle(m.name, "material", out);
    if (m.kind == MaterialKind::RoughConductor && m.albedo != Color(1.0f))
      out.push_back(fmt::format(
          "materials.{}: a rough conductor with reflectance {} (F0 < 1): gibench follows "
          "Schlick's Fresnel from F0, Mitsuba's roughconductor has no Schlick term (only F0 = 1, "
          "where both reflect everything, maps exactly)",
          m.name, triple_text(m.albedo)));
  }
  for (const Shape& shape : scene.shapes) shape_obstacles(shape, "", false, out);
  for (const Prototype& p : scene.prototypes) {
    name_obstacle(p.name, "prototype", out);
    for (const Shape& shape : p.shapes)
      shape_obstacles(shape, fmt::format("prototypes.{}.", p.name), true, out);
  }
  return out;
}

std::vector<fs::path> export_mitsuba_xml(const Scene& scene, const fs::path& xml_file) {
  std::vector<std::string> obstacles = mitsuba_export_obstacles(scene);
  if (xml_file.stem().string().find('$') != std::string::npos)
    obstacles.push_back(fmt::format(
        "the output name '{}' contains '$', which Mitsuba would read in the mesh paths as a "
        "reference to a <default> parameter",
        xml_file.string()));
  if (!obstacles.empty()) {
    std::string message = fmt::format(
        "cannot be written as Mitsuba 3 XML that renders the same image ({}; nothing was "
        "written):",
        obstacles.size() == 1 ? std::string("1 obstacle")
                              : fmt::format("{} obstacles", obstacles.size()));
    for (const std::string& o : obstacles) message += "\n  " + o;
    throw InputError(scene.source_file, "", message);
  }

  MitsubaXmlWriter writer(scene, xml_file);
  const std::string xml = writer.write_document();
  // Meshes first, the XML last: a reader never finds an XML whose meshes are missing, and a
  // failure removes what this call wrote.
  std::vector<fs::path> written;
  try {
    for (const MeshFile& mesh : writer.meshes()) {
      write_text_file_atomically(mesh.path, mesh.bytes);
      written.push_back(mesh.path);
    }
    write_text_file_atomically(xml_file, xml);
    written.push_back(xml_file);
  } catch (...) {
    std::error_code ignored;
    for (const fs::path& p : written) fs::remove(p, ignored);
    throw;
  }
  return written;
}

}  // namespace gibench
