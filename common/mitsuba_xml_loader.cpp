#include "common/mitsuba_xml_loader.h"

#include <fmt/format.h>
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <map>
#include <optional>
#include <set>

#include "common/counted.h"
#include "common/input_error.h"
#include "common/json_reader.h"
#include "common/mitsuba_builtin_meshes.h"
#include "common/mitsuba_xml_document.h"
#include "common/mitsuba_xml_object.h"
#include "common/obj_mesh.h"
#include "common/ply_mesh.h"
#include "common/refractive_index_table.h"
#include "common/scene_loader.h"
#include "common/vertex_normals.h"

namespace gibench {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const Range kUnitInterval = Range::closed(0.0, 1.0);
const Range kNonNegative = Range::at_least(0.0);
// Relative tolerance for "this linear map scales uniformly" (the JSON loader's bound).
constexpr double kConformalTolerance = 1e-5;
// Mitsuba's defaults (its plugin documentation).
constexpr int kDefaultFilmWidth = 768, kDefaultFilmHeight = 576;
constexpr double kDefaultDiffuseReflectance = 0.5;
const char* const kDefaultMaterialName = "mitsuba default diffuse (reflectance 0.5)";

json triple(const dvec3& v) {
  return json::array({v.x, v.y, v.z});
}

std::string names_list(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "'" : ", '") + n + "'";
  return out;
}

// The uniform scale s of a linear map with AᵀA = s²·I, or nullopt if it is not conformal.
std::optional<double> conformal_scale(const glm::dmat3& a) {
  const glm::dmat3 gram = glm::transpose(a) * a;
  const double s2 = (gram[0][0] + gram[1][1] + gram[2][2]) / 3.0;
  if (!(s2 > 0.0) || !std::isfinite(s2)) return std::nullopt;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r)
      if (std::fabs(gram[c][r] - (c == r ? s2 : 0.0)) > kConformalTolerance * s2)
        return std::nullopt;
  return std::sqrt(s2);
}

bool is_layered_bsdf(std::string_view type) {
  return type == "plastic" || type == "roughplastic" || type == "principled" ||
         type == "principledthin";
}

// The layered and principled BSDFs have no gibench material (docs/scene-format.md, "BSDFs").
[[noreturn]] void refuse_layered_bsdf(const MitsubaObject& bsdf) {
  bsdf.fail(fmt::format(
      "the '{}' BSDF is not supported: gibench has no layered (coated) material; supported "
      "BSDFs: 'diffuse', 'conductor' (smooth, material=\"none\"), 'roughconductor' and "
      "'roughdielectric' (GGX), 'dielectric', 'twosided'",
      bsdf.type()));
}

class MitsubaSceneMapper {
 public:
  MitsubaSceneMapper(const XmlElement& root, const fs::path& file)
      : root_(root), ids_(root), file_(file) {}

  json map() {
    scene_ = {{"format", 1}, {"name", file_.stem().string()}};
    scene_["materials"] = json::object();
    scene_["shapes"] = json::array();
    scene_["lights"] = json::array();
    const XmlElement* sensor = nullptr;
    for (const XmlElement& child : root_.children) {
      const std::string& tag = child.tag;
      if (tag == "sensor") {
        if (sensor)
          child.location.fail(
              fmt::format("a second <sensor> (the first is at {}): gibench "
                          "renders one camera per scene",
                          sensor->location.describe()));
        sensor = &child;
        map_sensor(child);
      } else if (tag == "shape") {
        MitsubaObject probe(child, ids_);
        if (probe.type() == "shapegroup")
          map_shapegroup(child);
        else if (probe.type() == "instance")
          map_instance(child);
        else
          map_shape(child);
      } else if (tag == "bsdf") {
        material_for(child);  // validated and defined even if no shape uses it
      } else if (tag == "emitter") {
        map_emitter(child);
      } else if (tag == "integrator") {
        note_integrator(child);
      } else if (tag == "texture") {
        MitsubaObject texture(child, ids_);
        texture.fail(
            "textures are not supported: gibench materials and emitters take constant "
            "colours");
      } else if (tag == "medium" || tag == "phase" || tag == "volume") {
        child.location.fail(fmt::format("{} is not supported: gibench has no participating media",
                                        child.describe()));
      } else if (tag == "film" || tag == "sampler" || tag == "rfilter") {
        child.location.fail(
            fmt::format("{} must be inside a <sensor> (Mitsuba reads it there)", child.describe()));
      } else {
        child.location.fail(fmt::format(
            "unsupported element {} in <scene>; supported: <sensor>, <shape>, <bsdf>, <emitter>, "
            "<integrator>, <default>, <include>",
            child.describe()));
      }
    }
    if (!sensor)
      root_.location.fail(
          "the scene has no <sensor>: give a <sensor type=\"perspective\"> (gibench has no "
          "default camera)");
    if (one_sided_shapes_ > 0)
      warnings_.push_back(fmt::format(
          "{}: {} use one-sided BSDFs (not wrapped in 'twosided'), imported as gibench's "
          "two-sided materials: their back faces reflect here and are black in Mitsuba; the "
          "images agree where back faces are neither seen nor lit",
          file_.string(), counted(one_sided_shapes_, "shape")));
    return scene_;
  }

