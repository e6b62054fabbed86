#include "common/statistics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace gibench::stats {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kSqrt2 = 1.41421356237309504880;
constexpr double kSqrt2Pi = 2.50662827463100050242;
// Relative precision the series and continued fractions iterate to.
constexpr double kEpsilon = 1e-15;
// Stand-in for zero in the modified Lentz method, so a vanishing partial denominator cannot
// divide by zero (Numerical Recipes 3rd ed. §5.2).
constexpr double kTiny = 1e-300;
// The series and continued fractions below converge in O(√a) terms for large a; 1e6 covers
// any degree of freedom a histogram can have.
constexpr int kMaxIterations = 1'000'000;

// Series for the regularised lower incomplete gamma P(a, x), best for x < a + 1
// (Numerical Recipes 3rd ed. §6.2, eq. 6.2.5):
//   P(a, x) = e^-x x^a / Γ(a) · Σₙ xⁿ / (a (a+1) ··· (a+n)).
double lower_gamma_series(double a, double x) {
  double term = 1.0 / a;
  double sum = term;
  for (int n = 1; n < kMaxIterations; ++n) {
    term *= x / (a + n);
    sum += term;
    if (std::fabs(term) < std::fabs(sum) * kEpsilon) break;
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

// Continued fraction for the regularised upper incomplete gamma Q(a, x), best for x ≥ a + 1
// (Numerical Recipes 3rd ed. §6.2, eq. 6.2.7, the even form), evaluated with the modified
// Lentz method:
//   Γ(a, x) = e^-x x^a · 1/(x+1-a- 1(1-a)/(x+3-a- 2(2-a)/(x+5-a- ···))).
double upper_gamma_continued_fraction(double a, double x) {
  double b = x + 1.0 - a;
  double c = 1.0 / kTiny;
  double d = 1.0 / b;
  double fraction = d;
  for (int i = 1; i < kMaxIterations; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    fraction *= delta;
    if (std::fabs(delta - 1.0) < kEpsilon) break;
  }
  return fraction * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

// Continued fraction for the incomplete beta function (Numerical Recipes 3rd ed. §6.4,
// eq. 6.4.5), modified Lentz method. Converges fast for x < (a + 1)/(a + b + 2).
double incomplete_beta_continued_fraction(double a, double b, double x) {
  const double a_plus_b = a + b;
  const double a_plus_1 = a + 1.0;
  const double a_minus_1 = a - 1.0;
  double c = 1.0;
  double d = 1.0 - a_plus_b * x / a_plus_1;
  if (std::fabs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double fraction = d;
  for (int m = 1; m < kMaxIterations; ++m) {
    const int two_m = 2 * m;
    // Even step d_{2m} = m(b - m)x / ((a + 2m - 1)(a + 2m)).
    double coefficient = m * (b - m) * x / ((a_minus_1 + two_m) * (a + two_m));
    d = 1.0 + coefficient * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + coefficient / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    fraction *= d * c;
    // Odd step d_{2m+1} = -(a + m)(a + b + m)x / ((a + 2m)(a + 2m + 1)).
    coefficient = -(a + m) * (a_plus_b + m) * x / ((a + two_m) * (a_plus_1 + two_m));
    d = 1.0 + coefficient * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + coefficient / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    fraction *= delta;
    if (std::fabs(delta - 1.0) < kEpsilon) break;
  }
  return fraction;
}

// Regularised incomplete beta I_x(a, b). Takes 1 - x as well so callers that know it
// exactly (Student's t: t²/(ν + t²)) do not lose it to cancellation.
double regularized_incomplete_beta(double a, double b, double x, double one_minus_x) {
  if (x <= 0.0) return 0.0;
  if (one_minus_x <= 0.0) return 1.0;
  // Prefactor x^a (1-x)^b / (a B(a, b)) of Numerical Recipes eq. 6.4.5.
  const double log_front = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) +
                           b * std::log(one_minus_x);
  const double front = std::exp(log_front);
  // The continued fraction converges quickly only below (a + 1)/(a + b + 2); above it use
  // the symmetry I_x(a, b) = 1 - I_{1-x}(b, a).
  if (x < (a + 1.0) / (a + b + 2.0)) {
    return front * incomplete_beta_continued_fraction(a, b, x) / a;
  }
  return 1.0 - front * incomplete_beta_continued_fraction(b, a, one_minus_x) / b;
}

// Acklam's rational approximation to the normal quantile (P. J. Acklam, "An algorithm for
// computing the inverse normal cumulative distribution function", 2003): relative error
// below 1.15e-9 before refinement. Central region |p - 0.5| ≤ 0.47575, tails otherwise.
double acklam_normal_quantile(double p) {
  static constexpr std::array<double, 6> kCentralNumerator = {
      -3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
      1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr std::array<double, 5> kCentralDenominator = {
      -5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02, 6.680131188771972e+01,
      -1.328068155288572e+01};
  static constexpr std::array<double, 6> kTailNumerator = {
      -7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
      -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr std::array<double, 4> kTailDenominator = {
      7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00, 3.754408661907416e+00};
  constexpr double kLowerBreak = 0.02425;

  // Tail in terms of q = √(-2 ln p'), p' the smaller of p and 1 - p.
  const auto tail = [&](double tail_probability) {
    const double q = std::sqrt(-2.0 * std::log(tail_probability));
    double numerator = kTailNumerator[0];
    for (size_t i = 1; i < kTailNumerator.size(); ++i)
      numerator = numerator * q + kTailNumerator[i];
    double denominator = kTailDenominator[0];
    for (size_t i = 1; i < kTailDenominator.size(); ++i) {
      denominator = denominator * q + kTailDenominator[i];
    }
    return numerator / (denominator * q + 1.0);
  };

  if (p < kLowerBreak) return tail(p);
  if (p > 1.0 - kLowerBreak) return -tail(1.0 - p);

  const double q = p - 0.5;
  const double r = q * q;
  double numerator = kCentralNumerator[0];
  for (size_t i = 1; i < kCentralNumerator.size(); ++i) {
    numerator = numerator * r + kCentralNumerator[i];
  }
  double denominator = kCentralDenominator[0];
  for (size_t i = 1; i < kCentralDenominator.size(); ++i) {
    denominator = denominator * r + kCentralDenominator[i];
  }
  return numerator * q / (denominator * r + 1.0);
}

}  // namespace

double normal_cdf(double x) {
  // Φ(x) = erfc(-x/√2)/2; erfc keeps full relative precision in the lower tail, where
  // 1 + erf(x/√2) would cancel.
  return 0.5 * std::erfc(-x / kSqrt2);
}

double normal_two_sided_p(double z) {
  // 2(1 - Φ(|z|)) = erfc(|z|/√2), without forming 1 - Φ (which cancels for large z).
  return std::erfc(std::fabs(z) / kSqrt2);
}

double normal_quantile(double p) {
  if (std::isnan(p) || p < 0.0 || p > 1.0) return kNaN;
  if (p == 0.0) return -std::numeric_limits<double>::infinity();
  if (p == 1.0) return std::numeric_limits<double>::infinity();

  double x = acklam_normal_quantile(p);
  // One step of Halley's method on f(x) = Φ(x) - p, as Acklam suggests: with
  // u = f(x)/f'(x) = (Φ(x) - p)√(2π) e^{x²/2}, x ← x - u / (1 + x u / 2). Cubic convergence
  // takes the 1e-9 initial error to machine precision. The residual is formed on the side
  // of the smaller tail so it does not cancel: for p > 1/2, Φ(x) - p = (1 - p) - Φ(-x).
  const double residual = p < 0.5 ? normal_cdf(x) - p : (1.0 - p) - 0.5 * std::erfc(x / kSqrt2);
  // u = residual / φ(x). Below p ≈ 1e-300 φ(x) underflows and Φ(x) loses its digits to
  // subnormals; there Acklam's approximation is kept as it is.
  const double density = std::exp(-0.5 * x * x) / kSqrt2Pi;
  if (density > std::numeric_limits<double>::min()) {
    const double u = residual / density;
    x -= u / (1.0 + 0.5 * x * u);
  }
  return x;
}

double regularized_gamma_q(double a, double x) {
  if (std::isnan(a) || std::isnan(x) || a <= 0.0 || x < 0.0) return kNaN;
  if (x == 0.0) return 1.0;
  if (std::isinf(x)) return 0.0;
  // Numerical Recipes 3rd ed. §6.2: the series converges fast below a + 1, the continued
  // fraction above it.
  if (x < a + 1.0) return std::clamp(1.0 - lower_gamma_series(a, x), 0.0, 1.0);
  return std::clamp(upper_gamma_continued_fraction(a, x), 0.0, 1.0);
}

double chi2_survival(double x, double degrees_of_freedom) {
  if (std::isnan(x) || !(degrees_of_freedom > 0.0)) return kNaN;
  if (x <= 0.0) return 1.0;
  // The χ²(k) distribution is Gamma(k/2, scale 2), so P(X ≥ x) = Q(k/2, x/2).
  return regularized_gamma_q(0.5 * degrees_of_freedom, 0.5 * x);
}

double student_t_two_sided_p(double t, double degrees_of_freedom) {
  if (std::isnan(t) || !(degrees_of_freedom > 0.0)) return kNaN;
  if (std::isinf(t)) return 0.0;
  // P(|T| ≥ |t|) = I_{ν/(ν+t²)}(ν/2, 1/2) (Numerical Recipes 3rd ed. eq. 6.14.11; Abramowitz
  // & Stegun 26.7.1).
  const double t_squared = t * t;
  const double denominator = degrees_of_freedom + t_squared;
  return std::clamp(
      regularized_incomplete_beta(0.5 * degrees_of_freedom, 0.5, degrees_of_freedom / denominator,
                                  t_squared / denominator),
      0.0, 1.0);
}

double sidak_alpha(double alpha, size_t test_count) {
  // 1 - (1 - α)^(1/m), written with log1p/expm1 because for large m the result is close to
  // α/m and the naive form cancels in both subtractions.
  if (test_count <= 1) return alpha;
  return -std::expm1(std::log1p(-alpha) / static_cast<double>(test_count));
}

}  // namespace gibench::stats
