// Distribution functions for the statistical tests (χ², Z and Student-t tests) used by the
// test suite and, later, by `gibench check`.
#pragma once

#include <cstddef>

namespace gibench::stats {

// Standard normal cumulative distribution Φ(x).
double normal_cdf(double x);
// Two-sided p-value of a standard normal statistic z: 2(1 − Φ(|z|)).
double normal_two_sided_p(double z);
// Inverse of Φ (quantile), for p in (0, 1).
double normal_quantile(double p);

// Regularised upper incomplete gamma Q(a, x) = Γ(a, x) / Γ(a) (series for x < a + 1,
// continued fraction otherwise; Numerical Recipes 3rd ed. §6.2).
double regularized_gamma_q(double a, double x);
// P(X ≥ x) for X ~ χ²(degrees_of_freedom).
double chi2_survival(double x, double degrees_of_freedom);

// Two-sided p-value of Student's t statistic with `degrees_of_freedom` (regularised
// incomplete beta, Numerical Recipes §6.4).
double student_t_two_sided_p(double t, double degrees_of_freedom);

// Šidák correction: the per-test significance that keeps the family-wise rate at `alpha`
// over `test_count` independent tests, 1 − (1 − α)^(1/m).
double sidak_alpha(double alpha, size_t test_count);

}  // namespace gibench::stats
