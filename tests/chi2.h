// χ² goodness-of-fit harness for sampling routines (docs/testing.md, "χ² tests of
// sampling routines").
//
// A sampler is run on n uniform variates from gibench::Sampler; its samples are histogrammed
// over a grid of parameter-space cells; the expected count of each cell is n times the
// integral of the claimed pdf over the cell; cells expecting fewer than 5 samples are pooled
// into one (the χ² approximation to the multinomial wants about 5 per cell, Cochran 1954);
// and Pearson's statistic Σ (O - E)²/E is compared with χ²(cells - 1). This follows the
// design of Mitsuba's χ² tests (Jakob, mitsuba/python/chi2.py), with these changes:
//
//  - Expected counts come from adaptive integration, not a fixed rule. Light-sampling pdfs
//    jump to zero along curves (a cap's rim, a spherical triangle's edges) that cut cells at
//    arbitrary places, and a fixed midpoint grid across a jump is only first-order accurate:
//    at 1e6 samples it misplaces tens of expected samples in every cut cell, which alone
//    fails the test. Each cell is split into k×k sub-cells (k = 8); a rectangle whose
//    midpoint and trapezoid rules disagree is bisected again (the tolerance halving per
//    level, at most 8 levels), so the work collects along the jump. A cap rim cutting 202
//    cells is then off by at most 0.11 expected samples per cell (Σ error²/E ≈ 0.05), far
//    below the √E ≥ 2.2 noise of a cell.
//  - Samples the sampler rejects (std::nullopt: zero weight, e.g. a light facing away) form
//    one more cell, expected n(1 - ∫pdf) when the pdf is not full, 0 when it is; the test
//    then also checks the rejection rate.
//  - Hard failures that no p-value can excuse (docs/testing.md, "Hard failures"): samples
//    that are not finite or not in the domain; samples at which the pdf is zero, negative, infinite
//    or NaN ("zero pdf with non-zero weight"), counted also as samples in zero-pdf cells where the
//    cell integrates to 0; a negative, infinite or NaN pdf anywhere; and a full pdf whose integral
//    is outside [0.9, 1.1]. A cell that integrates to 0 but holds samples with a positive pdf
//    is one where the support pokes in between the integrator's points; it is integrated
//    again 8 times finer and its samples stay in the χ².
//
// Directions are binned over (cosθ, φ) about a pole (+z by default), because dω = dcosθ dφ
// makes the cells of a uniform grid equal in solid angle. The cosθ range can be narrowed to
// the support of a pdf (a cone of half-angle θmax: [cos θmax, 1]) so that a jump lies on a
// bin edge and all bins resolve the support; the pdf must then vanish outside the range,
// which is checked by integrating it there.
//
// Writing the pdf of a test: a sample is checked against it, so it must accept samples that
// rounding puts a hair outside the support (give it ~1e-6 of slack); and a pdf should be
// evaluated the way the renderer evaluates it, since that is what the test vouches for.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "common/frame.h"
#include "common/math.h"
#include "common/rng.h"
#include "common/statistics.h"

