#include "harness/closed_form_reference.h"

#include <fmt/format.h>

#include "common/input_error.h"
#include "common/json_reader.h"

namespace gibench {

ClosedFormImage white_furnace_closed_form(const Scene& scene, const std::filesystem::path& file) {
  auto refuse = [&](const std::string& where, const std::string& condition) {
    throw InputError(file.string(), where,
                     "no closed form (--closed-form knows the white furnace only): " + condition);
  };
  if (!scene.instances.empty())
    refuse("instances", fmt::format("the scene has {} instances; the furnace is exactly one sphere",
                                    scene.instances.size()));
  if (scene.shapes.size() != 1)
    refuse("shapes", fmt::format("the scene has {} shapes; the furnace is exactly one sphere",
                                 scene.shapes.size()));
  const Shape& shape = scene.shapes[0];
  if (shape.kind != ShapeKind::Sphere)
    refuse(shape.json_path, "the shape is not an analytic sphere");
  const Material& material = scene.materials.at(shape.material);
  const std::string material_path = json_child_path("materials", material.name);
  if (material.kind != MaterialKind::Diffuse)
    refuse(material_path, "the sphere's material '" + material.name + "' is not diffuse");
  for (int c = 0; c < 3; ++c)
    if (!(material.albedo[c] >= 0.0f && material.albedo[c] < 1.0f))
      refuse(json_child_path(material_path, "albedo"),
             fmt::format("albedo channel {} is {:g}; L = Le / (1 - rho) needs 0 <= rho < 1", c,
                         material.albedo[c]));
  if (!shape.two_sided_emission)
    refuse(json_child_path(shape.json_path, "two_sided_emission"),
           "the sphere emits outward only; the furnace emits on both sides "
           "(\"two_sided_emission\": true)");
  const double distance = glm::length(dvec3(scene.camera.position) - dvec3(shape.sphere.center));
  if (!(distance < static_cast<double>(shape.sphere.radius)))
    refuse("camera.position",
           fmt::format("the camera is {:g} from the sphere's centre, not strictly inside its "
                       "radius {:g}",
                       distance, shape.sphere.radius));
  if (!scene.point_lights.empty() || !scene.directional_lights.empty())
    refuse("lights", fmt::format("the scene has {} point and {} directional lights; the furnace "
                                 "is lit by the sphere's emission alone",
                                 scene.point_lights.size(), scene.directional_lights.size()));

  ClosedFormImage image;
  image.name = "white_furnace";
  image.formula = "L = Le / (1 - rho)";
  for (int c = 0; c < 3; ++c) {
    image.albedo[c] = static_cast<double>(material.albedo[c]);
    image.emission[c] = static_cast<double>(shape.emission[c]);
    image.radiance[c] = image.emission[c] / (1.0 - image.albedo[c]);
  }
  return image;
}

}  // namespace gibench