  const std::vector<std::string>& warnings() const { return warnings_; }

  // The XML element that produced a JSON path of the mapped document, for errors the JSON
  // loader finds; null if none (a check on the whole scene).
  const XmlElement* origin_of(const std::string& path) const {
    const XmlElement* best = nullptr;
    size_t best_length = 0;
    for (const auto& [prefix, element] : origins_) {
      if (path.compare(0, prefix.size(), prefix) != 0) continue;
      const bool boundary =
          path.size() == prefix.size() || path[prefix.size()] == '.' || path[prefix.size()] == '[';
      if (boundary && prefix.size() >= best_length) {
        best = element;
        best_length = prefix.size();
      }
    }
    return best;
  }

 private:
  void note(const XmlElement& element, const std::string& message) {
    warnings_.push_back(
        fmt::format("{}: {} {}", element.location.describe(), element.describe(), message));
  }

  // --- sensor and film -----------------------------------------------------------------

  void map_sensor(const XmlElement& element) {
    MitsubaObject s(element, ids_);
    if (s.type() != "perspective")
      s.fail("unsupported sensor type; supported: 'perspective' (a pinhole camera)");
    if (s.has("focal_length"))
      s.fail("focal_length is not supported; give the field of view as <float name=\"fov\">");
    if (s.has("principal_point_offset_x") || s.has("principal_point_offset_y"))
      s.fail("principal point offsets are not supported");
    const std::optional<double> fov = s.get_float("fov", Range::open(0.0, 180.0));
    if (!fov) s.fail("needs <float name=\"fov\" value=\"...\"> (degrees)");
    const std::string axis = s.get_string_or("fov_axis", "x");
    const glm::dmat4 to_world = s.get_transform("to_world").value_or(glm::dmat4(1.0));
    for (const char* ignored : {"near_clip", "far_clip", "focus_distance"})
      if (const auto v = s.get_float(ignored, Range::greater_than(0.0)))
        note(element, fmt::format("{} = {} ignored: gibench's pinhole camera has no clipping "
                                  "planes and no focus",
                                  ignored, *v));

    int width = kDefaultFilmWidth, height = kDefaultFilmHeight;
    const auto films = s.plugins("film");
    if (films.size() > 1) films[1].use->location.fail("a sensor has one <film>");
    if (!films.empty()) map_film(*films[0].element, width, height);
    const auto samplers = s.plugins("sampler");
    if (samplers.size() > 1) samplers[1].use->location.fail("a sensor has one <sampler>");
    if (!samplers.empty()) note_sampler(*samplers[0].element);
    s.finish();

    // Mitsuba's camera looks along its local +z with +y up and +x to the image's left
    // (common/mitsuba_xml_transform.h, lookat); gibench's right is u = w × v.
    const glm::dmat3 a(to_world);
    if (!conformal_scale(a))
      s.fail(
          "to_world must be a rotation (with translation and uniform scale) for a camera: "
          "a non-uniform scale or shear distorts the image in a way gibench's camera "
          "cannot represent");
    if (!(glm::determinant(a) > 0.0))
      s.fail(
          "to_world mirrors the camera (negative determinant): the image would be flipped, "
          "which gibench's camera cannot represent");
    json camera;
    camera["position"] = triple(dvec3(to_world[3]));
    camera["direction"] = triple(glm::normalize(a * dvec3(0, 0, 1)));
    camera["up"] = triple(glm::normalize(a * dvec3(0, 1, 0)));
    camera["resolution"] = {width, height};

    // The half extents of the image plane at distance 1 from the field of view along `axis`.
    const double half = std::tan(0.5 * *fov * 3.14159265358979323846 / 180.0);
    const double w = width, h = height;
    std::string along = axis;
    if (axis == "smaller") along = width < height ? "x" : "y";
    if (axis == "larger") along = width < height ? "y" : "x";
    if (along == "y") {
      camera["fov_y"] = *fov;  // exactly the JSON format's fov_y
    } else {
      double right = 0.0, top = 0.0;
      if (along == "x") {
        right = half;
        top = half * h / w;
      } else if (along == "diagonal") {
        const double diagonal = std::hypot(w, h);
        right = half * w / diagonal;
        top = half * h / diagonal;
      } else {
        element.location.fail(
            fmt::format("fov_axis \"{}\" is not one of 'x', 'y', 'diagonal', "
                        "'smaller', 'larger'",
                        axis));
      }
      camera["image_plane"] = {
          {"distance", 1.0}, {"left", -right}, {"right", right}, {"top", top}, {"bottom", -top}};
    }
    scene_["camera"] = camera;
    origins_.emplace_back("camera", &element);
  }

