// The camera against the lecture's formulas, corner pixels first.
#include <gtest/gtest.h>

#include "common/camera.h"

namespace gibench {
namespace {

// The lecture's construction, written out independently of Camera.
vec3 lecture_pixel_point(const CameraDesc& d, int i, int j) {
  const vec3 w = glm::normalize(d.direction);
  const vec3 u = glm::normalize(glm::cross(w, d.up));
  const vec3 v = glm::cross(u, w);
  const vec3 o = d.position + d.image_distance * w + d.left * u + d.top * v;
  const float du = (d.right - d.left) / static_cast<float>(d.width);
  const float dv = (d.top - d.bottom) / static_cast<float>(d.height);
  return o + (static_cast<float>(i) + 0.5f) * du * u - (static_cast<float>(j) + 0.5f) * dv * v;
}

CameraDesc asymmetric_camera() {
  CameraDesc d;
  d.position = vec3(1.0f, 2.0f, 3.0f);
  d.direction = vec3(0.2f, -0.1f, 1.0f);
  d.up = vec3(0.0f, 1.0f, 0.1f);  // not perpendicular to w: Camera must orthogonalise
  d.image_distance = 2.0f;
  d.left = -1.5f;
  d.right = 0.5f;  // off-centre frustum
  d.top = 0.75f;
  d.bottom = -1.25f;
  d.width = 40;
  d.height = 30;
  return d;
}

TEST(Camera, CornerPixelsMatchLectureFormula) {
  const CameraDesc d = asymmetric_camera();
  const Camera camera(d);
  const int corners[4][2] = {
      {0, 0}, {d.width - 1, 0}, {0, d.height - 1}, {d.width - 1, d.height - 1}};
  for (const auto& c : corners) {
    const vec3 expected = lecture_pixel_point(d, c[0], c[1]);
    const vec3 p =
        camera.image_plane_point(static_cast<float>(c[0]) + 0.5f, static_cast<float>(c[1]) + 0.5f);
    EXPECT_NEAR(glm::length(p - expected), 0.0f, 1e-5f) << c[0] << "," << c[1];
    // R(t) = C + t (P − C): the ray starts at C and passes through P.
    const Ray ray =
        camera.generate_ray(static_cast<float>(c[0]) + 0.5f, static_cast<float>(c[1]) + 0.5f);
    EXPECT_EQ(ray.origin, d.position);
    const vec3 to_p = glm::normalize(expected - d.position);
    EXPECT_NEAR(glm::dot(ray.direction, to_p), 1.0f, 1e-6f);
  }
}

TEST(Camera, BasisIsOrthonormalAndUIsWCrossV) {
  const Camera camera(asymmetric_camera());
  EXPECT_NEAR(glm::length(camera.u()), 1.0f, 1e-6f);
  EXPECT_NEAR(glm::length(camera.v()), 1.0f, 1e-6f);
  EXPECT_NEAR(glm::dot(camera.u(), camera.v()), 0.0f, 1e-6f);
  EXPECT_NEAR(glm::dot(camera.u(), camera.w()), 0.0f, 1e-6f);
  EXPECT_NEAR(glm::length(camera.u() - glm::cross(camera.w(), camera.v())), 0.0f, 1e-6f);
}

TEST(Camera, ImageCornersAreThePlaneExtents) {
  const CameraDesc d = asymmetric_camera();
  const Camera camera(d);
  // Continuous (0, 0) is the (l, t) corner O; (N_x, N_y) is the (r, b) corner.
  const vec3 o =
      d.position + d.image_distance * camera.w() + d.left * camera.u() + d.top * camera.v();
  const vec3 far_corner =
      d.position + d.image_distance * camera.w() + d.right * camera.u() + d.bottom * camera.v();
  EXPECT_NEAR(glm::length(camera.image_plane_point(0.0f, 0.0f) - o), 0.0f, 1e-5f);
  EXPECT_NEAR(glm::length(camera.image_plane_point(static_cast<float>(d.width),
                                                   static_cast<float>(d.height)) -
                          far_corner),
              0.0f, 1e-5f);
}

TEST(Camera, CornellViewPutsRedWallOnTheLeft) {
  // Looking along +z with +y up, u = w × v = −x: image-right is −x, so the red wall at
  // x = 552.8 appears on the left as in the photograph.
  CameraDesc d;
  d.position = vec3(278.0f, 273.0f, -800.0f);
  d.direction = vec3(0.0f, 0.0f, 1.0f);
  const Camera camera(d);
  EXPECT_NEAR(camera.u().x, -1.0f, 1e-6f);
  const Ray left = camera.generate_ray(0.5f, 32.0f);
  EXPECT_GT(left.direction.x, 0.0f);
}

}  // namespace
}  // namespace gibench
