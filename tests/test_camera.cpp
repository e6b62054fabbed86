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

// Light tracing's view of the camera (camera.h): raster_position inverts generate_ray, and
// p(ω) integrates to 1 over the image's solid angle.
TEST(Camera, RasterPositionInvertsGenerateRay) {
  const Camera camera(asymmetric_camera());
  for (const vec2 raster : {vec2(0.25f, 0.75f), vec2(39.5f, 0.1f), vec2(17.3f, 29.9f)}) {
    const Ray ray = camera.generate_ray(raster.x, raster.y);
    vec2 back;
    ASSERT_TRUE(camera.raster_position(ray.origin + 7.0f * ray.direction, back));
    EXPECT_NEAR(back.x, raster.x, 1e-4f);
    EXPECT_NEAR(back.y, raster.y, 1e-4f);
  }
  vec2 unused;
  const Ray outside = camera.generate_ray(-0.5f, 3.0f);
  EXPECT_FALSE(camera.raster_position(outside.origin + outside.direction, unused));
  EXPECT_FALSE(camera.raster_position(camera.position() - camera.w(), unused));
}

TEST(Camera, DirectionPdfIntegratesToOneOverTheImage) {
  // Midpoint rule over the image plane at distance 1: dω = cos³θ dA (pbrt-v4 §5.4.1), so
  // ∫ p dω = Σ p(ω) cos³θ ΔA, which must be 1 (A ΔA-sized cells).
  const CameraDesc d = asymmetric_camera();
  const Camera camera(d);
  const int n = 200;
  double integral = 0.0;
  const double cell = static_cast<double>(camera.image_area_at_unit_distance()) / (n * n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const vec3 dir =
          camera.generate_ray((i + 0.5f) * d.width / n, (j + 0.5f) * d.height / n).direction;
      const double c = glm::dot(dir, camera.w());
      integral += camera.direction_pdf(dir) * c * c * c * cell;
    }
  }
  EXPECT_NEAR(integral, 1.0, 1e-4);
  // The importance is p / cos θ.
  const vec3 centre = camera.generate_ray(20.0f, 15.0f).direction;
  EXPECT_FLOAT_EQ(camera.importance(centre) * glm::dot(centre, camera.w()),
                  camera.direction_pdf(centre));
}

}  // namespace
}  // namespace gibench