  void map_film(const XmlElement& element, int& width, int& height) {
    MitsubaObject f(element, ids_);
    if (f.type() != "hdrfilm") f.fail("unsupported film type; supported: 'hdrfilm'");
    const Range pixels = Range::closed(1, kMaxResolution);
    width = static_cast<int>(f.get_integer_or("width", kDefaultFilmWidth, pixels));
    height = static_cast<int>(f.get_integer_or("height", kDefaultFilmHeight, pixels));
    // What the film writes to disk, not what it sees: no effect on the rendered radiance.
    for (const char* output : {"pixel_format", "component_format", "file_format"})
      f.get_string(output);
    for (const MitsubaChildPlugin& filter : f.plugins("rfilter")) {
      MitsubaObject r(*filter.element, ids_);
      r.accept_everything();
      if (r.type() != "box")
        note(*filter.element,
             "ignored: gibench films average the samples of each pixel (a box "
             "filter)");
    }
    f.finish();
  }

  void note_sampler(const XmlElement& element) {
    MitsubaObject s(element, ids_);
    const auto count = s.get_integer("sample_count", Range::at_least(1));
    s.accept_everything();
    note(element, fmt::format("{}ignored: gibench takes the sample budget from --spp or --time",
                              count ? fmt::format("(sample_count {}) ", *count) : ""));
  }

  void note_integrator(const XmlElement& element) {
    MitsubaObject s(element, ids_);
    const auto depth = s.get_integer("max_depth");
    s.accept_everything();
    note(element,
         fmt::format("{}ignored: gibench takes the algorithm from --algorithm and its settings "
                     "from --set; its algorithms do not truncate paths at a fixed depth",
                     depth ? fmt::format("(max_depth {}) ", *depth) : ""));
  }

  // --- materials -----------------------------------------------------------------------

  // The name of the gibench material for a <bsdf>, defined on first use.
  std::string material_for(const XmlElement& element) {
    const auto known = material_names_.find(&element);
    if (known != material_names_.end()) return known->second;
    bool one_sided = true;
    const json material = map_bsdf(element, one_sided);
    const std::string* id = element.attribute("id");
    std::string name = id ? *id : fmt::format("bsdf at {}", element.location.describe());
    while (scene_["materials"].contains(name)) name += "'";
    // Mitsuba's dielectrics, smooth and rough, refract from both sides without `twosided`.
    const bool transmissive =
        material["type"] == "dielectric" || material["type"] == "rough_dielectric";
    if (one_sided && !transmissive) one_sided_materials_.insert(name);
    scene_["materials"][name] = material;
    origins_.emplace_back(json_child_path("materials", name), &element);
    material_names_.emplace(&element, name);
    return name;
  }

