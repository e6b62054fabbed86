// The GGX microfacet materials (common/ggx.h, common/microfacet_bsdf.h; docs/algorithms.md,
// "Material model"): the distribution's normalisation, the χ² tests of the visible-normal and
// BSDF sampling against the pdfs, the sample weight against f·|cos|/pdf, reciprocity and the
// white furnace with its single-scattering energy loss.
//
// Mutations tried by hand in the sources, each failing the tests named:
//  * Λ without its factor 1/2 (a wrong Smith G1, ggx.cpp): VisibleNormalsIntegrateToOne, all
//    three χ² tests and both furnaces.
//  * G2 := 1 (no masking-shadowing, ggx.cpp): both furnaces (flux above 1).
//  * D without its π (ggx.cpp): DistributionProjectsToUnitArea, VisibleNormalsIntegrateToOne,
//    PdfIntegratesToAtMostOne, the three χ² tests and both furnaces.
//  * The visible-normal sampler without its warp of the disk (s := 1, ggx.cpp): the three χ²
//    tests and both furnaces.
//  * The conductor pdf without the Jacobian 1/(4 ω_o·h) (microfacet_bsdf.cpp): the conductor
//    χ², SampleWeightIsFCosOverPdf and PdfIntegratesToAtMostOne (the χ² test also rejects a
//    pdf so mutated in the test itself).
//  * The conductor's sample weight F·G1 instead of F·G2/G1: SampleWeightIsFCosOverPdf and the
//    conductor furnace (quadrature against sampling).
//  * The conductor's f with G1(ω_o)² instead of G2(ω_o, ω_i): ConductorIsReciprocal,
//    SampleWeightIsFCosOverPdf and the conductor furnace.
//  * The transmission half vector with η = 1 (ω_o + ω_i, microfacet_bsdf.cpp): the dielectric
//    χ², SampleWeightIsFCosOverPdf, DielectricObeysGeneralisedReciprocity,
//    PdfIntegratesToAtMostOne and the dielectric furnace.
//  * The importance (flux) weight of transmission scaled by 1/η² like radiance: the
//    dielectric furnace (quadrature of the adjoint against sampling).
#include <gtest/gtest.h>

#include <functional>
#include <iostream>
#include <numbers>
#include <sstream>
#include <string>

#include "chi2.h"
#include "common/bsdf.h"
#include "common/ggx.h"
#include "common/microfacet_bsdf.h"
#include "common/rng.h"

