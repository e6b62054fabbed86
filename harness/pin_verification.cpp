#include "harness/pin_verification.h"

#include <fmt/format.h>

#include <cmath>

#include "algorithms/registry.h"
#include "common/counted.h"
#include "common/input_error.h"
#include "common/statistics.h"
#include "common/stopwatch.h"
#include "harness/pinned_reference.h"
#include "harness/render_job.h"

namespace gibench {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct MeanAndError {
  double mean = 0.0, standard_error = 0.0;
};

// The mean over pixels and channels and its standard error from per-pixel variances of the
// mean, the three channels of a pixel bounded as perfectly correlated (pin_verification.h).
MeanAndError image_mean(const RgbImage& mean, const RgbImage& variance_of_mean) {
  MeanAndError out;
  double variance = 0.0;
  for (size_t i = 0; i < mean.pixels.size(); ++i) {
    double sigma = 0.0;
    for (int c = 0; c < 3; ++c) {
      out.mean += mean.pixels[i][c];
      sigma += std::sqrt(std::max(variance_of_mean.pixels[i][c], 0.0));
    }
    variance += (sigma / 3.0) * (sigma / 3.0);
  }
  const double pixels = static_cast<double>(mean.pixels.size());
  out.mean /= 3.0 * pixels;
  out.standard_error = std::sqrt(variance) / pixels;
  return out;
}

RgbImage variance_of_mean_image(const Film& film) {
  RgbImage out(film.width(), film.height());
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) out.at(x, y) = film.variance_of_mean(x, y);
  return out;
}

// The |t| whose two-sided p-value under Student's t is that of |z| = kMeanZLimit under the
// normal distribution (bisection: the p-value falls with |t|).
double student_t_limit(double degrees_of_freedom) {
  const double level = stats::normal_two_sided_p(kMeanZLimit);
  double low = kMeanZLimit, high = 1e6;
  for (int i = 0; i < 200; ++i) {
    const double middle = 0.5 * (low + high);
    (stats::student_t_two_sided_p(middle, degrees_of_freedom) > level ? low : high) = middle;
  }
  return high;
}

std::string setting_text(const json& value) {
  return value.is_string() ? value.get<std::string>() : value.dump();
}

}  // namespace

bool PinVerdict::agrees() const {
  return mean.passed && (!pixel_test_applied || pixel_gate.passed);
}

std::string PinVerdict::summary_line() const {
  std::string passes_text = fmt::format("{}", passes.empty() ? 0 : passes.front());
  for (uint64_t p : passes)
    if (p != passes.front()) {
      passes_text = "~" + passes_text;
      break;
    }
  std::string line = fmt::format(
      "{} {} ({} vs {}, {} x {} {}, {:.1f} s): ", agrees() ? "agrees  " : "DISAGREES",
      folder.filename().string(), pinned_algorithm, fresh_algorithm, counted(seeds.size(), "seed"),
      passes_text, passes_text == "1" ? "pass" : "passes", seconds);
  line += fmt::format("pixels {} ({}), ", pixel_gate.measured,
                      pixel_test_applied ? pixel_gate.criterion : pixel_test_skipped_because);
  const bool t = mean.degrees_of_freedom > 0;
  line += fmt::format(
      "image mean {:.6g} vs pinned {:.6g} ({:+.3f} %, se {:.2g} by {} / {:.2g} pinned, {} = "
      "{:.2f}, |{}| <= {:.3g}{})",
      mean.fresh, mean.pinned, 100.0 * mean.relative_difference, mean.fresh_standard_error,
      mean.fresh_error_source, mean.pinned_standard_error, t ? "t" : "z", mean.z, t ? "t" : "z",
      mean.limit,
      t ? fmt::format(" at {} degrees of freedom", mean.degrees_of_freedom) : std::string());
  return line;
}

json PinVerdict::to_json() const {
  json out = {{"pin", folder.string()},
              {"scene", scene_file.string()},
              {"pinned_algorithm", pinned_algorithm},
              {"fresh_algorithm", fresh_algorithm},
              {"fresh_settings", fresh_settings},
              {"seeds", seeds},
              {"passes", passes},
              {"seconds", seconds},
              {"agrees", agrees()},
              {"image_mean",
               {{"pinned", mean.pinned},
                {"pinned_standard_error", mean.pinned_standard_error},
                {"fresh", mean.fresh},
                {"fresh_standard_error", mean.fresh_standard_error},
                {"fresh_error_source", mean.fresh_error_source},
                {"fresh_film_standard_error", mean.fresh_film_standard_error},
                {"relative_difference", mean.relative_difference},
                {"z", mean.z},
                {"limit", mean.limit},
                {"degrees_of_freedom", mean.degrees_of_freedom},
                {"passed", mean.passed}}}};
  out["pixel_test"] = pixel_gate.record;
  out["pixel_test"]["passed"] = pixel_gate.passed;
  out["pixel_test"]["gated"] = pixel_test_applied;
  if (!pixel_test_applied) out["pixel_test"]["not_gated_because"] = pixel_test_skipped_because;
  return out;
}