  json map_bsdf(const XmlElement& element, bool& one_sided) {
    MitsubaObject b(element, ids_);
    json m;
    const std::string& type = b.type();
    if (type == "diffuse") {
      m = {{"type", "diffuse"},
           {"albedo", triple(b.get_color_or("reflectance", dvec3(kDefaultDiffuseReflectance),
                                            kUnitInterval))}};
    } else if (type == "conductor") {
      refuse_conductor_fresnel(b);
      m = {{"type", "mirror"},
           {"reflectance",
            triple(b.get_color_or("specular_reflectance", dvec3(1.0), kUnitInterval))}};
    } else if (type == "dielectric") {
      m = {{"type", "dielectric"}, {"ior", clear_glass_ior(b)}};
    } else if (type == "twosided") {
      const auto inner = b.plugins("bsdf");
      if (inner.size() != 1)
        b.fail(
            fmt::format("expected exactly one nested <bsdf>, got {} (different front and "
                        "back materials are not supported)",
                        inner.size()));
      if (inner[0].element->attribute("type") && *inner[0].element->attribute("type") == "twosided")
        inner[0].use->location.fail("a twosided BSDF inside a twosided BSDF");
      bool inner_one_sided = true;
      m = map_bsdf(*inner[0].element, inner_one_sided);
      one_sided = false;
    } else if (type == "roughconductor" || type == "roughdielectric") {
      m = map_rough_bsdf(b);
    } else if (is_layered_bsdf(type)) {
      refuse_layered_bsdf(b);
    } else {
      b.fail(
          "unsupported BSDF type; supported: 'diffuse', 'conductor' (smooth, "
          "material=\"none\"), 'roughconductor' and 'roughdielectric' (GGX), 'dielectric', "
          "'twosided'");
    }
    b.finish();
    return m;
  }

  // A conductor must be Mitsuba's ideal reflector (material "none", no eta/k): gibench's
  // mirror has a constant reflectance and its rough conductor Schlick's Fresnel from F0.
  static void refuse_conductor_fresnel(MitsubaObject& b) {
    const std::string preset = b.get_string_or("material", "none");
    if (b.has("eta") || b.has("k") || preset != "none")
      b.fail(
          "only the ideal reflector (material=\"none\", no eta/k) is supported: gibench's "
          "conductors have no complex index of refraction; give specular_reflectance instead");
  }

  // n_inside / n_outside of an untinted dielectric.
  double clear_glass_ior(MitsubaObject& b) {
    const double inside = refractive_index(b, "int_ior", "bk7");
    const double outside = refractive_index(b, "ext_ior", "air");
    for (const char* tint : {"specular_reflectance", "specular_transmittance"})
      if (const auto c = b.get_color(tint))
        if (*c != dvec3(1.0))
          b.fail(fmt::format(
              "{} must be 1 (or absent): gibench's dielectrics are clear glass with no tint",
              tint));
    return inside / outside;
  }