namespace gibench::testing {

// A sampler under test: maps a uniform variate u in [0, 1)² to a sample, or std::nullopt for
// a rejected sample (one with zero weight).
using DirectionSampleFunction = std::function<std::optional<vec3>(vec2 u)>;
// Its claimed density of a unit world direction, per unit solid angle.
using DirectionPdfFunction = std::function<float(const vec3& direction)>;
// The same for samplers on a 2D region; the density is per unit area.
using PointSampleFunction = std::function<std::optional<vec2>(vec2 u)>;
using PointPdfFunction = std::function<float(const vec2& point)>;

// What every χ² run shares.
struct Chi2Settings {
  size_t sample_count = 1'000'000;
  uint64_t seed = 1;
  // Sub-cells per cell side before adaptive refinement.
  int integration_subdivisions = 8;
  // Bisections below a sub-cell at most (1/256 of its side, 1/2048 of a cell's).
  int max_refinement_depth = 8;
  // Target error of each cell's expected count, in samples.
  double integration_tolerance = 0.05;
  // Cells expecting fewer samples are pooled into one.
  double min_expected_count = 5.0;
  // True when the pdf integrates to 1 over the domain (nothing rejected). A full pdf whose
  // integral is outside [0.9, 1.1] is a hard failure; set false for a sampler that rejects.
  bool pdf_is_full = true;
};

struct DirectionChi2Options : Chi2Settings {
  int cos_theta_bins = 101;  // odd (docs/testing.md, "Sample counts and binning")
  int phi_bins = 202;
  // The histogram's pole; θ and φ are measured in Frame(pole).
  vec3 pole = vec3(0.0f, 0.0f, 1.0f);
  // cosθ range the histogram covers; the pdf must be zero outside it.
  double cos_theta_lower = -1.0;
  double cos_theta_upper = 1.0;
};

struct PointChi2Options : Chi2Settings {
  // The rectangle histogrammed; samples outside it are outside the domain.
  vec2 lower = vec2(0.0f);
  vec2 upper = vec2(1.0f);
  int x_bins = 101;
  int y_bins = 101;
};

struct Chi2Result {
  double p_value = std::numeric_limits<double>::quiet_NaN();
  double statistic = 0.0;
  int degrees_of_freedom = 0;
  // ∫pdf over the whole domain (the sphere for directions, the rectangle for points).
  double pdf_integral = 0.0;
  // ∫pdf over the part of the sphere outside the histogram's cosθ range (should be 0).
  double pdf_integral_outside_histogram = 0.0;
  bool pdf_is_full = true;

  size_t sample_count = 0;
  size_t count_rejected = 0;
  // Not finite, or not unit length (directions), or outside the rectangle (points).
  size_t count_outside_domain = 0;
  // Valid directions whose cosθ lies outside the histogram's range.
  size_t count_outside_histogram = 0;
  // Samples in cells where the pdf integrates to zero (and is zero at the sample).
  size_t count_in_zero_pdf_cells = 0;
  // Returned samples at which the pdf is ≤ 0, infinite or NaN ("zero pdf with non-zero
  // weight").
  size_t count_invalid_pdf_at_samples = 0;
  // Pdf evaluations during integration that were negative, infinite or NaN.
  size_t count_invalid_pdf_values = 0;
  // Cells with an expected count below the minimum, pooled into one.
  size_t pooled_cell_count = 0;

  bool has_hard_failure() const {
    const bool integral_off = pdf_is_full && !(pdf_integral >= 0.9 && pdf_integral <= 1.1);
    // Mass outside the histogram counts once it predicts a whole sample there.
    const bool mass_outside =
        !(pdf_integral_outside_histogram * static_cast<double>(sample_count) < 1.0);
    return count_outside_domain > 0 || count_outside_histogram > 0 || count_in_zero_pdf_cells > 0 ||
           count_invalid_pdf_at_samples > 0 || count_invalid_pdf_values > 0 || integral_off ||
           mass_outside;
  }

  // True only when nothing failed hard and the χ² test does not reject at level alpha.
  bool passes(double alpha) const {
    return !has_hard_failure() && degrees_of_freedom > 0 && p_value > alpha;
  }

  std::string summary() const {
    std::ostringstream out;
    out.precision(6);
    out << "chi2 = " << statistic << ", dof = " << degrees_of_freedom << ", p = " << p_value
        << ", pdf integral = " << pdf_integral << " (full: " << (pdf_is_full ? "yes" : "no")
        << ", outside histogram: " << pdf_integral_outside_histogram
        << "), samples = " << sample_count << ", rejected = " << count_rejected
        << ", outside domain = " << count_outside_domain
        << ", outside histogram = " << count_outside_histogram
        << ", in zero-pdf cells = " << count_in_zero_pdf_cells
        << ", invalid pdf at samples = " << count_invalid_pdf_at_samples
        << ", invalid pdf values = " << count_invalid_pdf_values
        << ", pooled cells = " << pooled_cell_count;
    return out.str();
  }
};

namespace detail {

inline constexpr double kTwoPiDouble = 2.0 * std::numbers::pi;

// A density over a 2D parameter rectangle, per unit parameter area.
using ParameterDensity = std::function<double(double x, double y)>;

struct ParameterGrid {
  double x_lower, x_upper, y_lower, y_upper;
  int x_bins, y_bins;

