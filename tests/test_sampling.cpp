// χ² goodness-of-fit tests of every warp in common/sampling.h (docs/testing.md, "χ² tests of
// sampling routines"), their behaviour at the edges of the unit square, and mutation checks
// showing that each test rejects a sampler or pdf that is slightly wrong.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "common/math.h"
#include "common/sampling.h"
#include "common/standard_normal.h"
#include "common/statistics.h"
#include "tests/chi2.h"

namespace gibench {
namespace {

using testing::Chi2Result;
using testing::DirectionChi2Options;
using testing::PointChi2Options;

// χ² tests in this file that must pass; the Šidák correction keeps the chance that any of
// them fails by bad luck at 1%. Update it when adding or removing one.
constexpr size_t kChi2TestCount = 11;
const double kAlpha = stats::sidak_alpha(0.01, kChi2TestCount);

// Prints the outcome so a CI log shows how close each test came to its threshold.
void report(const std::string& name, const Chi2Result& result) {
  std::printf("[ chi2     ] %s: %s\n", name.c_str(), result.summary().c_str());
}

void expect_passes(const std::string& name, const Chi2Result& result) {
  report(name, result);
  EXPECT_TRUE(result.passes(kAlpha)) << name << " (alpha " << kAlpha << "): " << result.summary();
  // A full pdf integrates to 1; the harness only fails hard outside [0.9, 1.1].
  if (result.pdf_is_full) {
    EXPECT_NEAR(result.pdf_integral, 1.0, 1e-4) << name;
  }
}

// A mutation must be rejected by the χ² statistic itself, not by a hard failure, to show the
// statistic has the power to see the mistake.
void expect_rejected_by_statistic(const std::string& name, const Chi2Result& result) {
  report(name, result);
  EXPECT_FALSE(result.has_hard_failure()) << name << ": " << result.summary();
  EXPECT_LT(result.p_value, kAlpha) << name << ": " << result.summary();
  EXPECT_FALSE(result.passes(kAlpha)) << name << ": " << result.summary();
}

float cosine_hemisphere_pdf_of(const vec3& w) {
  return w.z > 0.0f ? sampling::cosine_hemisphere_pdf(w.z) : 0.0f;
}

float uniform_hemisphere_pdf_of(const vec3& w) {
  return w.z > 0.0f ? 1.0f / kTwoPi : 0.0f;
}

// The cone's pdf as a function of direction: the constant inside the cap, 0 outside.
auto cone_pdf(float cos_theta_max) {
  return [cos_theta_max](const vec3& w) {
    return w.z >= cos_theta_max ? sampling::uniform_cone_pdf(cos_theta_max) : 0.0f;
  };
}

// A cone test with the histogram's cosθ range on the cap, so the cap's rim lies on a bin
// edge and all 101 cosθ bins resolve the cap.
DirectionChi2Options cap_histogram(float cos_theta_max, uint64_t seed) {
  DirectionChi2Options options;
  options.seed = seed;
  options.cos_theta_lower = cos_theta_max;
  return options;
}

// The triangle used for barycentric sampling: generic (no edge parallel to an axis or to a
// bin diagonal) so its edges cut cells at arbitrary places.
const vec2 kTriangleA(0.1f, 0.2f);
const vec2 kTriangleB(0.9f, 0.35f);
const vec2 kTriangleC(0.3f, 0.95f);

float cross2(const vec2& a, const vec2& b) {
  return a.x * b.y - a.y * b.x;
}
const float kTriangleArea = 0.5f * cross2(kTriangleB - kTriangleA, kTriangleC - kTriangleA);

vec2 triangle_point(const vec3& barycentrics) {
  return barycentrics.x * kTriangleA + barycentrics.y * kTriangleB + barycentrics.z * kTriangleC;
}

float triangle_pdf(const vec2& p) {
  // Edge functions normalised by twice the area are the barycentrics of p; the slack admits
  // points rounded just outside an edge.
  constexpr float kSlack = 1e-6f;
  const float inv_double_area = 1.0f / (2.0f * kTriangleArea);
  const float b0 = cross2(kTriangleB - p, kTriangleC - p) * inv_double_area;
  const float b1 = cross2(kTriangleC - p, kTriangleA - p) * inv_double_area;
  const float b2 = cross2(kTriangleA - p, kTriangleB - p) * inv_double_area;
  return b0 >= -kSlack && b1 >= -kSlack && b2 >= -kSlack ? 1.0f / kTriangleArea : 0.0f;
}

PointChi2Options unit_square_histogram(uint64_t seed) {
  PointChi2Options options;
  options.seed = seed;
  options.lower = vec2(0.0f);
  options.upper = vec2(1.0f);
  return options;
}

float unit_disk_pdf(const vec2& p) {
  // The slack admits rim points whose rounded radius is a hair above 1.
  return p.x * p.x + p.y * p.y <= 1.0f + 1e-6f ? kInvPi : 0.0f;
}

PointChi2Options disk_histogram(uint64_t seed) {
  PointChi2Options options;
  options.seed = seed;
  options.lower = vec2(-1.0f);
  options.upper = vec2(1.0f);
  return options;
}

// ---------------------------------------------------------------------------------------
// χ² tests that must pass.

TEST(SamplingChi2, CosineHemisphere) {
  DirectionChi2Options options;
  options.seed = 11;
  expect_passes("cosine_hemisphere",
                testing::chi2_test_directions(
                    [](vec2 u) { return std::optional(sampling::cosine_hemisphere(u)); },
                    cosine_hemisphere_pdf_of, options));
}

TEST(SamplingChi2, UniformSphere) {
  DirectionChi2Options options;
  options.seed = 12;
  expect_passes("uniform_sphere",
                testing::chi2_test_directions(
                    [](vec2 u) { return std::optional(sampling::uniform_sphere(u)); },
                    [](const vec3&) { return sampling::uniform_sphere_pdf(); }, options));
}

TEST(SamplingChi2, UniformConeOnItsCap) {
  uint64_t seed = 13;
  for (const float cos_theta_max : {0.3f, 0.9f, 0.999f}) {
    const std::string name = "uniform_cone(" + std::to_string(cos_theta_max) + ")";
    SCOPED_TRACE(name);
    expect_passes(name, testing::chi2_test_directions(
                            [cos_theta_max](vec2 u) {
                              return std::optional(sampling::uniform_cone(u, cos_theta_max));
                            },
                            cone_pdf(cos_theta_max), cap_histogram(cos_theta_max, seed++)));
  }
}

// The whole-sphere histogram puts the rim at cosθ = 0.9 inside a cell (bin 95 spans
// [0.881, 0.901]): this checks that the adaptive integration gets the expected counts of cut
// cells right, which light-sampling tests with arbitrary pdf boundaries depend on.
TEST(SamplingChi2, UniformConeWithRimInsideCells) {
  DirectionChi2Options options;
  options.seed = 16;
  expect_passes("uniform_cone(0.9), whole-sphere histogram",
                testing::chi2_test_directions(
                    [](vec2 u) { return std::optional(sampling::uniform_cone(u, 0.9f)); },
                    cone_pdf(0.9f), options));
}

// A cone about a tilted axis, histogrammed about that axis, as a sphere light's cone is.
TEST(SamplingChi2, UniformConeAboutTiltedAxis) {
  const vec3 axis = glm::normalize(vec3(1.0f, 2.0f, 3.0f));
  const Frame frame(axis);
  constexpr float kCosThetaMax = 0.9f;
  // Rotation rounds cosθ by ~1e-7; the pdf and the histogram admit the same sliver.
  constexpr float kSlack = 1e-6f;
  DirectionChi2Options options;
  options.seed = 17;
  options.pole = axis;
  options.cos_theta_lower = kCosThetaMax - kSlack;
  expect_passes("uniform_cone(0.9) about (1,2,3)",
                testing::chi2_test_directions(
                    [&](vec2 u) {
                      return std::optional(frame.to_world(sampling::uniform_cone(u, kCosThetaMax)));
                    },
                    [&](const vec3& w) {
                      return glm::dot(w, axis) >= kCosThetaMax - kSlack
                                 ? sampling::uniform_cone_pdf(kCosThetaMax)
                                 : 0.0f;
                    },
                    options));
}

// A cap of half-angle 0.08° (cos θmax = 1 - 2^-20), as a distant sphere light subtends. Float
// cosθ near 1 has only 16 values across such a cap, so the test looks at the directions'
// (x, y) instead, scaled by sin θmax onto the unit disk, where float keeps full precision.
// Projected orthographically (dA = cosθ dω), the cap's density over that disk is
// (1 + cos θmax) / (2π cosθ), with cosθ = √(1 - sin²θmax r²); it integrates to 1.
constexpr float kTinyCapCos = 1.0f - 0x1p-20f;

double tiny_cap_sin_theta_max() {
  const double cos_theta_max = kTinyCapCos;
  return std::sqrt((1.0 - cos_theta_max) * (1.0 + cos_theta_max));
}

float tiny_cap_projected_pdf(const vec2& p) {
  const double radius_squared = static_cast<double>(p.x) * p.x + static_cast<double>(p.y) * p.y;
  if (radius_squared > 1.0 + 1e-5) return 0.0f;
  const double sin_max = tiny_cap_sin_theta_max();
  const double cos_theta = std::sqrt(std::max(0.0, 1.0 - sin_max * sin_max * radius_squared));
  return static_cast<float>((1.0 + static_cast<double>(kTinyCapCos)) /
                            (2.0 * std::numbers::pi * cos_theta));
}

PointChi2Options tiny_cap_histogram(uint64_t seed) {
  PointChi2Options options;
  options.seed = seed;
  // A margin for rim samples rounded past radius 1.
  options.lower = vec2(-1.001f);
  options.upper = vec2(1.001f);
  return options;
}

std::optional<vec2> project_tiny_cap(const vec3& w) {
  const float sin_max = static_cast<float>(tiny_cap_sin_theta_max());
  return vec2(w.x, w.y) / sin_max;
}

TEST(SamplingChi2, UniformConeTinyCap) {
  expect_passes("uniform_cone(1 - 2^-20), projected",
                testing::chi2_test_points_2d(
                    [](vec2 u) { return project_tiny_cap(sampling::uniform_cone(u, kTinyCapCos)); },
                    tiny_cap_projected_pdf, tiny_cap_histogram(18)));
}

TEST(SamplingChi2, ConcentricDisk) {
  expect_passes("uniform_disk_concentric",
                testing::chi2_test_points_2d(
                    [](vec2 u) { return std::optional(sampling::uniform_disk_concentric(u)); },
                    unit_disk_pdf, disk_histogram(19)));
}

TEST(SamplingChi2, TriangleBarycentrics) {
  expect_passes(
      "uniform_triangle_barycentrics",
      testing::chi2_test_points_2d(
          [](vec2 u) {
            return std::optional(triangle_point(sampling::uniform_triangle_barycentrics(u)));
          },
          triangle_pdf, unit_square_histogram(20)));
}

// A sampler that rejects half its variates: the χ² includes the rejected samples as one more
// cell, expected n(1 - ∫pdf), so a pdf that is not full is tested for its rejection rate.
std::optional<vec3> half_rejecting_sphere(vec2 u) {
  if (u.x < 0.5f) return std::nullopt;
  return sampling::uniform_sphere(vec2(2.0f * u.x - 1.0f, u.y));
}

TEST(SamplingChi2, RejectingSamplerWithPartialPdf) {
  DirectionChi2Options options;
  options.seed = 21;
  options.pdf_is_full = false;
  expect_passes("uniform_sphere rejecting half",
                testing::chi2_test_directions(
                    half_rejecting_sphere,
                    [](const vec3&) { return 0.5f * sampling::uniform_sphere_pdf(); }, options));
}

// ---------------------------------------------------------------------------------------
// Mutation checks: each χ² test above must reject a slightly wrong sampler or pdf.

TEST(SamplingChi2Mutation, CosineSamplerAgainstUniformHemispherePdf) {
  DirectionChi2Options options;
  options.seed = 31;
  expect_rejected_by_statistic(
      "mutation: cosine_hemisphere vs uniform hemisphere pdf",
      testing::chi2_test_directions(
          [](vec2 u) { return std::optional(sampling::cosine_hemisphere(u)); },
          uniform_hemisphere_pdf_of, options));
}

// A 10% first-moment skew, (1 + 0.1 cosθ)/(4π), still integrates to 1. At 101×202 cells and
// 1e6 samples its non-centrality (n ε²/3 ≈ 3300) is 16 standard deviations of χ²(20401).
// A 5% skew is only 4 deviations there (rejected about 85% of the time), so it is checked on
// a coarse 21×42 grid, where it is 20.
TEST(SamplingChi2Mutation, UniformSphereAgainstSkewedPdf) {
  const auto skewed_pdf = [](float skew) {
    return [skew](const vec3& w) { return (1.0f + skew * w.z) * sampling::uniform_sphere_pdf(); };
  };
  const auto sphere = [](vec2 u) { return std::optional(sampling::uniform_sphere(u)); };
  DirectionChi2Options options;
  options.seed = 32;
  expect_rejected_by_statistic("mutation: uniform_sphere vs (1 + 0.1 cos)/(4 pi)",
                               testing::chi2_test_directions(sphere, skewed_pdf(0.1f), options));
  options.cos_theta_bins = 21;
  options.phi_bins = 42;
  expect_rejected_by_statistic("mutation: uniform_sphere vs (1 + 0.05 cos)/(4 pi), 21x42",
                               testing::chi2_test_directions(sphere, skewed_pdf(0.05f), options));
}

TEST(SamplingChi2Mutation, ConeSamplerWithWrongAperture) {
  expect_rejected_by_statistic(
      "mutation: uniform_cone(0.91) vs pdf of 0.9",
      testing::chi2_test_directions(
          [](vec2 u) { return std::optional(sampling::uniform_cone(u, 0.91f)); }, cone_pdf(0.9f),
          cap_histogram(0.9f, 33)));
}

// The textbook formula sinθ = √(1 - cos²θ) in float, which the tiny-cap test must reject.
vec3 naive_uniform_cone(vec2 u, float cos_theta_max) {
  const float cos_theta = 1.0f - u.x * (1.0f - cos_theta_max);
  const float sin_theta = safe_sqrt(1.0f - cos_theta * cos_theta);
  const float phi = kTwoPi * u.y;
  return vec3(sin_theta * std::cos(phi), sin_theta * std::sin(phi), cos_theta);
}

TEST(SamplingChi2Mutation, NaiveConeOnTinyCap) {
  expect_rejected_by_statistic(
      "mutation: naive cone(1 - 2^-20), projected",
      testing::chi2_test_points_2d(
          [](vec2 u) { return project_tiny_cap(naive_uniform_cone(u, kTinyCapCos)); },
          tiny_cap_projected_pdf, tiny_cap_histogram(34)));
}

// Polar disk sampling with r = u instead of r = √u crowds the centre.
TEST(SamplingChi2Mutation, DiskWithoutSquareRoot) {
  expect_rejected_by_statistic("mutation: polar disk with r = u",
                               testing::chi2_test_points_2d(
                                   [](vec2 u) {
                                     const float phi = kTwoPi * u.y;
                                     return std::optional(u.x * vec2(std::cos(phi), std::sin(phi)));
                                   },
                                   unit_disk_pdf, disk_histogram(35)));
}

// Osada's map without its square root crowds vertex A.
TEST(SamplingChi2Mutation, TriangleWithoutSquareRoot) {
  expect_rejected_by_statistic(
      "mutation: triangle barycentrics without sqrt",
      testing::chi2_test_points_2d(
          [](vec2 u) {
            return std::optional(triangle_point(vec3(1.0f - u.x, u.x * (1.0f - u.y), u.x * u.y)));
          },
          triangle_pdf, unit_square_histogram(36)));
}

TEST(SamplingChi2Mutation, RejectionRateDisagreesWithPdf) {
  DirectionChi2Options options;
  options.seed = 37;
  options.pdf_is_full = false;
  // Accepts 50% but claims 55%. Pearson's statistic sees this mostly in the rejection cell,
  // (0.05 n)²/(0.45 n) ≈ 5600: the accepted cells' noise term shrinks by O/E as their shift
  // grows, so a claim of 52% would be only 3-4 standard deviations out.
  expect_rejected_by_statistic(
      "mutation: sampler rejecting half vs pdf claiming 55%",
      testing::chi2_test_directions(
          half_rejecting_sphere, [](const vec3&) { return 0.55f * sampling::uniform_sphere_pdf(); },
          options));
}

// ---------------------------------------------------------------------------------------
// The harness's hard failures, each provoked on purpose (fewer samples: any one bad sample
// must fail the test).

DirectionChi2Options small_run(uint64_t seed) {
  DirectionChi2Options options;
  options.seed = seed;
  options.sample_count = 100'000;
  return options;
}

TEST(Chi2Harness, NanSamplesFailHard) {
  const Chi2Result result = testing::chi2_test_directions(
      [](vec2 u) {
        return std::optional(u.x < 0.001f ? vec3(std::nanf("")) : sampling::uniform_sphere(u));
      },
      [](const vec3&) { return sampling::uniform_sphere_pdf(); }, small_run(41));
  EXPECT_GT(result.count_outside_domain, 0u);
  EXPECT_TRUE(result.has_hard_failure());
  EXPECT_FALSE(result.passes(kAlpha));
}

TEST(Chi2Harness, NonUnitSamplesFailHard) {
  const Chi2Result result = testing::chi2_test_directions(
      [](vec2 u) {
        const vec3 w = sampling::uniform_sphere(u);
        return std::optional(u.x < 0.001f ? 1.01f * w : w);
      },
      [](const vec3&) { return sampling::uniform_sphere_pdf(); }, small_run(42));
  EXPECT_GT(result.count_outside_domain, 0u);
  EXPECT_FALSE(result.passes(kAlpha));
}

// A cosine sampler that lets a few directions through below the horizon puts samples where
// the pdf is zero, and at directions whose pdf is zero.
TEST(Chi2Harness, SamplesInZeroPdfCellsFailHard) {
  const Chi2Result result = testing::chi2_test_directions(
      [](vec2 u) {
        vec3 w = sampling::cosine_hemisphere(u);
        if (u.x < 0.001f) w.z = -w.z;
        return std::optional(w);
      },
      cosine_hemisphere_pdf_of, small_run(43));
  EXPECT_GT(result.count_in_zero_pdf_cells, 0u);
  EXPECT_GT(result.count_invalid_pdf_at_samples, 0u);
  EXPECT_FALSE(result.passes(kAlpha));
}

TEST(Chi2Harness, FullPdfWithWrongIntegralFailsHard) {
  const Chi2Result result = testing::chi2_test_directions(
      [](vec2 u) { return std::optional(sampling::uniform_sphere(u)); },
      [](const vec3&) { return 2.0f * sampling::uniform_sphere_pdf(); }, small_run(44));
  EXPECT_NEAR(result.pdf_integral, 2.0, 1e-4);
  EXPECT_TRUE(result.has_hard_failure());
  EXPECT_FALSE(result.passes(kAlpha));
}

TEST(Chi2Harness, NegativePdfFailsHard) {
  const Chi2Result result = testing::chi2_test_directions(
      [](vec2 u) { return std::optional(sampling::uniform_sphere(u)); },
      [](const vec3& w) { return w.z < -0.99f ? -1.0f : sampling::uniform_sphere_pdf(); },
      small_run(45));
  EXPECT_GT(result.count_invalid_pdf_values, 0u);
  EXPECT_FALSE(result.passes(kAlpha));
}

TEST(Chi2Harness, PdfMassOutsideNarrowedHistogramFailsHard) {
  // Samples stay in the cap, but the pdf claims mass below it, where the histogram does not
  // look.
  DirectionChi2Options options = small_run(46);
  options.cos_theta_lower = 0.9;
  const Chi2Result result = testing::chi2_test_directions(
      [](vec2 u) { return std::optional(sampling::uniform_cone(u, 0.9f)); }, cone_pdf(0.8f),
      options);
  EXPECT_GT(result.pdf_integral_outside_histogram, 0.4);
  EXPECT_FALSE(result.passes(kAlpha));
}

TEST(Chi2Harness, SamplesOutsideNarrowedHistogramFailHard) {
  DirectionChi2Options options = small_run(47);
  options.cos_theta_lower = 0.91;
  const Chi2Result result = testing::chi2_test_directions(
      [](vec2 u) { return std::optional(sampling::uniform_cone(u, 0.9f)); }, cone_pdf(0.91f),
      options);
  EXPECT_GT(result.count_outside_histogram, 0u);
  EXPECT_FALSE(result.passes(kAlpha));
}

// ---------------------------------------------------------------------------------------
// Edges of the unit square: u = 0 and u = 1 - 2^-24 (the largest Sampler output) in every
// combination, plus the centre, give finite in-domain samples with positive pdf.

constexpr float kEdgeValues[] = {0.0f, 0.5f, kOneMinusEpsilon};
constexpr float kUnitLengthTolerance = 1e-5f;

template <typename Check>
void for_each_edge_input(Check check) {
  for (const float x : kEdgeValues) {
    for (const float y : kEdgeValues) {
      SCOPED_TRACE("u = (" + std::to_string(x) + ", " + std::to_string(y) + ")");
      check(vec2(x, y));
    }
  }
}

TEST(SamplingEdges, ConcentricDisk) {
  for_each_edge_input([](vec2 u) {
    const vec2 p = sampling::uniform_disk_concentric(u);
    EXPECT_TRUE(std::isfinite(p.x) && std::isfinite(p.y));
    EXPECT_LE(glm::length(p), 1.0f + 1e-6f);
  });
}

TEST(SamplingEdges, CosineHemisphere) {
  for_each_edge_input([](vec2 u) {
    const vec3 w = sampling::cosine_hemisphere(u);
    EXPECT_TRUE(is_finite(w));
    EXPECT_NEAR(glm::length(w), 1.0f, kUnitLengthTolerance);
    EXPECT_GT(w.z, 0.0f);
    const float pdf = sampling::cosine_hemisphere_pdf(w.z);
    EXPECT_TRUE(std::isfinite(pdf));
    EXPECT_GT(pdf, 0.0f);
  });
}

TEST(SamplingEdges, UniformSphere) {
  for_each_edge_input([](vec2 u) {
    const vec3 w = sampling::uniform_sphere(u);
    EXPECT_TRUE(is_finite(w));
    EXPECT_NEAR(glm::length(w), 1.0f, kUnitLengthTolerance);
  });
  EXPECT_GT(sampling::uniform_sphere_pdf(), 0.0f);
}

TEST(SamplingEdges, UniformCone) {
  for (const float cos_theta_max :
       {-1.0f, -0.5f, 0.0f, 0.3f, 0.9f, 0.999f, 1.0f - 0x1p-20f, kOneMinusEpsilon}) {
    SCOPED_TRACE("cos_theta_max = " + std::to_string(cos_theta_max));
    const float pdf = sampling::uniform_cone_pdf(cos_theta_max);
    EXPECT_TRUE(std::isfinite(pdf));
    EXPECT_GT(pdf, 0.0f);
    for_each_edge_input([cos_theta_max](vec2 u) {
      const vec3 w = sampling::uniform_cone(u, cos_theta_max);
      EXPECT_TRUE(is_finite(w));
      EXPECT_NEAR(glm::length(w), 1.0f, kUnitLengthTolerance);
      EXPECT_GE(w.z, cos_theta_max);
    });
  }
}

// A zero-width cap is a delta along +z: the sampler returns +z and the density is infinite,
// never NaN.
TEST(SamplingEdges, DegenerateCone) {
  for_each_edge_input([](vec2 u) { EXPECT_EQ(sampling::uniform_cone(u, 1.0f), vec3(0, 0, 1)); });
  EXPECT_EQ(sampling::uniform_cone_pdf(1.0f), kInfinity);
}

// For a cap 2^-24 wide in cosθ, sin²θ = (1 - cosθ)(1 + cosθ) must keep its precision: it is
// uniform in u, where 1 - cos²θ in float would take only two values.
TEST(SamplingEdges, TinyConeKeepsSinePrecision) {
  const double cap_height = 1.0 - static_cast<double>(kOneMinusEpsilon);
  for (const float u0 : {0.001f, 0.1f, 0.37f, 0.5f, 0.9f, kOneMinusEpsilon}) {
    const vec3 w = sampling::uniform_cone(vec2(u0, 0.25f), kOneMinusEpsilon);
    const double sin_squared = static_cast<double>(w.x) * w.x + static_cast<double>(w.y) * w.y;
    const double one_minus_cos = u0 * cap_height;
    const double expected = one_minus_cos * (2.0 - one_minus_cos);
    EXPECT_NEAR(sin_squared / expected, 1.0, 1e-5) << "u0 = " << u0;
  }
}

TEST(SamplingEdges, TriangleBarycentrics) {
  for_each_edge_input([](vec2 u) {
    const vec3 b = sampling::uniform_triangle_barycentrics(u);
    EXPECT_TRUE(is_finite(b));
    EXPECT_GE(b.x, 0.0f);
    EXPECT_GE(b.y, 0.0f);
    EXPECT_GE(b.z, 0.0f);
    EXPECT_NEAR(b.x + b.y + b.z, 1.0f, 1e-6f);
  });
}

// ---------------------------------------------------------------------------------------
// The densities integrate to 1 over their domains (midpoint rule in cosθ, exact in φ).

TEST(SamplingPdf, CosineHemisphereIntegratesToOne) {
  constexpr int kSteps = 100'000;
  double integral = 0.0;
  for (int i = 0; i < kSteps; ++i) {
    const float cos_theta = (i + 0.5f) / kSteps;
    integral += sampling::cosine_hemisphere_pdf(cos_theta) * kTwoPi / kSteps;
  }
  EXPECT_NEAR(integral, 1.0, 1e-5);
}

TEST(SamplingPdf, UniformSphereIntegratesToOne) {
  EXPECT_NEAR(sampling::uniform_sphere_pdf() * 4.0 * std::numbers::pi, 1.0, 1e-6);
}

TEST(SamplingPdf, UniformConeIntegratesToOne) {
  for (const float cos_theta_max :
       {-1.0f, -0.5f, 0.0f, 0.3f, 0.9f, 0.999f, 1.0f - 0x1p-20f, kOneMinusEpsilon}) {
    const double solid_angle = 2.0 * std::numbers::pi * (1.0 - static_cast<double>(cos_theta_max));
    EXPECT_NEAR(sampling::uniform_cone_pdf(cos_theta_max) * solid_angle, 1.0, 1e-6)
        << "cos_theta_max = " << cos_theta_max;
  }
}

// χ² test of a sampler of N(0, 1) over bins of width 0.1 on [−5, 5] and the two tails
// beyond, expected counts from Φ (cells expecting fewer than 5 pooled into their neighbour),
// 2·10⁶ samples. The ziggurat's tail starts at r = 3.4426, so fifteen bins on each side
// test its tail method alone.
double normal_chi2_p_value(const std::function<float(Sampler&)>& sample) {
  constexpr int kBins = 100;
  constexpr double kLow = -5.0, kWidth = 0.1;
  constexpr size_t kSamples = 2'000'000;
  std::vector<double> observed(kBins + 2, 0.0);
  Sampler sampler(20261218, 0, 0);
  for (size_t n = 0; n < kSamples; ++n) {
    const double x = sample(sampler);
    if (!std::isfinite(x)) return 0.0;
    const double cell = std::floor((x - kLow) / kWidth);
    observed[cell < 0.0 ? 0 : cell >= kBins ? kBins + 1 : static_cast<size_t>(cell) + 1] += 1.0;
  }
  const auto phi = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
  std::vector<double> expected(kBins + 2);
  expected[0] = phi(kLow);
  expected[kBins + 1] = 1.0 - phi(kLow + kBins * kWidth);
  for (int b = 0; b < kBins; ++b)
    expected[static_cast<size_t>(b) + 1] = phi(kLow + (b + 1) * kWidth) - phi(kLow + b * kWidth);
  double statistic = 0.0, pooled_observed = 0.0, pooled_expected = 0.0;
  int cells = 0;
  for (size_t b = 0; b < expected.size(); ++b) {
    pooled_observed += observed[b];
    pooled_expected += expected[b] * static_cast<double>(kSamples);
    if (pooled_expected < 5.0 && b + 1 < expected.size()) continue;
    const double d = pooled_observed - pooled_expected;
    statistic += d * d / pooled_expected;
    ++cells;
    pooled_observed = pooled_expected = 0.0;
  }
  return stats::chi2_survival(statistic, cells - 1);
}

TEST(StandardNormal, ZigguratMatchesTheNormalDistribution) {
  EXPECT_GT(normal_chi2_p_value(standard_normal), 1e-4);
}

// The test fails on normals that are slightly wrong: 1 % too wide, or without the tail
// beyond the ziggurat's base (what a tail branch that redraws instead of sampling the tail
// would give). Breaking standard_normal.cpp itself was also checked by hand: the wedge test
// skipped (every wedge point kept) fails it, and so does the layer area v 1 % too small.
TEST(StandardNormalMutation, OnePercentTooWide) {
  EXPECT_LT(normal_chi2_p_value([](Sampler& s) { return 1.01f * standard_normal(s); }), 1e-4);
}
TEST(StandardNormalMutation, TailDropped) {
  EXPECT_LT(normal_chi2_p_value([](Sampler& s) {
              float x;
              do x = standard_normal(s);
              while (std::fabs(x) > 3.442619855899f);
              return x;
            }),
            1e-4);
}

}  // namespace
}  // namespace gibench