  // roughconductor and roughdielectric as gibench's rough_conductor and rough_dielectric
  // (docs/scene-format.md, "BSDFs"): isotropic GGX only, α as given. Mitsuba's default
  // distribution is Beckmann, so "ggx" must be named. A rough conductor maps only with
  // specular_reflectance 1: Mitsuba's material="none" reflects specular_reflectance at every
  // angle, gibench's follows Schlick's Fresnel from F0 = reflectance, and the two agree only
  // where both reflect everything.
  json map_rough_bsdf(MitsubaObject& b) {
    const bool named = b.has("distribution");
    const std::string distribution = b.get_string_or("distribution", "beckmann");
    if (distribution != "ggx")
      b.fail(fmt::format(
          "distribution \"{}\"{} is not supported: gibench's microfacet materials are GGX; give "
          "<string name=\"distribution\" value=\"ggx\"/>",
          distribution, named ? "" : " (Mitsuba's default)"));
    const Range roughness = Range::closed(1e-3, 1.0);
    double alpha = b.get_float_or("alpha", 0.1, roughness);
    const auto alpha_u = b.get_float("alpha_u", roughness);
    const auto alpha_v = b.get_float("alpha_v", roughness);
    if (alpha_u || alpha_v) {
      if (!alpha_u || !alpha_v || *alpha_u != *alpha_v || b.has("alpha"))
        b.fail(
            "anisotropic roughness is not supported: give one alpha (or alpha_u = alpha_v, "
            "without alpha)");
      alpha = *alpha_u;
    }
    b.get_boolean_or("sample_visible", true);  // how Mitsuba samples, not what it renders
    if (b.type() == "roughdielectric")
      return {{"type", "rough_dielectric"}, {"ior", clear_glass_ior(b)}, {"roughness", alpha}};
    refuse_conductor_fresnel(b);
    if (const auto c = b.get_color("specular_reflectance"))
      if (*c != dvec3(1.0))
        b.fail(
            "specular_reflectance must be 1 (or absent) on a roughconductor: gibench's rough "
            "conductor follows Schlick's Fresnel from F0, Mitsuba's material=\"none\" reflects "
            "specular_reflectance at every angle, and the two agree only at 1");
    return {{"type", "rough_conductor"}, {"reflectance", {1.0, 1.0, 1.0}}, {"roughness", alpha}};
  }

  // A number, or a name from common/refractive_index_table.h.
  double refractive_index(MitsubaObject& b, std::string_view name, std::string_view fallback) {
    std::string text(fallback);
    if (b.has(name)) {
      const XmlElement* given = nullptr;
      for (const XmlElement& child : b.element().children)
        if (const std::string* n = child.attribute("name"); n && *n == name) given = &child;
      if (given->tag != "string") return b.get_float(name, Range::greater_than(0.0)).value();
      text = b.get_string(name).value();
    }
    if (const auto ior = named_refractive_index(text)) return *ior;
    b.fail(fmt::format("unknown {} \"{}\"; give a number or one of {}", name, text,
                       names_list(refractive_index_names())));
  }

  std::string default_material() {
    if (!scene_["materials"].contains(kDefaultMaterialName)) {
      scene_["materials"][kDefaultMaterialName] = {
          {"type", "diffuse"}, {"albedo", triple(dvec3(kDefaultDiffuseReflectance))}};
      one_sided_materials_.insert(kDefaultMaterialName);
    }
    return kDefaultMaterialName;
  }

  // --- shapes --------------------------------------------------------------------------

  void map_shape(const XmlElement& element) {
    origins_.emplace_back(json_index_path("shapes", scene_["shapes"].size()), &element);
    scene_["shapes"].push_back(shape_json(element, /*in_group=*/false));
  }

  // A shapegroup (Mitsuba's instancing prototype): its shapes, in its own object space,
  // become a gibench prototype named by its id. A group is only drawn through instances.
  void map_shapegroup(const XmlElement& element) {
    MitsubaObject g(element, ids_);
    const std::string* id = element.attribute("id");
    if (!id) g.fail("a shapegroup needs an id, by which <shape type=\"instance\"> refers to it");
    const auto shapes = g.plugins("shape");
    if (shapes.empty()) g.fail("a shapegroup needs at least one <shape>");
    if (!scene_.contains("prototypes")) scene_["prototypes"] = json::object();
    const std::string path = json_child_path("prototypes", *id);
    origins_.emplace_back(path, &element);
    json prototype_shapes = json::array();
    for (const MitsubaChildPlugin& shape : shapes) {
      MitsubaObject probe(*shape.element, ids_);
      if (probe.type() == "shapegroup" || probe.type() == "instance")
        shape.use->location.fail(
            "a shapegroup holds geometric shapes only: gibench has one level of instancing");
      origins_.emplace_back(json_index_path(path + ".shapes", prototype_shapes.size()),
                            shape.element);
      prototype_shapes.push_back(shape_json(*shape.element, /*in_group=*/true));
    }
    g.finish();
    scene_["prototypes"][*id] = {{"shapes", std::move(prototype_shapes)}};
    group_elements_.emplace(&element, *id);
  }