  double cell_width() const { return (x_upper - x_lower) / x_bins; }
  double cell_height() const { return (y_upper - y_lower) / y_bins; }
  size_t cell_count() const { return static_cast<size_t>(x_bins) * static_cast<size_t>(y_bins); }
  size_t cell_index(int x_bin, int y_bin) const {
    return static_cast<size_t>(y_bin) * static_cast<size_t>(x_bins) + static_cast<size_t>(x_bin);
  }
  // Bin of a coordinate already known to lie in [lower, upper]; upper itself goes to the
  // last bin.
  static int bin_of(double value, double lower, double upper, int bins) {
    const int bin = static_cast<int>(std::floor((value - lower) / (upper - lower) * bins));
    return std::clamp(bin, 0, bins - 1);
  }
};

// Observed samples of one histogram cell.
struct CellCount {
  uint32_t samples = 0;
  // Of those, samples at which the pdf is ≤ 0, infinite or NaN.
  uint32_t with_invalid_pdf = 0;
};

// Adaptive integration of a density over rectangles (see the file comment). Each rectangle
// is judged by its midpoint rule M (centre) against its trapezoid rule T (corners): on a
// smooth density both are O(h²) accurate and agree, while a jump along a curve that crosses
// the rectangle (nearly straight at this scale) leaves corners on both sides and so makes them
// disagree, even where it only clips an edge, which two nested midpoint rules cannot see.
// Accepted rectangles contribute (2M + T)/3, exact for quadratic densities.
class CellIntegrator {
 public:
  CellIntegrator(const ParameterDensity& density, const Chi2Settings& settings)
      : density_(density), settings_(settings) {}

  // ∫density over [x0, x1] × [y0, y1], split into `subdivisions`² sub-cells first;
  // `tolerance` is the target absolute error of the whole cell.
  double integrate(double x0, double x1, double y0, double y1, double tolerance, int subdivisions) {
    const int k = subdivisions;
    const double width = (x1 - x0) / k;
    const double height = (y1 - y0) / k;
    corners_.resize(static_cast<size_t>(k + 1) * static_cast<size_t>(k + 1));
    const auto corner = [&](int i, int j) -> double& {
      return corners_[static_cast<size_t>(j) * static_cast<size_t>(k + 1) + static_cast<size_t>(i)];
    };
    for (int j = 0; j <= k; ++j) {
      for (int i = 0; i <= k; ++i) corner(i, j) = evaluate(x0 + i * width, y0 + j * height);
    }
    // The error of a jump collects along a curve through about k sub-cells, not k².
    const double sub_tolerance = tolerance / k;
    double mass = 0.0;
    for (int j = 0; j < k; ++j) {
      for (int i = 0; i < k; ++i) {
        const double sx0 = x0 + i * width;
        const double sy0 = y0 + j * height;
        const Rectangle sub{sx0, sx0 + width, sy0, sy0 + height};
        const Values values{corner(i, j), corner(i + 1, j), corner(i, j + 1), corner(i + 1, j + 1),
                            evaluate(sx0 + 0.5 * width, sy0 + 0.5 * height)};
        mass += refine(sub, values, sub_tolerance, 0);
      }
    }
    return mass;
  }

  size_t invalid_value_count() const { return invalid_value_count_; }

 private:
  struct Rectangle {
    double x0, x1, y0, y1;
  };
  // Density at a rectangle's corners (x0y0, x1y0, x0y1, x1y1) and centre.
  struct Values {
    double f00, f10, f01, f11, centre;
  };

  double evaluate(double x, double y) {
    const double value = density_(x, y);
    if (!std::isfinite(value) || value < 0.0) {
      ++invalid_value_count_;
      return 0.0;
    }
    return value;
  }

