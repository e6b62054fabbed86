#include "harness/gate_consistency.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/statistics.h"

namespace gibench {

namespace {
constexpr size_t kWorstPixels = 5;
}

Film pool_films(const std::vector<Film>& films) {
  if (films.empty()) throw std::invalid_argument("pool_films: no films");
  Film pooled(films[0].width(), films[0].height());
  for (const Film& film : films) {
    if (film.width() != pooled.width() || film.height() != pooled.height())
      throw std::invalid_argument("pool_films: films of different sizes");
    for (int y = 0; y < film.height(); ++y) {
      for (int x = 0; x < film.width(); ++x) {
        const PixelAccumulator& from = film.pixel(x, y);
        PixelAccumulator& to = pooled.pixel(x, y);
        for (int c = 0; c < 3; ++c) {
          to.sum[c] += from.sum[c];
          to.sum_of_squares[c] += from.sum_of_squares[c];
        }
        to.samples += from.samples;
        to.nonfinite_samples += from.nonfinite_samples;
      }
    }
  }
  return pooled;
}

const char* z_test_variance_name(ZTestVariance source) {
  return source == ZTestVariance::SeedMeans ? "seed means" : "film samples";
}

Film seed_mean_film(const std::vector<Film>& films) {
  if (films.empty()) throw std::invalid_argument("seed_mean_film: no films");
  Film out(films[0].width(), films[0].height());
  for (const Film& film : films) {
    if (film.width() != out.width() || film.height() != out.height())
      throw std::invalid_argument("seed_mean_film: films of different sizes");
    for (int y = 0; y < film.height(); ++y) {
      for (int x = 0; x < film.width(); ++x) {
        const dvec3 mean = film.mean(x, y);
        PixelAccumulator& to = out.pixel(x, y);
        for (int c = 0; c < 3; ++c) {
          to.sum[c] += mean[c];
          to.sum_of_squares[c] += mean[c] * mean[c];
        }
        to.samples += 1;
        to.nonfinite_samples += film.pixel(x, y).nonfinite_samples;
      }
    }
  }
  return out;
}

Film with_reference_sample_variance(const Film& pooled, const RgbImage& reference_variance_of_mean,
                                    uint64_t reference_samples) {
  Film out = pooled;
  const double n_reference = static_cast<double>(reference_samples);
  for (int y = 0; y < out.height(); ++y) {
    for (int x = 0; x < out.width(); ++x) {
      PixelAccumulator& p = out.pixel(x, y);
      if (p.samples < 2) continue;
      const double n = static_cast<double>(p.samples);
      const dvec3 own = pooled.sample_variance(x, y);
      for (int c = 0; c < 3; ++c) {
        const double reference = n_reference * reference_variance_of_mean.at(x, y)[c];
        if (reference > own[c])
          p.sum_of_squares[c] = reference * (n - 1.0) + p.sum[c] * p.sum[c] / n;
      }
    }
  }
  return out;
}

ZTestOutcome pixel_z_test(const Film& test, const RgbImage& reference_mean,
                          const RgbImage& reference_variance_of_mean,
                          const ConsistencyGateSpec& spec, ZTestVariance source) {
  if (test.width() != reference_mean.width || test.height() != reference_mean.height ||
      reference_variance_of_mean.width != reference_mean.width ||
      reference_variance_of_mean.height != reference_mean.height)
    throw std::invalid_argument(fmt::format("Z-test: image is {}x{}, reference is {}x{}",
                                            test.width(), test.height(), reference_mean.width,
                                            reference_mean.height));
  ZTestOutcome out;
  out.variance_source = source;
  const int w = test.width(), h = test.height();
  out.tests = static_cast<size_t>(w) * static_cast<size_t>(h) * 3;
  out.alpha_per_test = stats::sidak_alpha(spec.alpha, out.tests);
  ZTestMaps& maps = out.maps;
  maps.image = mean_image(test);
  maps.reference = reference_mean;
  maps.variance = maps.error = maps.p_value = RgbImage(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const dvec3 mean = test.mean(x, y);
      const dvec3 sample_variance = test.sample_variance(x, y);
      const double n = static_cast<double>(std::max<uint64_t>(test.pixel(x, y).samples, 1));
      for (int c = 0; c < 3; ++c) {
        // var_test/n + var_ref/n_ref (docs/testing.md); the reference stores the latter.
        const double own = std::max(sample_variance[c], spec.variance_floor) / n;
        const double variance = own + std::max(reference_variance_of_mean.at(x, y)[c], 0.0);
        const double error = mean[c] - reference_mean.at(x, y)[c];
        const double statistic = error / std::sqrt(variance);
        double p = 0.0;
        if (source == ZTestVariance::FilmSamples || n < 2.0) {
          p = stats::normal_two_sided_p(statistic);
        } else {
          const double degrees_of_freedom = variance * variance / (own * own / (n - 1.0));
          p = stats::student_t_two_sided_p(statistic, degrees_of_freedom);
        }
        maps.variance.at(x, y)[c] = variance;
        maps.error.at(x, y)[c] = error;
        maps.p_value.at(x, y)[c] = p;
        if (p > out.alpha_per_test) ++out.passed;
        if (out.worst.size() < kWorstPixels || p < out.worst.back().p_value) {
          if (out.worst.size() == kWorstPixels) out.worst.pop_back();
          const ZTestPixel pixel{x, y, c, mean[c], reference_mean.at(x, y)[c], std::sqrt(variance),
                                 p};
          out.worst.insert(std::upper_bound(out.worst.begin(), out.worst.end(), pixel,
                                            [](const ZTestPixel& a, const ZTestPixel& b) {
                                              return a.p_value < b.p_value;
                                            }),
                           pixel);
        }
      }
    }
  }
  out.pass_fraction = static_cast<double>(out.passed) / static_cast<double>(out.tests);
  return out;
}

GateResult consistency_gate(const ZTestOutcome& outcome, const ConsistencyGateSpec& spec) {
  GateResult result;
  result.gate = "consistency";
  result.passed = outcome.pass_fraction >= spec.pass_fraction;
  result.measured =
      fmt::format("{:.2f}% of {} pixel tests pass", 100.0 * outcome.pass_fraction, outcome.tests);
  result.criterion = fmt::format(
      ">= {:.2f}% with p > {:.3g}{}", 100.0 * spec.pass_fraction, outcome.alpha_per_test,
      outcome.variance_source == ZTestVariance::SeedMeans ? " (t over the seeds)" : "");
  result.record = {{"variance_source", z_test_variance_name(outcome.variance_source)},
                   {"tests", outcome.tests},
                   {"passed", outcome.passed},
                   {"pass_fraction", outcome.pass_fraction},
                   {"alpha", spec.alpha},
                   {"alpha_per_test", outcome.alpha_per_test},
                   {"required_pass_fraction", spec.pass_fraction},
                   {"variance_floor", spec.variance_floor}};
  nlohmann::json worst = nlohmann::json::array();
  for (const ZTestPixel& p : outcome.worst)
    worst.push_back({{"x", p.x},
                     {"y", p.y},
                     {"channel", p.channel},
                     {"value", p.value},
                     {"reference", p.reference},
                     {"standard_error", p.standard_error},
                     {"p_value", p.p_value}});
  result.record["smallest_p_values"] = worst;
  return result;
}

}  // namespace gibench