  // An instance places a shapegroup with its to_world (a `matrix` op of the JSON format).
  void map_instance(const XmlElement& element) {
    MitsubaObject s(element, ids_);
    const auto groups = s.plugins("shape");
    if (groups.size() != 1)
      s.fail("an instance refers to exactly one shapegroup: <ref id=\"...\"/>");
    const auto group = group_elements_.find(groups[0].element);
    if (group == group_elements_.end())
      groups[0].use->location.fail(
          "an instance must refer to a <shape type=\"shapegroup\"> defined before it");
    const glm::dmat4 to_world = s.get_transform("to_world").value_or(glm::dmat4(1.0));
    s.finish();
    json rows = json::array();
    for (int r = 0; r < 4; ++r)
      rows.push_back({to_world[0][r], to_world[1][r], to_world[2][r], to_world[3][r]});
    origins_.emplace_back(json_index_path("shapes", scene_["shapes"].size()), &element);
    scene_["shapes"].push_back({{"type", "instance"},
                                {"prototype", group->second},
                                {"transform", json::array({{{"matrix", rows}}})}});
  }

  // One geometric shape as a JSON shape, in world space (or, in a shapegroup, in the
  // group's object space: Mitsuba applies a grouped shape's to_world before the
  // instance's).
  json shape_json(const XmlElement& element, bool in_group) {
    MitsubaObject s(element, ids_);
    const std::string& type = s.type();
    const glm::dmat4 to_world = s.get_transform("to_world").value_or(glm::dmat4(1.0));
    const bool flip_normals = s.get_boolean_or("flip_normals", false);

    json shape;
    const auto bsdfs = s.plugins("bsdf");
    if (bsdfs.size() > 1) bsdfs[1].use->location.fail("a shape has one <bsdf>");
    shape["material"] = bsdfs.empty() ? default_material() : material_for(*bsdfs[0].element);
    if (one_sided_materials_.count(shape["material"])) ++one_sided_shapes_;
    const auto emitters = s.plugins("emitter");
    if (emitters.size() > 1) emitters[1].use->location.fail("a shape has one <emitter>");
    if (!emitters.empty() && in_group)
      emitters[0].use->location.fail(
          "a shape in a shapegroup cannot emit (Mitsuba refuses emitters in shapegroups)");
    if (!emitters.empty()) {
      MitsubaObject e(*emitters[0].element, ids_);
      if (e.type() != "area") e.fail("a shape's emitter must be 'area' (an emitting surface)");
      shape["emission"] = triple(e.get_color_or("radiance", dvec3(1.0), kNonNegative));
      e.finish();
    }

    if (type == "sphere") {
      const dvec3 center = s.get_point("center").value_or(dvec3(0.0));
      const double radius = s.get_float_or("radius", 1.0, Range::greater_than(0.0));
      if (flip_normals)
        s.fail(
            "flip_normals is not supported for spheres: gibench's analytic spheres face "
            "outwards (it would turn a sphere's light inwards and swap a glass sphere's "
            "inside and outside)");
      const auto scale = conformal_scale(glm::dmat3(to_world));
      if (!scale)
        s.fail(
            "to_world must keep the sphere a sphere (rotation, translation, uniform scale): "
            "gibench has no ellipsoids");
      shape["type"] = "sphere";
      shape["center"] = triple(dvec3(to_world * glm::dvec4(center, 1.0)));
      shape["radius"] = radius * *scale;
    } else if (type == "rectangle" || type == "cube" || type == "disk") {
      const DoubleMesh mesh = type == "rectangle" ? mitsuba_rectangle_mesh()
                              : type == "cube"    ? mitsuba_cube_mesh()
                                                  : mitsuba_disk_mesh();
      set_mesh(shape, s, mesh, to_world, flip_normals);
    } else if (type == "obj" || type == "ply") {
      const std::optional<std::string> filename = s.get_string("filename");
      if (!filename) s.fail("needs <string name=\"filename\" value=\"...\">");
      const bool face_normals = s.get_boolean_or("face_normals", false);
      s.get_boolean_or("flip_tex_coords", false);  // texture coordinates: unused without textures
      TriangleMesh file_mesh = read_mesh_file(element, *filename, type);
      if (face_normals) {
        file_mesh.normals.clear();
      } else if (file_mesh.normals.empty() && !add_angle_weighted_normals(file_mesh)) {
        note(element,
             "has vertices whose smooth normal has no direction: rendered with face "
             "normals, as if face_normals were true");
      }
      DoubleMesh mesh;
      mesh.positions.assign(file_mesh.positions.begin(), file_mesh.positions.end());
      mesh.normals.assign(file_mesh.normals.begin(), file_mesh.normals.end());
      mesh.triangles = std::move(file_mesh.triangles);
      set_mesh(shape, s, mesh, to_world, flip_normals);
    } else {
      s.fail(
          "unsupported shape type; supported: 'obj', 'ply', 'rectangle', 'cube', 'sphere', "
          "'disk', and 'shapegroup' with 'instance' at the top level");
    }
    s.finish();
    return shape;
  }