  double refine(const Rectangle& r, const Values& v, double tolerance, int depth) {
    const double area = (r.x1 - r.x0) * (r.y1 - r.y0);
    const double midpoint = v.centre * area;
    const double trapezoid = 0.25 * (v.f00 + v.f10 + v.f01 + v.f11) * area;
    if (depth >= settings_.max_refinement_depth || std::fabs(midpoint - trapezoid) <= tolerance) {
      return (2.0 * midpoint + trapezoid) / 3.0;
    }
    const double xm = 0.5 * (r.x0 + r.x1);
    const double ym = 0.5 * (r.y0 + r.y1);
    const double bottom = evaluate(xm, r.y0);
    const double top = evaluate(xm, r.y1);
    const double left = evaluate(r.x0, ym);
    const double right = evaluate(r.x1, ym);
    const auto centre_of = [&](double cx0, double cx1, double cy0, double cy1) {
      return evaluate(0.5 * (cx0 + cx1), 0.5 * (cy0 + cy1));
    };
    const double half_tolerance = 0.5 * tolerance;
    return refine({r.x0, xm, r.y0, ym},
                  {v.f00, bottom, left, v.centre, centre_of(r.x0, xm, r.y0, ym)}, half_tolerance,
                  depth + 1) +
           refine({xm, r.x1, r.y0, ym},
                  {bottom, v.f10, v.centre, right, centre_of(xm, r.x1, r.y0, ym)}, half_tolerance,
                  depth + 1) +
           refine({r.x0, xm, ym, r.y1}, {left, v.centre, v.f01, top, centre_of(r.x0, xm, ym, r.y1)},
                  half_tolerance, depth + 1) +
           refine({xm, r.x1, ym, r.y1},
                  {v.centre, right, top, v.f11, centre_of(xm, r.x1, ym, r.y1)}, half_tolerance,
                  depth + 1);
  }

