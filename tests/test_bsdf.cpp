// Optics closed forms (docs/testing.md, "Optics closed forms") and the BSDF sampling weights.
#include <gtest/gtest.h>

#include "chi2.h"
#include "common/bsdf.h"
#include "common/rng.h"
#include "scene_builders.h"

namespace gibench {
namespace {

TEST(Fresnel, NormalIncidenceAndLimits) {
  // ((n − 1)/(n + 1))² = 0.04 for n = 1.5, from either side.
  EXPECT_NEAR(fresnel_dielectric(1.0f, 1.5f), 0.04f, 1e-6f);
  EXPECT_NEAR(fresnel_dielectric(-1.0f, 1.5f), 0.04f, 1e-6f);
  EXPECT_NEAR(fresnel_dielectric(1e-7f, 1.5f), 1.0f, 1e-5f);  // grazing: all reflected
  EXPECT_FLOAT_EQ(fresnel_dielectric(0.6f, 1.0f), 0.0f);      // index-matched: none
}

TEST(Fresnel, TotalInternalReflectionStartsAtTheCriticalAngle) {
  // Inside glass (eta = 1/1.5 from glass to air) the critical angle is asin(1/1.5) = 41.81°.
  const float critical = std::asin(1.0f / 1.5f);
  EXPECT_NEAR(glm::degrees(critical), 41.81f, 0.01f);
  const float eta = 1.0f / 1.5f;
  EXPECT_LT(fresnel_dielectric(std::cos(critical - 1e-3f), eta), 1.0f);
  EXPECT_EQ(fresnel_dielectric(std::cos(critical + 1e-3f), eta), 1.0f);
  vec3 wt;
  const vec3 n(0, 0, 1);
  auto direction = [](float theta) { return vec3(std::sin(theta), 0.0f, std::cos(theta)); };
  EXPECT_TRUE(refract(direction(critical - 1e-3f), n, eta, wt));
  EXPECT_FALSE(refract(direction(critical + 1e-3f), n, eta, wt));
}

TEST(Refraction, SnellsLaw) {
  const vec3 n(0, 0, 1);
  for (float degrees : {0.0f, 10.0f, 30.0f, 60.0f, 89.0f}) {
    const float theta = glm::radians(degrees);
    const vec3 wo(std::sin(theta), 0.0f, std::cos(theta));
    vec3 wt;
    ASSERT_TRUE(refract(wo, n, 1.5f, wt));
    EXPECT_NEAR(glm::length(wt), 1.0f, 1e-6f);
    // n_i sinθ_i = n_t sinθ_t, transmitted on the far side, in the plane of incidence
    // (opposite tangential direction since wo points away from the surface).
    const float sin_t = std::sqrt(wt.x * wt.x + wt.y * wt.y);
    EXPECT_NEAR(1.0f * std::sin(theta), 1.5f * sin_t, 1e-5f) << degrees;
    EXPECT_LT(wt.z, 0.0f);
    EXPECT_LE(wt.x, 0.0f);
  }
}

TEST(Refraction, GlassSlabShiftsRaysParallel) {
  // Through a slab of thickness h and index n: the exit ray is parallel to the entry ray,
  // displaced sideways by h·sin(θ − θ_t)/cos θ_t.
  const float h = 2.0f, ior = 1.5f, theta = glm::radians(35.0f);
  const vec3 n(0, 0, 1);
  const vec3 d(std::sin(theta), 0.0f, -std::cos(theta));  // travelling down into the slab
  vec3 inside, outside;
  ASSERT_TRUE(refract(-d, n, ior, inside));
  // Bottom face: leaving glass into air, normal on the glass side is +z again.
  ASSERT_TRUE(refract(-inside, n, 1.0f / ior, outside));
  EXPECT_NEAR(glm::length(outside - d), 0.0f, 1e-5f);
  const float theta_t = std::asin(std::sin(theta) / ior);
  const vec3 entry(0.0f), exit = entry + inside * (h / -inside.z);
  // Sideways distance between the line through exit along d and the original line.
  const vec3 offset = exit - entry;
  const float displacement = glm::length(offset - glm::dot(offset, d) * d);
  EXPECT_NEAR(displacement, h * std::sin(theta - theta_t) / std::cos(theta_t), 1e-5f);
}

TEST(Mirror, ReflectsAboutTheNormal) {
  const vec3 d = glm::normalize(vec3(1.0f, -2.0f, 0.5f));
  const vec3 n(0, 1, 0);
  // r = d − 2(d·n)n, with wo = −d.
  const vec3 r = reflect(-d, n);
  EXPECT_NEAR(glm::length(r - (d - 2.0f * glm::dot(d, n) * n)), 0.0f, 1e-6f);
}

SurfaceHit hit_with(const Material& m, vec3 normal) {
  SurfaceHit hit;
  hit.material = &m;
  hit.geometric_normal = normal;
  hit.shading_normal = normal;
  return hit;
}

TEST(Bsdf, DiffuseWeightIsAlbedoAndPdfMatchesEvaluate) {
  Material m;
  m.kind = MaterialKind::Diffuse;
  m.albedo = Color(0.3f, 0.6f, 0.9f);
  const vec3 n = glm::normalize(vec3(0.2f, 1.0f, -0.1f));
  const SurfaceHit hit = hit_with(m, n);
  const vec3 wo = glm::normalize(vec3(0.5f, 0.5f, 0.0f));
  for (uint64_t i = 0; i < 1000; ++i) {
    Sampler sampler(3, i, 0);
    BsdfSample s;
    const float u_lobe = sampler.next_1d();
    if (!bsdf_sample(hit, wo, u_lobe, sampler.next_2d(), s)) continue;
    EXPECT_GT(glm::dot(s.wi, n), 0.0f);
    const Color f = bsdf_evaluate(hit, wo, s.wi);
    const float pdf = bsdf_pdf(hit, wo, s.wi);
    EXPECT_NEAR(pdf, s.pdf, 1e-4f * s.pdf);
    const Color weight = f * glm::dot(s.wi, n) / pdf;
    EXPECT_NEAR(glm::length(weight - s.weight), 0.0f, 1e-4f);
  }
  // Two-sided: seen from below, it reflects below.
  BsdfSample below;
  ASSERT_TRUE(bsdf_sample(hit, -wo, 0.5f, vec2(0.3f, 0.7f), below));
  EXPECT_LT(glm::dot(below.wi, n), 0.0f);
  // No transmission through a diffuse surface.
  EXPECT_EQ(bsdf_evaluate(hit, wo, -n), Color(0.0f));
}

TEST(BsdfChi2, DiffuseSamplingWithTiltedShadingNormal) {
  // bsdf_sample's diffuse lobe: cosine-distributed about the shading normal, with the
  // directions below the geometric surface rejected (they carry no energy).
  Material m;
  m.kind = MaterialKind::Diffuse;
  m.albedo = Color(0.8f);
  SurfaceHit hit = hit_with(m, vec3(0.0f, 0.0f, 1.0f));
  hit.shading_normal = glm::normalize(vec3(0.4f, 0.0f, 1.0f));
  const vec3 wo = glm::normalize(vec3(-0.2f, 0.3f, 1.0f));
  auto sample = [&](vec2 u) -> std::optional<vec3> {
    BsdfSample s;
    if (!bsdf_sample(hit, wo, 0.5f, u, s)) return std::nullopt;
    return s.wi;
  };
  auto pdf = [&](const vec3& wi) { return bsdf_pdf(hit, wo, wi); };
  testing::DirectionChi2Options options;
  options.pdf_is_full = false;
  const auto result = testing::chi2_test_directions(sample, pdf, options);
  EXPECT_TRUE(result.passes(0.01)) << result.summary();
  // Mutation: the same samples judged against a pdf about the geometric normal fail.
  SurfaceHit flat = hit;
  flat.shading_normal = flat.geometric_normal;
  auto wrong_pdf = [&](const vec3& wi) { return bsdf_pdf(flat, wo, wi); };
  EXPECT_FALSE(testing::chi2_test_directions(sample, wrong_pdf, options).passes(0.01));
}

TEST(Bsdf, DielectricPicksLobesByFresnelAndConservesEnergy) {
  Material m;
  m.kind = MaterialKind::Dielectric;
  m.ior = 1.5f;
  const vec3 n(0, 0, 1);
  const SurfaceHit hit = hit_with(m, n);
  const vec3 wo = glm::normalize(vec3(0.6f, 0.0f, 0.8f));
  const float f = fresnel_dielectric(0.8f, 1.5f);
  BsdfSample reflection, transmission;
  ASSERT_TRUE(bsdf_sample(hit, wo, 0.5f * f, vec2(0.5f), reflection));
  ASSERT_TRUE(bsdf_sample(hit, wo, 0.5f * (1.0f + f), vec2(0.5f), transmission));
  EXPECT_GT(reflection.wi.z, 0.0f);
  EXPECT_LT(transmission.wi.z, 0.0f);
  EXPECT_FLOAT_EQ(reflection.pdf, f);
  EXPECT_FLOAT_EQ(transmission.pdf, 1.0f - f);
  EXPECT_EQ(reflection.weight, Color(1.0f));
  // Entering glass the radiance weight is 1/η²; leaving it, η².
  EXPECT_NEAR(transmission.weight.x, 1.0f / 2.25f, 1e-6f);
  BsdfSample leaving;
  // A path inside the glass meeting the surface from below: wo points back into the glass.
  const vec3 inside = transmission.wi;
  ASSERT_TRUE(bsdf_sample(hit, inside, 0.999999f, vec2(0.5f), leaving));
  EXPECT_GT(leaving.wi.z, 0.0f);
  EXPECT_NEAR(leaving.weight.x, 2.25f, 1e-5f);
}

}  // namespace
}  // namespace gibench