namespace gibench {
namespace {

std::string text(const vec3& v) {
  std::ostringstream out;
  out << "(" << v.x << ", " << v.y << ", " << v.z << ")";
  return out.str();
}

vec3 direction_at(float theta, float phi) {
  return vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
}

// ∫ g(ω) dω over the sphere (or the upper hemisphere) by the midpoint rule in (θ, φ): θ is
// resolved finely enough for the narrowest lobe tested here (α = 0.1, about 0.1 rad wide).
double integrate_sphere(const std::function<double(const vec3&)>& g, bool upper_only = false,
                        int theta_steps = 2000, int phi_steps = 400) {
  const double theta_max = upper_only ? 0.5 * std::numbers::pi : std::numbers::pi;
  const double d_theta = theta_max / theta_steps;
  const double d_phi = 2.0 * std::numbers::pi / phi_steps;
  double sum = 0.0;
  for (int i = 0; i < theta_steps; ++i) {
    const double theta = (i + 0.5) * d_theta;
    const double ring = std::sin(theta) * d_theta * d_phi;
    for (int j = 0; j < phi_steps; ++j) {
      const double phi = (j + 0.5) * d_phi;
      sum += g(direction_at(static_cast<float>(theta), static_cast<float>(phi))) * ring;
    }
  }
  return sum;
}

Material glossy(MaterialKind kind, float alpha, Color reflectance = Color(1.0f), float ior = 1.5f) {
  Material m;
  m.kind = kind;
  m.roughness = alpha;
  m.albedo = reflectance;
  m.ior = ior;
  return m;
}

SurfaceHit hit_on(const Material& m) {
  SurfaceHit hit;
  hit.material = &m;
  hit.geometric_normal = vec3(0.0f, 0.0f, 1.0f);
  hit.shading_normal = vec3(0.0f, 0.0f, 1.0f);
  return hit;
}

TEST(Ggx, DistributionProjectsToUnitArea) {
  // ∫ D(h) cos θ_h dω_h = 1: the microfacets' projected area is the macro surface's
  // (Walter et al. 2007, eq. 4).
  for (float alpha : {0.1f, 0.4f, 1.0f}) {
    const double area =
        integrate_sphere([&](const vec3& h) { return ggx::distribution(h, alpha) * h.z; }, true);
    EXPECT_NEAR(area, 1.0, 2e-3) << "alpha " << alpha;
  }
}

TEST(Ggx, VisibleNormalsIntegrateToOne) {
  // ∫ D_ωo(h) dω_h = 1 for every ω_o holds only with the Smith G1 that belongs to D
  // (Heitz 2014, §3.2): it is the check of Λ.
  for (float alpha : {0.1f, 0.5f, 1.0f}) {
    for (float theta_o : {0.0f, 0.7f, 1.4f}) {
      const vec3 wo = direction_at(theta_o, 0.3f);
      const double total = integrate_sphere(
          [&](const vec3& h) { return ggx::visible_normal_pdf(wo, h, alpha); }, true);
      EXPECT_NEAR(total, 1.0, 3e-3) << "alpha " << alpha << " theta_o " << theta_o;
    }
  }
}

TEST(GgxChi2, VisibleNormalSamplingMatchesItsPdf) {
  const float alpha = 0.4f;
  const vec3 wo = glm::normalize(vec3(0.8f, -0.3f, 0.5f));
  auto sample = [&](vec2 u) -> std::optional<vec3> {
    return ggx::sample_visible_normal(wo, alpha, u);
  };
  auto pdf = [&](const vec3& h) { return ggx::visible_normal_pdf(wo, h, alpha); };
  testing::DirectionChi2Options options;
  options.cos_theta_lower = 0.0;
  const auto result = testing::chi2_test_directions(sample, pdf, options);
  EXPECT_TRUE(result.passes(0.01)) << result.summary();
  // Mutation: the plain D(h) cos θ_h (normals not weighted by visibility) is rejected.
  auto all_normals = [&](const vec3& h) { return ggx::distribution(h, alpha) * h.z; };
  EXPECT_FALSE(testing::chi2_test_directions(sample, all_normals, options).passes(0.01));
}

testing::Chi2Result chi2_bsdf(const SurfaceHit& hit, const vec3& wo,
                              const std::function<float(const vec3&)>& pdf, uint64_t lobe_seed) {
  // The harness hands the sampler a 2D variate; the lobe's comes from a stream of its own,
  // drawn once per sample.
  Sampler lobe_sampler(lobe_seed, 0, 0);
  auto sample = [&](vec2 u) -> std::optional<vec3> {
    BsdfSample s;
    const float u_lobe = lobe_sampler.next_1d();
    if (!bsdf_sample(hit, wo, u_lobe, u, s)) return std::nullopt;
    return s.wi;
  };
  testing::DirectionChi2Options options;
  options.pdf_is_full = false;  // directions reflected below the surface are lost
  return testing::chi2_test_directions(sample, pdf, options);
}

TEST(GlossyChi2, RoughConductorSamplingMatchesBsdfPdf) {
  for (float alpha : {0.15f, 0.6f}) {
    const Material m = glossy(MaterialKind::RoughConductor, alpha, Color(0.9f, 0.6f, 0.3f));
    const SurfaceHit hit = hit_on(m);
    const vec3 wo = glm::normalize(vec3(0.5f, 0.2f, 0.6f));
    auto pdf = [&](const vec3& wi) { return bsdf_pdf(hit, wo, wi); };
    const auto result = chi2_bsdf(hit, wo, pdf, 21);
    EXPECT_TRUE(result.passes(0.01)) << "alpha " << alpha << ": " << result.summary();
    if (alpha != 0.6f) continue;
    // Mutation: the same samples against a pdf missing the Jacobian 1/(4 ω_o·h) fail.
    auto no_jacobian = [&](const vec3& wi) {
      const vec3 h = glm::normalize(wo + wi);
      return 4.0f * glm::dot(wo, h) * bsdf_pdf(hit, wo, wi);
    };
    EXPECT_FALSE(chi2_bsdf(hit, wo, no_jacobian, 21).passes(0.01));
  }
}

TEST(GlossyChi2, RoughDielectricSamplingMatchesBsdfPdfBothWays) {
  // Entering (ω_o outside, η = 1.5) and leaving (ω_o inside, η = 1/1.5, with total internal
  // reflection beyond the critical angle), at a roughness where both lobes are broad.
  const Material m = glossy(MaterialKind::RoughDielectric, 0.35f, Color(1.0f), 1.5f);
  const SurfaceHit hit = hit_on(m);
  for (const vec3 wo :
       {glm::normalize(vec3(0.6f, 0.1f, 0.7f)), glm::normalize(vec3(-0.3f, 0.4f, -0.8f))}) {
    auto pdf = [&](const vec3& wi) { return bsdf_pdf(hit, wo, wi); };
    const auto result = chi2_bsdf(hit, wo, pdf, 22);
    EXPECT_TRUE(result.passes(0.01)) << "wo.z " << wo.z << ": " << result.summary();
  }
}

TEST(Glossy, SampleWeightIsFCosOverPdf) {
  // bsdf_sample's closed-form weight (G2/G1 times the lobe's Fresnel term, microfacet_bsdf.h)
  // against bsdf_evaluate · |cos θ_i| / bsdf_pdf, and its pdf against bsdf_pdf.
  const Material materials[] = {
      glossy(MaterialKind::RoughConductor, 0.2f, Color(0.95f, 0.64f, 0.54f)),
      glossy(MaterialKind::RoughConductor, 0.9f, Color(1.0f)),
      glossy(MaterialKind::RoughDielectric, 0.3f, Color(1.0f), 1.5f),
      glossy(MaterialKind::RoughDielectric, 0.8f, Color(1.0f), 1.33f)};
  const vec3 wos[] = {glm::normalize(vec3(0.3f, -0.2f, 0.9f)),
                      glm::normalize(vec3(0.9f, 0.1f, 0.2f)),
                      glm::normalize(vec3(-0.4f, 0.5f, -0.6f))};
  int checked = 0;
  for (const Material& m : materials) {
    const SurfaceHit hit = hit_on(m);
    for (const vec3& wo : wos) {
      for (uint64_t i = 0; i < 2000; ++i) {
        Sampler sampler(11, i, 0);
        const float u_lobe = sampler.next_1d();
        BsdfSample s;
        if (!bsdf_sample(hit, wo, u_lobe, sampler.next_2d(), s)) continue;
        ASSERT_FALSE(s.specular);
        const float pdf = bsdf_pdf(hit, wo, s.wi);
        ASSERT_NEAR(pdf, s.pdf, 2e-3f * s.pdf) << text(s.wi);
        const Color expected = bsdf_evaluate(hit, wo, s.wi) * std::fabs(s.wi.z) / pdf;
        ASSERT_NEAR(glm::length(expected - s.weight), 0.0f, 2e-3f * glm::length(s.weight) + 1e-6f)
            << "roughness " << m.roughness << " wo " << text(wo) << " wi " << text(s.wi);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 15000);
}

TEST(Glossy, ConductorIsReciprocal) {
  const Material m = glossy(MaterialKind::RoughConductor, 0.3f, Color(0.9f, 0.5f, 0.2f));
  const SurfaceHit hit = hit_on(m);
  Sampler sampler(5, 0, 0);
  for (int i = 0; i < 1000; ++i) {
    const vec3 a = direction_at(0.5f * kPi * sampler.next_1d(), kTwoPi * sampler.next_1d());
    const vec3 b = direction_at(0.5f * kPi * sampler.next_1d(), kTwoPi * sampler.next_1d());
    const Color ab = bsdf_evaluate(hit, a, b);
    const Color ba = bsdf_evaluate(hit, b, a);
    EXPECT_NEAR(glm::length(ab - ba), 0.0f, 1e-5f * glm::length(ab) + 1e-7f);
  }
}

TEST(Glossy, DielectricObeysGeneralisedReciprocity) {
  // f(ω_o, ω_i) / n_o² = f(ω_i, ω_o) / n_i² (Veach 1997, §5.2): equal for reflection, the
  // ratio η² = 2.25 for transmission between air (ω_o) and glass (ω_i).
  const Material m = glossy(MaterialKind::RoughDielectric, 0.4f, Color(1.0f), 1.5f);
  const SurfaceHit hit = hit_on(m);
  Sampler sampler(6, 0, 0);
  int transmissions = 0;
  for (int i = 0; i < 2000; ++i) {
    const vec3 a = direction_at(0.5f * kPi * sampler.next_1d(), kTwoPi * sampler.next_1d());
    const vec3 b = direction_at(kPi * sampler.next_1d(), kTwoPi * sampler.next_1d());
    const float ab = bsdf_evaluate(hit, a, b).x;
    const float ba = bsdf_evaluate(hit, b, a).x;
    const float n_b2 = b.z < 0.0f ? 2.25f : 1.0f;
    // Relative to f, with a floor: where 1 − F is tiny (near total internal reflection seen
    // from inside) float rounding of F dominates values of 1e-6.
    EXPECT_NEAR(ab / 1.0f, ba / n_b2, 2e-3f * ab + 1e-5f) << text(a) << " " << text(b);
    if (b.z < 0.0f && ab > 1e-3f) ++transmissions;
  }
  EXPECT_GT(transmissions, 100);
}

// Directional albedo ∫ f(ω_o, ω_i) |cos θ_i| dω_i by quadrature (independent of sampling);
// with `adjoint`, the flux albedo ∫ f(ω_i, ω_o) |cos θ_i| dω_i, which is what energy
// conservation bounds for a dielectric (radiance through it scales by 1/η², common/bsdf.h).
double albedo(const SurfaceHit& hit, const vec3& wo, bool adjoint = false) {
  return integrate_sphere([&](const vec3& wi) {
    const Color f = adjoint ? bsdf_evaluate(hit, wi, wo) : bsdf_evaluate(hit, wo, wi);
    return static_cast<double>(f.x) * std::fabs(wi.z);
  });
}

// The same albedo as the mean sample weight of bsdf_sample (flux weights with `adjoint`).
double albedo_by_sampling(const SurfaceHit& hit, const vec3& wo, bool adjoint = false) {
  constexpr int kSamples = 200000;
  double sum = 0.0;
  for (int i = 0; i < kSamples; ++i) {
    Sampler sampler(17, static_cast<uint64_t>(i), 0);
    const float u_lobe = sampler.next_1d();
    BsdfSample s;
    if (bsdf_sample(hit, wo, u_lobe, sampler.next_2d(), s,
                    adjoint ? TransportMode::Importance : TransportMode::Radiance))
      sum += s.weight.x;
  }
  return sum / kSamples;
}

TEST(GlossyFurnace, WhiteConductorLosesEnergyAtHighRoughness) {
  // A white (F0 = 1) conductor reflects everything its facets see; single scattering loses
  // the light that G2 masks or that a facet reflects below the surface: almost nothing at
  // small α, most of it at α = 1, where D is uniform over the hemisphere and, seen from the
  // normal, half the facets reflect below the horizon (Heitz et al. 2016).
  // Measured at normal incidence: 0.988 at α = 0.1 (GGX's long tail: a fraction α²/(1 + α²)
  // of the facets is tilted beyond 45°) and 0.31 at α = 1. The quadrature of f and the mean
  // sample weight agree within 0.01 (the quadrature's error at grazing ω_o for small α).
  const vec3 normal_incidence(0.0f, 0.0f, 1.0f);
  const Material smooth = glossy(MaterialKind::RoughConductor, 0.1f);
  const Material rough = glossy(MaterialKind::RoughConductor, 1.0f);
  const double smooth_albedo = albedo(hit_on(smooth), normal_incidence);
  const double rough_albedo = albedo(hit_on(rough), normal_incidence);
  EXPECT_GT(smooth_albedo, 0.98);
  EXPECT_LE(smooth_albedo, 1.0 + 2e-3);
  EXPECT_LT(rough_albedo, 0.5);
  EXPECT_GT(rough_albedo, 0.2);
  for (float alpha : {0.1f, 0.3f, 0.6f, 1.0f}) {
    const Material m = glossy(MaterialKind::RoughConductor, alpha);
    for (float theta : {0.0f, 0.6f, 1.2f, 1.5f}) {
      const vec3 wo = direction_at(theta, 0.4f);
      const double quadrature = albedo(hit_on(m), wo);
      EXPECT_LE(quadrature, 1.0 + 2e-3) << "alpha " << alpha << " theta " << theta;
      EXPECT_NEAR(albedo_by_sampling(hit_on(m), wo), quadrature, 1e-2)
          << "alpha " << alpha << " theta " << theta;
      std::cout << "white rough conductor, alpha " << alpha << ", theta_o " << theta << ": albedo "
                << quadrature << "\n";
    }
  }
}

TEST(GlossyFurnace, DielectricConservesFluxAndLosesSomeWhenRough) {
  // Reflection plus transmission of flux: ≤ 1 everywhere, near 1 (the smooth dielectric's
  // R + T = 1) at small α, clearly less at α = 1. From both sides of the interface.
  for (float alpha : {0.1f, 0.5f, 1.0f}) {
    const Material m = glossy(MaterialKind::RoughDielectric, alpha, Color(1.0f), 1.5f);
    for (float theta : {0.0f, 0.8f, 1.3f}) {
      for (float side : {1.0f, -1.0f}) {
        vec3 wo = direction_at(theta, 0.2f);
        wo.z *= side;
        const double flux = albedo(hit_on(m), wo, true);
        EXPECT_LE(flux, 1.0 + 3e-3) << "alpha " << alpha << " theta " << theta << " side " << side;
        EXPECT_NEAR(albedo_by_sampling(hit_on(m), wo, true), flux, 1e-2)
            << "alpha " << alpha << " theta " << theta << " side " << side;
        std::cout << "rough dielectric (ior 1.5), alpha " << alpha << ", theta_o " << theta
                  << (side > 0 ? " outside" : " inside") << ": flux albedo " << flux << "\n";
        if (alpha == 0.1f && theta == 0.0f) {
          EXPECT_GT(flux, 0.97) << side;
        }
        if (alpha == 1.0f && theta == 0.0f) {
          EXPECT_LT(flux, 0.95) << side;
        }
      }
    }
  }
}

TEST(Glossy, PdfIntegratesToAtMostOne) {
  const Material materials[] = {glossy(MaterialKind::RoughConductor, 0.5f),
                                glossy(MaterialKind::RoughConductor, 1.0f),
                                glossy(MaterialKind::RoughDielectric, 0.5f, Color(1.0f), 1.5f)};
  for (const Material& m : materials) {
    const SurfaceHit hit = hit_on(m);
    for (float theta : {0.2f, 1.3f}) {
      const vec3 wo = direction_at(theta, 1.0f);
      const double total = integrate_sphere([&](const vec3& wi) { return bsdf_pdf(hit, wo, wi); });
      EXPECT_LE(total, 1.0 + 2e-3) << m.roughness << " " << theta;
      EXPECT_GT(total, 0.5) << m.roughness << " " << theta;
    }
  }
}

TEST(Glossy, NeitherSpecularNorDiffuse) {
  const Material conductor = glossy(MaterialKind::RoughConductor, 0.3f);
  const Material dielectric = glossy(MaterialKind::RoughDielectric, 0.3f);
  EXPECT_FALSE(is_specular(conductor));
  EXPECT_FALSE(is_specular(dielectric));
  EXPECT_TRUE(is_glossy(conductor));
  EXPECT_TRUE(is_glossy(dielectric));
  // The conductor does not transmit; it reflects on both sides like a diffuse surface.
  const SurfaceHit hit = hit_on(conductor);
  EXPECT_EQ(bsdf_evaluate(hit, vec3(0, 0, 1), glm::normalize(vec3(0.1f, 0, -1))), Color(0.0f));
  EXPECT_GT(bsdf_evaluate(hit, vec3(0, 0, -1), glm::normalize(vec3(0.1f, 0, -1))).x, 0.0f);
}

}  // namespace
}  // namespace gibench
