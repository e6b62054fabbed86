#include "common/scene_extent.h"

#include <fmt/format.h>

#include "common/input_error.h"
#include "common/render_frame.h"

namespace gibench {

namespace {

// The bounds in double (render_frame.h's box): the corners of a float shape are exact there.
WorldBounds shape_bounds(const Shape& shape) {
  WorldBounds box;
  if (shape.kind == ShapeKind::Sphere) {
    box.add(dvec3(shape.sphere.center), shape.sphere.radius);
  } else if (shape.kind == ShapeKind::Torus) {
    box.add(dvec3(shape.torus.center),
            double(shape.torus.major_radius) + double(shape.torus.minor_radius));
  } else {
    for (const vec3& p : shape.mesh.positions) box.add(dvec3(p));
  }
  return box;
}

// The largest |coordinate| of the box's corners after `to_world` (affine).
float farthest_coordinate(const WorldBounds& box, const mat4& to_world) {
  float farthest = 0.0f;
  for (int corner = 0; corner < 8; ++corner) {
    const vec3 p(dvec3((corner & 1) ? box.upper.x : box.lower.x,
                       (corner & 2) ? box.upper.y : box.lower.y,
                       (corner & 4) ? box.upper.z : box.lower.z));
    farthest = std::max(farthest, max_component(glm::abs(vec3(to_world * vec4(p, 1.0f)))));
  }
  return farthest;
}

// `origin`: what the render frame is centred on (common/render_frame.h).
void refuse_if_far(float coordinate, const std::string& file, const std::string& where,
                   const std::string& what, const char* origin) {
  if (!(coordinate <= kMaxSceneCoordinate))
    throw InputError(file, where,
                     fmt::format("{} reaches {:.3g} from {}; gibench refuses coordinates "
                                 "beyond {:.0e} of the frame it renders in because Embree 3 "
                                 "reports false hits from about 1e11 on: move it nearer",
                                 what, coordinate, origin, kMaxSceneCoordinate));
}

}  // namespace

void check_scene_extent(const Scene& scene, const std::string& file) {
  const char* origin = scene.world_origin == dvec3(0.0) ? "the origin" : "the camera";
  const auto refuse = [&](float coordinate, const std::string& where, const std::string& what) {
    refuse_if_far(coordinate, file, where, what, origin);
  };
  refuse(max_component(glm::abs(scene.camera.position)), "camera.position", "the camera");
  for (const Shape& shape : scene.shapes) {
    const WorldBounds box = shape_bounds(shape);
    if (!box.empty()) refuse(farthest_coordinate(box, mat4(1.0f)), shape.json_path, "this shape");
  }
  for (const Instance& instance : scene.instances) {
    for (const Shape& shape : scene.prototypes[instance.prototype].shapes) {
      const WorldBounds box = shape_bounds(shape);
      if (!box.empty())
        refuse(farthest_coordinate(box, instance.object_to_world), instance.json_path,
               "the placed " + shape.json_path);
    }
  }
  for (size_t i = 0; i < scene.point_lights.size(); ++i)
    refuse(max_component(glm::abs(scene.point_lights[i].position)), "lights",
           "point light " + std::to_string(i + 1));
}

}  // namespace gibench