std::vector<fs::path> pins_to_verify(const fs::path& pinned_folder, const PinSelection& selection,
                                     const fs::path& source_dir) {
  const std::vector<fs::path> all = list_pin_folders(pinned_folder);
  if (all.empty())
    throw InputError(pinned_folder.string(), "",
                     "holds no pinned references (folders with a provenance.json); make one "
                     "with `gibench reference --scene S --pin --spp N`");
  std::vector<fs::path> wanted;
  for (const fs::path& scene : selection.scenes)
    wanted.push_back(fs::weakly_canonical(fs::absolute(scene)));
  std::vector<fs::path> chosen;
  std::vector<bool> scene_found(wanted.size(), false);
  for (const fs::path& folder : all) {
    const Reference pin = read_pin_folder(folder);
    if (selection.resolution &&
        *selection.resolution != std::make_pair(pin.mean.width, pin.mean.height))
      continue;
    const fs::path scene = fs::weakly_canonical(fs::absolute(pinned_scene_file(pin, source_dir)));
    bool chosen_scene = wanted.empty();
    for (size_t i = 0; i < wanted.size(); ++i)
      if (wanted[i] == scene) chosen_scene = scene_found[i] = true;
    if (chosen_scene) chosen.push_back(folder);
  }
  const std::string at =
      selection.resolution
          ? fmt::format(" at {}x{}", selection.resolution->first, selection.resolution->second)
          : std::string();
  for (size_t i = 0; i < wanted.size(); ++i)
    if (!scene_found[i])
      throw InputError(selection.scenes[i].string(), "",
                       "has no pinned reference" + at + " in " + pinned_folder.string() +
                           "; make one with `gibench reference --scene " +
                           selection.scenes[i].string() + " --pin --spp N`");
  if (chosen.empty())
    throw InputError(pinned_folder.string(), "", "holds no pinned reference" + at);
  return chosen;
}

ResolvedPin resolve_pin_for_verification(const fs::path& folder, const fs::path& source_dir) {
  ResolvedPin resolved;
  resolved.pin = read_pin_folder(folder);
  resolved.scene_file = pinned_scene_file(resolved.pin, source_dir);
  if (!fs::is_regular_file(resolved.scene_file))
    throw InputError(resolved.pin.provenance_file.string(), "scene_file",
                     "names " + resolved.scene_file.string() +
                         ", which does not exist: restore the scene or remove the pin");
  check_pin_matches_scene(resolved.pin, resolved.scene_file);
  return resolved;
}