  const ParameterDensity& density_;
  const Chi2Settings& settings_;
  std::vector<double> corners_;
  size_t invalid_value_count_ = 0;
};

// ∫density over a grid's rectangle, without the per-cell bookkeeping.
inline double integrate_region(const ParameterDensity& density, const ParameterGrid& grid,
                               const Chi2Settings& settings, size_t* invalid_value_count) {
  CellIntegrator integrator(density, settings);
  const double tolerance =
      settings.integration_tolerance / static_cast<double>(settings.sample_count);
  double total = 0.0;
  for (int j = 0; j < grid.y_bins; ++j) {
    for (int i = 0; i < grid.x_bins; ++i) {
      const double x0 = grid.x_lower + i * grid.cell_width();
      const double y0 = grid.y_lower + j * grid.cell_height();
      total += integrator.integrate(x0, x0 + grid.cell_width(), y0, y0 + grid.cell_height(),
                                    tolerance, settings.integration_subdivisions);
    }
  }
  *invalid_value_count += integrator.invalid_value_count();
  return total;
}

// Integrates the density per cell, pools, and fills in the χ² part of `result` from the
// observed counts (result's sample and rejection counts must already be set).
inline void evaluate_chi2(const ParameterDensity& density, const ParameterGrid& grid,
                          const std::vector<CellCount>& observed, const Chi2Settings& settings,
                          Chi2Result& result) {
  // A cell that integrates to 0 but holds a sample with positive pdf is one where the pdf's
  // support only pokes in between the integrator's points (a spherical triangle's vertex);
  // it is integrated again this many times finer.
  constexpr int kRetrySubdivisionFactor = 8;
  const double n = static_cast<double>(settings.sample_count);
  const double tolerance = settings.integration_tolerance / n;
  CellIntegrator integrator(density, settings);

  struct Term {
    double observed, expected;
  };
  std::vector<Term> terms;
  terms.reserve(grid.cell_count() + 1);
  double pooled_observed = 0.0;
  double pooled_expected = 0.0;
  const auto add = [&](double observed_count, double expected_count) {
    if (expected_count < settings.min_expected_count) {
      pooled_observed += observed_count;
      pooled_expected += expected_count;
      ++result.pooled_cell_count;
    } else {
      terms.push_back({observed_count, expected_count});
    }
  };

  double integral = 0.0;
  for (int j = 0; j < grid.y_bins; ++j) {
    for (int i = 0; i < grid.x_bins; ++i) {
      const double x0 = grid.x_lower + i * grid.cell_width();
      const double x1 = x0 + grid.cell_width();
      const double y0 = grid.y_lower + j * grid.cell_height();
      const double y1 = y0 + grid.cell_height();
      const CellCount& count = observed[grid.cell_index(i, j)];
      double mass =
          integrator.integrate(x0, x1, y0, y1, tolerance, settings.integration_subdivisions);
      if (mass == 0.0) {
        // Samples where the pdf is zero are the sampler's fault; the others show the pdf is
        // not zero here after all.
        result.count_in_zero_pdf_cells += count.with_invalid_pdf;
        const uint32_t valid_samples = count.samples - count.with_invalid_pdf;
        if (valid_samples == 0) continue;
        mass = integrator.integrate(x0, x1, y0, y1, tolerance,
                                    kRetrySubdivisionFactor * settings.integration_subdivisions);
        integral += mass;
        add(valid_samples, n * mass);
        continue;
      }
      integral += mass;
      add(count.samples, n * mass);
    }
  }
  result.count_invalid_pdf_values += integrator.invalid_value_count();
  result.pdf_integral += integral;

  // The rejected samples are one more outcome of the multinomial, expected n(1 - ∫pdf). A
  // full pdf expects none (its numerical integral may miss 1 by a few 1e-5, which must not
  // turn into an expected count).
  const double expected_rejected =
      settings.pdf_is_full ? 0.0 : n * std::max(0.0, 1.0 - result.pdf_integral);
  add(static_cast<double>(result.count_rejected), expected_rejected);

  // The pool joins the χ² as one cell; if it is still too small, it is merged into the
  // smallest regular cell so every term keeps its expected count ≥ the minimum.
  if (pooled_expected >= settings.min_expected_count) {
    terms.push_back({pooled_observed, pooled_expected});
  } else if ((pooled_expected > 0.0 || pooled_observed > 0.0) && !terms.empty()) {
    const auto smallest =
        std::min_element(terms.begin(), terms.end(),
                         [](const Term& a, const Term& b) { return a.expected < b.expected; });
    smallest->observed += pooled_observed;
    smallest->expected += pooled_expected;
  }

  double statistic = 0.0;
  for (const Term& term : terms) {
    const double difference = term.observed - term.expected;
    statistic += difference * difference / term.expected;
  }
  result.statistic = statistic;
  // The counts sum to n, which removes one degree of freedom.
  result.degrees_of_freedom = static_cast<int>(terms.size()) - 1;
  result.p_value = result.degrees_of_freedom > 0
                       ? stats::chi2_survival(statistic, result.degrees_of_freedom)
                       : std::numeric_limits<double>::quiet_NaN();
}

inline bool is_valid_pdf_at_sample(float pdf) {
  return std::isfinite(pdf) && pdf > 0.0f;
}

}  // namespace detail

// Samples directions, histograms them over (cosθ, φ) about options.pole and runs the χ² test
// against `pdf` (solid-angle density of world directions).
inline Chi2Result chi2_test_directions(const DirectionSampleFunction& sample,
                                       const DirectionPdfFunction& pdf,
                                       const DirectionChi2Options& options = {}) {
  // Directions are float; cosθ this close outside the range is rounding, not a bug.
  constexpr double kRangeTolerance = 1e-6;
  // Unit length within float rounding of a normalised vector (and then some).
  constexpr float kUnitTolerance = 1e-4f;

  Chi2Result result;
  result.sample_count = options.sample_count;
  result.pdf_is_full = options.pdf_is_full;

  const Frame frame(glm::normalize(options.pole));
  const detail::ParameterGrid grid{
      options.cos_theta_lower, options.cos_theta_upper, 0.0,
      detail::kTwoPiDouble,    options.cos_theta_bins,  options.phi_bins};
  std::vector<detail::CellCount> observed(grid.cell_count());

  Sampler sampler(options.seed, 0, 0);
  for (size_t i = 0; i < options.sample_count; ++i) {
    const std::optional<vec3> direction = sample(sampler.next_2d());
    if (!direction) {
      ++result.count_rejected;
      continue;
    }
    if (!is_finite(*direction) || std::fabs(glm::length(*direction) - 1.0f) > kUnitTolerance) {
      ++result.count_outside_domain;
      continue;
    }
    const bool valid_pdf = detail::is_valid_pdf_at_sample(pdf(*direction));
    if (!valid_pdf) ++result.count_invalid_pdf_at_samples;

    const vec3 local = frame.to_local(*direction);
    const double cos_theta = std::clamp(static_cast<double>(local.z), -1.0, 1.0);
    if (cos_theta < grid.x_lower - kRangeTolerance || cos_theta > grid.x_upper + kRangeTolerance) {
      ++result.count_outside_histogram;
      continue;
    }
    double phi = std::atan2(static_cast<double>(local.y), static_cast<double>(local.x));
    if (phi < 0.0) phi += detail::kTwoPiDouble;
    const int cos_bin = grid.bin_of(cos_theta, grid.x_lower, grid.x_upper, grid.x_bins);
    const int phi_bin = grid.bin_of(phi, grid.y_lower, grid.y_upper, grid.y_bins);
    detail::CellCount& cell = observed[grid.cell_index(cos_bin, phi_bin)];
    ++cell.samples;
    if (!valid_pdf) ++cell.with_invalid_pdf;
  }

  // dω = dcosθ dφ, so the density over (cosθ, φ) is the solid-angle pdf itself.
  const detail::ParameterDensity density = [&](double cos_theta, double phi) {
    const double sin_theta = std::sqrt(std::max(0.0, 1.0 - cos_theta * cos_theta));
    const vec3 local(static_cast<float>(sin_theta * std::cos(phi)),
                     static_cast<float>(sin_theta * std::sin(phi)), static_cast<float>(cos_theta));
    return static_cast<double>(pdf(frame.to_world(local)));
  };

  // The pdf must vanish where the histogram does not look.
  const auto integrate_band = [&](double lower, double upper) {
    if (!(upper > lower)) return 0.0;
    const detail::ParameterGrid band{lower, upper, 0.0, detail::kTwoPiDouble, 32, 64};
    return detail::integrate_region(density, band, options, &result.count_invalid_pdf_values);
  };
  // The bands stop kRangeTolerance short of the histogram: the integrator evaluates a cell's
  // edges, and a pdf that is positive on the range's own boundary is not mass outside it.
  result.pdf_integral_outside_histogram =
      integrate_band(-1.0, options.cos_theta_lower - kRangeTolerance) +
      integrate_band(options.cos_theta_upper + kRangeTolerance, 1.0);
  result.pdf_integral = result.pdf_integral_outside_histogram;

  detail::evaluate_chi2(density, grid, observed, options, result);
  return result;
}

// Samples points, histograms them over the rectangle [lower, upper] and runs the χ² test
// against `pdf` (density per unit area). For a sampler of barycentrics, map them to a point
// of a concrete triangle first.
inline Chi2Result chi2_test_points_2d(const PointSampleFunction& sample,
                                      const PointPdfFunction& pdf,
                                      const PointChi2Options& options = {}) {
  Chi2Result result;
  result.sample_count = options.sample_count;
  result.pdf_is_full = options.pdf_is_full;

  const detail::ParameterGrid grid{options.lower.x, options.upper.x, options.lower.y,
                                   options.upper.y, options.x_bins,  options.y_bins};
  std::vector<detail::CellCount> observed(grid.cell_count());

  Sampler sampler(options.seed, 0, 0);
  for (size_t i = 0; i < options.sample_count; ++i) {
    const std::optional<vec2> point = sample(sampler.next_2d());
    if (!point) {
      ++result.count_rejected;
      continue;
    }
    const double x = point->x;
    const double y = point->y;
    if (!std::isfinite(x) || !std::isfinite(y) || x < grid.x_lower || x > grid.x_upper ||
        y < grid.y_lower || y > grid.y_upper) {
      ++result.count_outside_domain;
      continue;
    }
    const bool valid_pdf = detail::is_valid_pdf_at_sample(pdf(*point));
    if (!valid_pdf) ++result.count_invalid_pdf_at_samples;
    const int x_bin = grid.bin_of(x, grid.x_lower, grid.x_upper, grid.x_bins);
    const int y_bin = grid.bin_of(y, grid.y_lower, grid.y_upper, grid.y_bins);
    detail::CellCount& cell = observed[grid.cell_index(x_bin, y_bin)];
    ++cell.samples;
    if (!valid_pdf) ++cell.with_invalid_pdf;
  }

  const detail::ParameterDensity density = [&](double x, double y) {
    return static_cast<double>(pdf(vec2(static_cast<float>(x), static_cast<float>(y))));
  };
  detail::evaluate_chi2(density, grid, observed, options, result);
  return result;
}

}  // namespace gibench::testing