  TriangleMesh read_mesh_file(const XmlElement& element, const std::string& filename,
                              const std::string& type) {
    fs::path path(filename);
    if (path.is_relative()) path = fs::path(element.location.file).parent_path() / path;
    const std::string display = path.lexically_normal().string();
    std::string why;
    const auto bytes = try_read_text_file(path, &why);
    if (!bytes)
      element.location.fail(
          fmt::format("{}: cannot read mesh file '{}': {}", element.describe(), display, why));
    try {
      if (type == "ply") return parse_ply_mesh(*bytes, display);
      ObjMesh obj = parse_obj_mesh(*bytes, display);
      for (const std::string& w : obj.warnings)
        warnings_.push_back(display + ": " + w + " (" + element.location.describe() + ")");
      return std::move(obj.mesh);
    } catch (const InputError& e) {
      // The mesh file is at fault; say which element refers to it.
      throw InputError(e.file(), e.where(),
                       e.detail() + " (mesh of " + element.describe() + " at " +
                           element.location.describe() + ")");
    }
  }

  // Places an object-space mesh in the world: points by to_world, shading normals by its
  // inverse transpose; flip_normals reverses the winding (the geometric normal) and the
  // shading normals.
  void set_mesh(json& shape, MitsubaObject& s, const DoubleMesh& mesh, const glm::dmat4& to_world,
                bool flip_normals) {
    const glm::dmat3 linear(to_world);
    const double det = glm::determinant(linear);
    if (!std::isnormal(det)) s.fail(fmt::format("to_world is singular (determinant {})", det));
    const glm::dmat3 normal_matrix = glm::transpose(glm::inverse(linear));
    json positions = json::array(), triangles = json::array(), normals = json::array();
    for (const dvec3& p : mesh.positions)
      positions.push_back(triple(dvec3(to_world * glm::dvec4(p, 1.0))));
    for (const glm::uvec3& t : mesh.triangles)
      triangles.push_back(flip_normals ? json::array({t.x, t.z, t.y})
                                       : json::array({t.x, t.y, t.z}));
    for (const dvec3& n : mesh.normals)
      normals.push_back(triple((flip_normals ? -1.0 : 1.0) * glm::normalize(normal_matrix * n)));
    shape["type"] = "mesh";
    shape["positions"] = std::move(positions);
    shape["triangles"] = std::move(triangles);
    if (!mesh.normals.empty()) shape["normals"] = std::move(normals);
  }

  // --- emitters outside shapes ---------------------------------------------------------