PinVerdict verify_pin(const ResolvedPin& resolved, const VerifyOptions& options) {
  if (options.samples_per_pixel.has_value() == options.seconds.has_value())
    throw InputError("gibench reference --verify", "", "give exactly one of --spp N and --time S");
  const Reference& pin = resolved.pin;
  const json& provenance = pin.provenance;
  PinVerdict verdict;
  verdict.folder = pin.folder;
  verdict.scene_file = resolved.scene_file;
  verdict.pinned_algorithm = provenance.at("algorithm").value("name", "");

  RenderRequest render;
  render.scene_file = resolved.scene_file;
  render.resolution = std::make_pair(pin.mean.width, pin.mean.height);
  render.threads = options.threads;
  uint64_t pinned_seed = 0, pinned_samples = 0;
  if (verdict.pinned_algorithm == "closed_form") {
    render.algorithm = provenance.value("scene_reference_algorithm", "path");
    // The closed form is the limit of unlimited bounces (closed_form_reference.h).
    for (const SettingSpec& spec : find_algorithm(render.algorithm).info().settings)
      if (spec.name == "max_bounces") render.settings["max_bounces"] = "-1";
  } else {
    render.algorithm = verdict.pinned_algorithm;
    const json settings = provenance.at("algorithm").value("settings", json::object());
    for (const auto& [key, value] : settings.items()) render.settings[key] = setting_text(value);
    if (provenance.value("seed", json()).is_number_unsigned())
      pinned_seed = provenance.at("seed").get<uint64_t>();
    if (provenance.value("passes", json()).is_number_unsigned())
      pinned_samples = provenance.at("passes").get<uint64_t>();
  }
  const AlgorithmInfo info = find_algorithm(render.algorithm).info();
  verdict.fresh_algorithm = info.name;
  // Passes that are independent samples give a film variance that is a variance of the mean.
  const bool film_variance_is_sound = info.pass_is_sample_per_pixel;
  const size_t seed_count =
      options.seeds.value_or(film_variance_is_sound ? kSeedsForFilmVariance : kSeedsForSpread);
  if (seed_count < (film_variance_is_sound ? 1u : 3u))
    throw InputError("--seeds", std::to_string(seed_count),
                     film_variance_is_sound
                         ? "give at least one seed"
                         : "a pin made with '" + info.name +
                               "' is judged by the spread of the seeds' image means: give at "
                               "least 3");

  std::vector<Film> films;
  std::vector<double> seed_means;
  const Stopwatch stopwatch;
  for (size_t k = 0; k < seed_count; ++k) {
    render.seed = pinned_seed + 1 + k;  // independent of the pin's own seed
    if (options.samples_per_pixel)
      render.budget.samples_per_pixel = options.samples_per_pixel;
    else
      render.budget.seconds = *options.seconds / static_cast<double>(seed_count);
    RenderOutcome outcome = run_render(render);
    if (outcome.failed)
      throw std::runtime_error("the fresh render of " + pin.folder.string() +
                               " failed: " + outcome.record["failure"].get<std::string>());
    if (verdict.fresh_settings.is_null()) verdict.fresh_settings = outcome.record["algorithm"];
    verdict.seeds.push_back(render.seed);
    verdict.passes.push_back(outcome.record["passes"].get<uint64_t>());
    seed_means.push_back(
        image_mean(mean_image(*outcome.film), RgbImage(pin.mean.width, pin.mean.height)).mean);
    films.push_back(std::move(*outcome.film));
  }
  verdict.seconds = stopwatch.seconds();
  const Film pooled =
      film_variance_is_sound && pinned_samples > 1
          ? with_reference_sample_variance(pool_films(films), pin.variance_of_mean, pinned_samples)
          : pool_films(films);

  // Computed for every pin; it decides only where the film variance is a variance of the mean.
  const ConsistencyGateSpec spec;
  verdict.pixel = pixel_z_test(pooled, pin.mean, pin.variance_of_mean, spec);
  verdict.pixel_gate = consistency_gate(verdict.pixel, spec);
  verdict.pixel_test_applied = film_variance_is_sound;
  if (!film_variance_is_sound)
    verdict.pixel_test_skipped_because =
        "not gated: " + info.name + "'s film variance is not a variance of the mean";

  ImageMeanTest& mean = verdict.mean;
  const MeanAndError pinned = image_mean(pin.mean, pin.variance_of_mean);
  const MeanAndError fresh = image_mean(mean_image(pooled), variance_of_mean_image(pooled));
  mean.pinned = pinned.mean;
  mean.pinned_standard_error = pinned.standard_error;
  mean.fresh = fresh.mean;
  mean.fresh_film_standard_error = fresh.standard_error;
  if (film_variance_is_sound) {
    mean.fresh_standard_error = fresh.standard_error;
    mean.fresh_error_source = "film variance";
  } else {
    double sum = 0.0, squares = 0.0;
    for (double m : seed_means) sum += m;
    const double average = sum / static_cast<double>(seed_means.size());
    for (double m : seed_means) squares += (m - average) * (m - average);
    const double k = static_cast<double>(seed_means.size());
    // The larger of the spread and the film's figure: with few seeds the spread can come out
    // small by chance (docs/references.md, "SPPM pins", measured the two to agree).
    const double spread = std::sqrt(squares / (k - 1.0) / k);
    mean.fresh_standard_error = std::max(spread, mean.fresh_film_standard_error);
    mean.fresh_error_source =
        spread >= mean.fresh_film_standard_error
            ? fmt::format("spread of {} (film variance: {:.2g})",
                          counted(seed_means.size(), "seed"), mean.fresh_film_standard_error)
            : fmt::format("film variance (spread of {}: {:.2g})",
                          counted(seed_means.size(), "seed"), spread);
  }
  const double difference = mean.fresh - mean.pinned;
  mean.relative_difference = mean.pinned != 0.0 ? difference / std::fabs(mean.pinned) : difference;
  const double error = std::hypot(mean.fresh_standard_error, mean.pinned_standard_error);
  mean.z = error > 0.0 ? difference / error
                       : (difference != 0.0 ? std::copysign(INFINITY, difference) : 0.0);
  if (!film_variance_is_sound) {
    // The standard error itself comes from few seeds: Student's t with K − 1 degrees of
    // freedom, at the normal limit's two-sided level.
    mean.degrees_of_freedom = seed_count - 1;
    mean.limit = student_t_limit(static_cast<double>(mean.degrees_of_freedom));
  }
  mean.passed = std::fabs(mean.z) <= mean.limit;
  return verdict;
}

}  // namespace gibench
