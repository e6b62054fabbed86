// Distribution functions of common/statistics.h against hand-checked table values and
// closed forms: Φ via erfc, Q(a, x) for integer and half-integer a via the Poisson sum and
// erfc, Student's t for ν = 1 (Cauchy) and ν = 2, and the Šidák correction.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "common/statistics.h"

namespace gibench::stats {
namespace {

// Q(a, x) for integer a: P(Poisson(x) < a) = Σ_{j<a} e^{-x} x^j / j!, summed in log space so
// it holds for a in the thousands.
double poisson_upper_gamma_q(int a, double x) {
  double sum = 0.0;
  for (int j = 0; j < a; ++j) sum += std::exp(-x + j * std::log(x) - std::lgamma(j + 1.0));
  return sum;
}

TEST(NormalCdf, TableValues) {
  EXPECT_DOUBLE_EQ(normal_cdf(0.0), 0.5);
  EXPECT_NEAR(normal_cdf(1.96), 0.9750021048517795, 1e-15);
  EXPECT_NEAR(normal_cdf(-1.96), 0.024997895148220435, 1e-15);
  EXPECT_NEAR(normal_cdf(1.0), 0.8413447460685429, 1e-15);
  EXPECT_NEAR(normal_cdf(-3.0), 0.0013498980316300946, 1e-16);
  // The lower tail keeps its relative precision (no 1 + erf cancellation).
  EXPECT_NEAR(normal_cdf(-10.0) / 7.619853024160527e-24, 1.0, 1e-12);
  EXPECT_EQ(normal_cdf(-std::numeric_limits<double>::infinity()), 0.0);
  EXPECT_EQ(normal_cdf(std::numeric_limits<double>::infinity()), 1.0);
}

TEST(NormalTwoSidedP, TableValues) {
  EXPECT_DOUBLE_EQ(normal_two_sided_p(0.0), 1.0);
  EXPECT_NEAR(normal_two_sided_p(1.96), 0.04999579029644087, 1e-15);
  EXPECT_DOUBLE_EQ(normal_two_sided_p(-1.96), normal_two_sided_p(1.96));
  EXPECT_NEAR(normal_two_sided_p(2.5758293035489004), 0.01, 1e-14);
  // 2(1 - Φ(10)) = 2Φ(-10), which 1 - Φ would round to 0.
  EXPECT_NEAR(normal_two_sided_p(10.0) / (2.0 * 7.619853024160527e-24), 1.0, 1e-12);
}

TEST(NormalQuantile, TableValues) {
  EXPECT_EQ(normal_quantile(0.5), 0.0);
  EXPECT_NEAR(normal_quantile(0.975), 1.959963984540054, 1e-12);
  EXPECT_NEAR(normal_quantile(0.025), -1.959963984540054, 1e-12);
  EXPECT_NEAR(normal_quantile(0.995), 2.5758293035489004, 1e-12);
  EXPECT_NEAR(normal_quantile(0.8413447460685429), 1.0, 1e-12);
  EXPECT_NEAR(normal_quantile(1e-10), -6.3613409024040575, 1e-11);
}

TEST(NormalQuantile, InvertsTheCdfAcrossBothTails) {
  // Covers Acklam's three regions and the break points at 0.02425 and 0.97575.
  for (double p = 1e-300; p < 0.5; p *= 1.7) {
    SCOPED_TRACE(p);
    const double x = normal_quantile(p);
    EXPECT_NEAR(normal_cdf(x) / p, 1.0, 1e-11);
    // Upper tail: 1 - Φ(x') = Φ(-x') should give back the tail probability.
    const double x_upper = normal_quantile(1.0 - p);
    if (p > 1e-15) {
      EXPECT_NEAR(normal_cdf(-x_upper) / (1.0 - (1.0 - p)), 1.0, 1e-11);
    }
  }
  for (const double p : {0.02424, 0.02425, 0.02426, 0.3, 0.49, 0.51, 0.97574, 0.97575, 0.97576}) {
    EXPECT_NEAR(normal_cdf(normal_quantile(p)), p, 1e-15) << p;
  }
}

TEST(NormalQuantile, Limits) {
  EXPECT_EQ(normal_quantile(0.0), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(normal_quantile(1.0), std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(normal_quantile(-0.1)));
  EXPECT_TRUE(std::isnan(normal_quantile(1.1)));
  EXPECT_TRUE(std::isnan(normal_quantile(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_TRUE(std::isfinite(normal_quantile(std::numeric_limits<double>::denorm_min())));
}

TEST(RegularizedGammaQ, ClosedForms) {
  for (const double x : {0.01, 0.5, 1.0, 2.0, 5.0, 30.0, 200.0}) {
    SCOPED_TRACE(x);
    // a = 1: exponential distribution.
    EXPECT_NEAR(regularized_gamma_q(1.0, x) / std::exp(-x), 1.0, 1e-12);
    // a = 1/2: Q(1/2, x) = erfc(√x).
    EXPECT_NEAR(regularized_gamma_q(0.5, x), std::erfc(std::sqrt(x)), 1e-14);
  }
  // Integer a on both sides of x = a + 1, where the series hands over to the fraction.
  for (const int a : {2, 5, 50}) {
    for (const double x : {0.3 * a, a - 0.5, a + 1.0, a + 1.5, 2.0 * a, 3.0 * a}) {
      EXPECT_NEAR(regularized_gamma_q(a, x), poisson_upper_gamma_q(a, x), 1e-13)
          << "a = " << a << ", x = " << x;
    }
  }
}

TEST(RegularizedGammaQ, Limits) {
  EXPECT_EQ(regularized_gamma_q(3.0, 0.0), 1.0);
  EXPECT_EQ(regularized_gamma_q(3.0, std::numeric_limits<double>::infinity()), 0.0);
  EXPECT_TRUE(std::isnan(regularized_gamma_q(0.0, 1.0)));
  EXPECT_TRUE(std::isnan(regularized_gamma_q(-1.0, 1.0)));
  EXPECT_TRUE(std::isnan(regularized_gamma_q(1.0, -1.0)));
}

TEST(Chi2Survival, TableValues) {
  // Upper 5% and 1% points of χ²(k).
  EXPECT_NEAR(chi2_survival(3.84146, 1), 0.05, 1e-6);
  EXPECT_NEAR(chi2_survival(3.841458820694124, 1), 0.05, 1e-14);
  EXPECT_NEAR(chi2_survival(6.634896601021214, 1), 0.01, 1e-14);
  EXPECT_NEAR(chi2_survival(5.991464547107979, 2), 0.05, 1e-14);
  EXPECT_NEAR(chi2_survival(18.307, 10), 0.05, 1e-5);
  EXPECT_NEAR(chi2_survival(18.307038053275146, 10), 0.05, 1e-14);
  // χ²(2) is exponential with mean 2.
  EXPECT_NEAR(chi2_survival(7.0, 2) / std::exp(-3.5), 1.0, 1e-13);
  EXPECT_EQ(chi2_survival(0.0, 4), 1.0);
  EXPECT_EQ(chi2_survival(-1.0, 4), 1.0);
  EXPECT_TRUE(std::isnan(chi2_survival(1.0, 0)));
}

// The histograms of the sampling tests have about 20,000 cells.
TEST(Chi2Survival, ManyDegreesOfFreedom) {
  constexpr int kDegrees = 20'000;
  for (const double x : {19'000.0, 19'800.0, 20'000.0, 20'300.0, 21'000.0}) {
    EXPECT_NEAR(chi2_survival(x, kDegrees), poisson_upper_gamma_q(kDegrees / 2, x / 2), 1e-11)
        << "x = " << x;
  }
  // Wilson–Hilferty puts the median of χ²(k) at k(1 - 2/(9k))³, just below k.
  EXPECT_NEAR(chi2_survival(kDegrees, kDegrees), 0.498670, 1e-5);
}

TEST(StudentT, TableValues) {
  EXPECT_NEAR(student_t_two_sided_p(2.228, 10), 0.05, 1e-4);
  EXPECT_NEAR(student_t_two_sided_p(2.228138851986275, 10), 0.05, 1e-12);
  EXPECT_NEAR(student_t_two_sided_p(-2.228138851986275, 10), 0.05, 1e-12);
  EXPECT_NEAR(student_t_two_sided_p(3.169272672616952, 10), 0.01, 1e-12);
  EXPECT_NEAR(student_t_two_sided_p(2.042272456301234, 30), 0.05, 1e-12);
  EXPECT_NEAR(student_t_two_sided_p(12.706204736174698, 1), 0.05, 1e-12);
  EXPECT_DOUBLE_EQ(student_t_two_sided_p(0.0, 7), 1.0);
  EXPECT_EQ(student_t_two_sided_p(std::numeric_limits<double>::infinity(), 7), 0.0);
  EXPECT_TRUE(std::isnan(student_t_two_sided_p(1.0, 0)));
}

TEST(StudentT, ClosedForms) {
  for (const double t : {0.01, 0.5, 1.0, 2.0, 10.0, 1e3}) {
    SCOPED_TRACE(t);
    // ν = 1 is the Cauchy distribution: P(|T| ≥ t) = 1 - (2/π) atan t.
    EXPECT_NEAR(student_t_two_sided_p(t, 1), 1.0 - 2.0 / std::numbers::pi * std::atan(t), 1e-13);
    // ν = 2: P(|T| ≥ t) = 1 - t/√(2 + t²).
    EXPECT_NEAR(student_t_two_sided_p(t, 2), 1.0 - t / std::sqrt(2.0 + t * t), 1e-13);
  }
  // ν → ∞ approaches the normal: the difference is O(1/ν).
  EXPECT_NEAR(student_t_two_sided_p(1.96, 1e7), normal_two_sided_p(1.96), 1e-7);
}

TEST(Sidak, Values) {
  EXPECT_DOUBLE_EQ(sidak_alpha(0.01, 1), 0.01);
  EXPECT_DOUBLE_EQ(sidak_alpha(0.05, 1), 0.05);
  // 1 - 0.99^(1/100) = 1.0049830824e-4 (first order: -ln(0.99)/100 = 1.00503e-4).
  EXPECT_NEAR(sidak_alpha(0.01, 100), 1.0049830824165884e-4, 1e-15);
  EXPECT_NEAR(sidak_alpha(0.05, 20), 0.0025613787765302, 1e-15);
  // The family-wise rate comes back: 1 - (1 - α')^m = α, also for millions of pixels.
  for (const size_t count : {size_t{2}, size_t{11}, size_t{1000}, size_t{12'000'000}}) {
    const double per_test = sidak_alpha(0.01, count);
    EXPECT_NEAR(-std::expm1(count * std::log1p(-per_test)), 0.01, 1e-14) << count;
    EXPECT_LT(per_test, 0.01 / static_cast<double>(count) * 1.01);
  }
}

}  // namespace
}  // namespace gibench::stats