  void map_emitter(const XmlElement& element) {
    MitsubaObject e(element, ids_);
    const std::string& type = e.type();
    if (type == "point") {
      const auto position = e.get_point("position");
      const auto to_world = e.get_transform("to_world");
      if (position && to_world) e.fail("give position or to_world, not both");
      const dvec3 p = position ? *position : to_world ? dvec3((*to_world)[3]) : dvec3(0.0);
      json light = {{"type", "point"},
                    {"position", triple(p)},
                    {"intensity", triple(e.get_color_or("intensity", dvec3(1.0), kNonNegative))}};
      add_light(std::move(light), element);
    } else if (type == "directional") {
      const auto direction = e.get_vector("direction");
      const auto to_world = e.get_transform("to_world");
      if (direction && to_world) e.fail("give direction or to_world, not both");
      const dvec3 d = direction  ? *direction
                      : to_world ? glm::dmat3(*to_world) * dvec3(0, 0, 1)
                                 : dvec3(0, 0, 1);
      json light = {{"type", "directional"},
                    {"direction", triple(d)},
                    {"irradiance", triple(e.get_color_or("irradiance", dvec3(1.0), kNonNegative))}};
      add_light(std::move(light), element);
    } else if (type == "constant") {
      if (background_)
        e.fail(fmt::format("a second constant emitter (the first is at {}): give one",
                           background_->location.describe()));
      background_ = &element;
      scene_["background"] = triple(e.get_color_or("radiance", dvec3(1.0), kNonNegative));
      origins_.emplace_back("background", &element);
    } else if (type == "area") {
      e.fail("an area emitter must be inside the <shape> that emits");
    } else {
      e.fail(
          "unsupported emitter type; supported: 'area' (inside a shape), 'point', "
          "'directional', 'constant'");
    }
    e.finish();
  }

  void add_light(json light, const XmlElement& element) {
    origins_.emplace_back(json_index_path("lights", scene_["lights"].size()), &element);
    scene_["lights"].push_back(std::move(light));
  }

  const XmlElement& root_;
  MitsubaIdTable ids_;
  fs::path file_;
  json scene_;
  std::vector<std::string> warnings_;
  std::vector<std::pair<std::string, const XmlElement*>> origins_;  // JSON path → element
  std::map<const XmlElement*, std::string> group_elements_;         // shapegroup → prototype name
  std::map<const XmlElement*, std::string> material_names_;
  const XmlElement* background_ = nullptr;
  std::set<std::string> one_sided_materials_;  // diffuse or conductor not in 'twosided'
  size_t one_sided_shapes_ = 0;
};

Scene build_mapped_scene(const XmlElement& root, const fs::path& file) {
  MitsubaSceneMapper mapper(root, file);
  const json document = mapper.map();
  Scene scene;
  try {
    scene = build_scene(document, file);
  } catch (const InputError& e) {
    const XmlElement* origin = e.file() == file.string() ? mapper.origin_of(e.where()) : nullptr;
    if (!origin) throw;
    throw InputError(origin->location.file, origin->location.position.describe(),
                     fmt::format("{}: {} (checked as gibench scene key {})", origin->describe(),
                                 e.detail(), e.where()));
  }
  // The JSON loader's warnings name a JSON path ("shapes[2].triangles: skipped ..."): say
  // which XML element it is.
  for (std::string& w : scene.load_report.warnings) {
    const size_t colon = w.find(": ");
    if (colon == std::string::npos) continue;
    const std::string path = w.substr(0, colon);
    if (const XmlElement* origin = mapper.origin_of(path))
      w = fmt::format("{}: {}: {} (gibench scene key {})", origin->location.describe(),
                      origin->describe(), w.substr(colon + 2), path);
  }
  for (const std::string& w : mapper.warnings()) scene.load_report.warnings.push_back(w);
  return scene;
}

}  // namespace

Scene load_mitsuba_xml_scene(const fs::path& file) {
  return build_mapped_scene(read_mitsuba_document(file), file);
}

Scene parse_mitsuba_xml_scene(std::string_view xml_text, const fs::path& file) {
  return build_mapped_scene(parse_mitsuba_document(xml_text, file), file);
}

}  // namespace gibench
