#include "harness/check_runner.h"

#include <fmt/format.h>
#include <tbb/info.h>
#include <unistd.h>

#include <cstdio>
#include <set>
#include <stdexcept>

#include "algorithms/registry.h"
#include "common/accel.h"
#include "common/content_hash.h"
#include "common/counted.h"
#include "common/image_io.h"
#include "common/input_error.h"
#include "common/metrics.h"
#include "common/stopwatch.h"
#include "harness/check_baselines.h"
#include "harness/gate_aggregate.h"
#include "harness/gate_baseline_comparison.h"
#include "harness/gate_consistency.h"
#include "harness/gate_convergence.h"
#include "harness/gate_sensitivity.h"
#include "harness/interrupt.h"
#include "harness/progress_meter.h"
#include "harness/reference_store.h"
#include "harness/render_job.h"
#include "harness/render_session.h"

namespace gibench {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The failure maps, in ZTestMaps order.
constexpr const char* kMapNames[] = {"image", "reference", "variance", "error", "p_value"};

// An image as a film of one sample per pixel, so write_exr writes exactly its values.
Film film_of(const RgbImage& image) {
  Film film(image.width, image.height);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      PixelAccumulator& p = film.pixel(x, y);
      for (int c = 0; c < 3; ++c) p.sum[c] = image.at(x, y)[c];
      p.samples = 1;
    }
  }
  return film;
}

// What one seed's progressive run left behind.
struct SeedRun {
  uint64_t seed = 0;
  std::optional<Film> film;
  std::map<uint64_t, double> corrected_rel_mse;  // per checkpoint (passes)
  std::map<uint64_t, ImageMetrics> metrics;
  std::vector<double> residual_history;
  uint64_t nonfinite = 0;
};

double metric_value(const ImageMetrics& m, const std::string& metric) {
  if (metric == "rel_mse") return m.rel_mse;
  if (metric == "mse") return m.mse;
  if (metric == "mape") return m.mape;
  if (metric == "rel_mse_trimmed") return m.rel_mse_trimmed;
  // The suite parser accepts only the names above; anything else is a bug, not a default.
  throw std::logic_error("metric_value: unknown metric '" + metric + "'");
}

// Checkpoints: 1, 2, 4, … up to the case's samples, the samples themselves and the error
// budget (the matrix runner's geometric schedule, plus what the gates ask for).
std::set<uint64_t> checkpoints_of(const CheckCase& c) {
  std::set<uint64_t> points;
  for (uint64_t n = 1; n < c.samples; n *= 2) points.insert(n);
  points.insert(c.samples);
  if (c.error_at_budget) points.insert(c.error_at_budget->samples);
  return points;
}

// What a baseline is valid for: everything that decides the statistics except the seeds
// themselves (so a run with --seed-offset compares against the same baseline).
json case_identity(const CheckCase& c, const Scene& scene, const Settings& settings,
                   const Reference& reference) {
  return {{"scene_content_hash", scene_content_hash(scene)},
          {"algorithm", c.algorithm},
          {"settings", settings.to_json()},
          {"resolution", {scene.camera.width, scene.camera.height}},
          {"samples", c.samples},
          {"error_budget_samples",
           c.error_at_budget ? json(c.error_at_budget->samples) : json(nullptr)},
          {"error_metric", c.error_at_budget ? json(c.error_at_budget->metric) : json(nullptr)},
          {"seed_count", c.seeds.size()},
          {"reference_key", reference.provenance.value("key", "")}};
}

class CaseRunner {
 public:
  CaseRunner(const CheckSuite& suite, const CheckOptions& options, const AlgorithmFactory& factory,
             const Baselines& baselines)
      : suite_(suite), options_(options), factory_(factory), baselines_(baselines) {}

  // Runs the case; `fresh` receives what a new baseline for it would hold.
  CaseReport run(const CheckCase& c, std::optional<CaseBaseline>& fresh) {
    CaseReport report;
    report.name = c.name;
    report.algorithm = c.algorithm;
    const Stopwatch stopwatch;

    // Input problems (the suite itself is wrong) stop the whole check with exit code 2.
    const Scene scene = load_scene_for_render(c.scene, c.resolution);
    const AlgorithmInfo info = find_algorithm(c.algorithm).info();
    const FeatureSet missing = required_features(scene).missing_from(info.supported);
    if (!missing.empty())
      throw InputError(suite_.file.string(), c.json_path + ".algorithm",
                       "algorithm '" + c.algorithm + "' cannot model " + c.scene.string() +
                           ": it lacks " + join_feature_names(missing));
    const Settings settings = Settings::resolve_json(
        info.settings, c.settings, info.name, suite_.file.string(), c.json_path + ".settings");
    try {
      ReferenceRequest request;
      request.scene_file = c.scene;
      request.samples_per_pixel = suite_.reference_samples;
      request.resolution = c.resolution;
      request.seed = suite_.reference_seed;
      request.threads = options_.threads;
      request.pinned_folder = suite_.reference_pinned_folder;
      const Reference reference = obtain_reference(request, options_.store);
      const SceneView view(scene);

      std::vector<SeedRun> runs;
      for (uint64_t seed : c.seeds)
        runs.push_back(run_seed(c, view, settings, reference, seed + options_.seed_offset));
      evaluate(c, scene, settings, reference, runs, report, fresh);
    } catch (const InputError&) {
      throw;
    } catch (const std::exception& e) {
      report.error = e.what();
    }
    report.seconds = stopwatch.seconds();
    return report;
  }

 private:
  SeedRun run_seed(const CheckCase& c, const SceneView& view, const Settings& settings,
                   const Reference& reference, uint64_t seed) {
    SeedRun run;
    run.seed = seed;
    RenderSession session(view, factory_(c.algorithm), options_.threads);
    session.prepare(settings, seed);
    session.run(Budget::of_samples(c.samples), CheckpointSchedule::at(checkpoints_of(c)),
                [&](const RenderProgress& progress, const Film& film) {
                  const RgbImage mean = mean_image(film);
                  run.corrected_rel_mse[progress.passes] =
                      noise_corrected_rel_mse(mean, reference.mean, reference.variance_of_mean);
                  run.metrics[progress.passes] = compute_metrics(mean, reference.mean);
                });
    run.nonfinite = session.nonfinite_samples();
    const json stats = session.stats();
    if (stats.contains("residual_history"))
      run.residual_history = stats["residual_history"].get<std::vector<double>>();
    run.film.emplace(session.take_film());
    return run;
  }

  const CaseBaseline* stored_baseline(const CheckCase& c, const json& identity,
                                      std::string& why) const {
    const auto it = baselines_.cases.find(c.name);
    if (it == baselines_.cases.end()) {
      why = "no baseline for this case";
      return nullptr;
    }
    if (it->second.identity != identity) {
      why = "the baseline is stale (recorded for another configuration)";
      return nullptr;
    }
    return &it->second;
  }

  // Samples per pixel of the reference when it was rendered by the case's own estimator, whose
  // pass is one independent sample per pixel; else 0. Its per-sample variance is then the best
  // estimate of the case's spread (gate_consistency.h, gate_aggregate.h: heavy tails).
  static uint64_t same_estimator_reference_samples(const AlgorithmInfo& info,
                                                   const Reference& reference) {
    if (!info.pass_is_sample_per_pixel) return 0;
    const json algorithm = reference.provenance.value("algorithm", json::object());
    if (!algorithm.is_object() || algorithm.value("name", std::string()) != info.name) return 0;
    const json passes = reference.provenance.value("passes", json());
    return passes.is_number_unsigned() ? passes.get<uint64_t>() : 0;
  }

  struct ConsistencyInput {
    Film film;
    ZTestVariance source = ZTestVariance::FilmSamples;
  };

  // The film the Z-test reads (gate_consistency.h). Passes that are one independent sample
  // per pixel: the seeds' pooled film, its per-sample variance raised to the reference's where
  // the reference came from the same estimator. Any other pass: the seeds' means, since one
  // run's passes share a photon map or a radiosity solution and its film variance is not a
  // variance of the mean.
  static ConsistencyInput consistency_input(const AlgorithmInfo& info,
                                            const std::vector<Film>& films, const Film& pooled,
                                            const Reference& reference) {
    if (!info.pass_is_sample_per_pixel) return {seed_mean_film(films), ZTestVariance::SeedMeans};
    const uint64_t reference_samples = same_estimator_reference_samples(info, reference);
    if (reference_samples > 1)
      return {with_reference_sample_variance(pooled, reference.variance_of_mean, reference_samples),
              ZTestVariance::FilmSamples};
    return {pooled, ZTestVariance::FilmSamples};
  }

  void evaluate(const CheckCase& c, const Scene& scene, const Settings& settings,
                const Reference& reference, const std::vector<SeedRun>& runs, CaseReport& report,
                std::optional<CaseBaseline>& fresh) {
    std::vector<Film> films;
    std::vector<RgbImage> images;
    uint64_t nonfinite = 0;
    for (const SeedRun& run : runs) {
      films.push_back(*run.film);
      images.push_back(mean_image(*run.film));
      nonfinite += run.nonfinite;
    }
    const Film pooled = pool_films(films);
    const ConsistencyGateSpec consistency = c.consistency.value_or(ConsistencyGateSpec{});
    const AlgorithmInfo info = find_algorithm(c.algorithm).info();
    const ConsistencyInput input = consistency_input(info, films, pooled, reference);
    const ZTestOutcome z = pixel_z_test(input.film, reference.mean, reference.variance_of_mean,
                                        consistency, input.source);
    if (c.consistency) {
      report.gates.push_back(consistency_gate(z, consistency));
      report.gates.back().record["detectable_scale"] =
          detectable_scale_json(consistency_detectable_scale(
              input.film, reference.mean, reference.variance_of_mean, consistency, input.source));
    }
    const double reference_seed_variance_ratio =
        static_cast<double>(same_estimator_reference_samples(info, reference)) /
        static_cast<double>(c.samples);
    for (GateResult& g : aggregate_gates(c, suite_.file.string(), images, reference.mean,
                                         reference.variance_of_mean, reference_seed_variance_ratio))
      report.gates.push_back(std::move(g));

    json informational = json::object();
    if (c.convergence) {
      if (c.convergence->kind == ConvergenceGateSpec::Kind::MseSlope) {
        std::vector<std::pair<uint64_t, double>> points;
        for (uint64_t n = c.convergence->from_samples; n <= c.samples; n *= 2) {
          double sum = 0.0;
          for (const SeedRun& run : runs) sum += run.corrected_rel_mse.at(n);
          points.emplace_back(n, sum / static_cast<double>(runs.size()));
        }
        report.gates.push_back(convergence_slope_gate(points, *c.convergence));
        informational["convergence_slope"] = report.gates.back().record["slope"];
      } else {
        std::vector<std::vector<double>> histories;
        for (const SeedRun& run : runs) histories.push_back(run.residual_history);
        const json& values = settings.to_json();
        const double converged_at = values.contains("convergence_threshold")
                                        ? values["convergence_threshold"].get<double>()
                                        : 0.0;
        report.gates.push_back(falling_residual_gate(histories, converged_at));
      }
    }

    const json identity = case_identity(c, scene, settings, reference);
    std::string why;
    const CaseBaseline* baseline = stored_baseline(c, identity, why);
    CaseBaseline now;
    now.identity = identity;
    for (const SeedRun& run : runs) now.seeds.push_back(run.seed);
    if (c.error_at_budget) {
      SeedStatistic s;
      for (const SeedRun& run : runs)
        s.values.push_back(
            metric_value(run.metrics.at(c.error_at_budget->samples), c.error_at_budget->metric));
      const SeedStatistic* old =
          baseline && baseline->error_at_budget ? &*baseline->error_at_budget : nullptr;
      if (baseline && !old) why = "the baseline has no error_at_budget entry";
      report.gates.push_back(error_at_budget_gate(s, old, why, *c.error_at_budget));
      now.error_at_budget = s;
    }
    if (c.bias) {
      SeedStatistic s;
      for (const RgbImage& image : images)
        s.values.push_back(mean_relative_bias(image, reference.mean));
      const SeedStatistic* old = baseline && baseline->bias ? &*baseline->bias : nullptr;
      if (baseline && !old) why = "the baseline has no bias entry";
      report.gates.push_back(bias_gate(s, old, why, *c.bias));
      if (old)
        report.gates.back().record["detectable_scale"] =
            detectable_scale_json(bias_detectable_scale(images, reference.mean, *old, *c.bias));
      now.bias = s;
      if (images.size() >= 2) {
        const SeedSpread spread = seed_spread(images, reference.mean);
        informational["bias_squared"] = spread.bias_squared;
        informational["variance_over_seeds"] = spread.variance;
      }
    }
    informational["consistency_pass_fraction"] = z.pass_fraction;
    now.informational = informational;
    if (c.error_at_budget || c.bias) fresh = now;

    GateResult finite;
    finite.gate = "finite";
    finite.passed = nonfinite == 0;
    finite.measured = fmt::format("{} NaN/Inf samples", nonfinite);
    finite.criterion = "0";
    finite.record = {{"nonfinite_samples", nonfinite}, {"samples", pooled.total_samples()}};
    report.gates.push_back(finite);

    if (!report.passed()) {
      write_artefacts(c, z.maps, report);
    } else {
      remove_stale_artefacts(c);
    }
  }

  // Maps left by an earlier failing run in the same --out would look like this run's.
  void remove_stale_artefacts(const CheckCase& c) {
    const fs::path folder = options_.out / c.name;
    std::error_code ignored;
    for (const char* map : kMapNames) fs::remove(folder / (std::string(map) + ".exr"), ignored);
    fs::remove(folder, ignored);  // only if now empty
  }

  void write_artefacts(const CheckCase& c, const ZTestMaps& maps, CaseReport& report) {
    const fs::path folder = options_.out / c.name;
    const RgbImage* images[] = {&maps.image, &maps.reference, &maps.variance, &maps.error,
                                &maps.p_value};
    for (size_t i = 0; i < std::size(kMapNames); ++i)
      write_exr(folder / (std::string(kMapNames[i]) + ".exr"), film_of(*images[i]));
    report.artefacts = folder;
  }

  const CheckSuite& suite_;
  const CheckOptions& options_;
  const AlgorithmFactory& factory_;
  const Baselines& baselines_;
};

json report_json(const CheckReport& report) {
  json cases = json::array();
  for (const CaseReport& c : report.cases) {
    json gates = json::array();
    for (const GateResult& g : c.gates)
      gates.push_back({{"gate", g.gate},
                       {"passed", g.passed},
                       {"measured", g.measured},
                       {"criterion", g.criterion},
                       {"record", g.record}});
    json entry = {{"name", c.name},
                  {"algorithm", c.algorithm},
                  {"passed", c.passed()},
                  {"gates", gates},
                  {"seconds", c.seconds}};
    if (!c.error.empty()) entry["error"] = c.error;
    if (c.artefacts) entry["artefacts"] = c.artefacts->string();
    cases.push_back(entry);
  }
  return {{"suite", report.suite},
          {"passed", report.passed()},
          {"seconds", report.seconds},
          {"machine", provenance_context()},
          {"baselines_written", report.baselines_written},
          {"baseline_changes", report.baseline_changes},
          {"cases", cases}};
}

}  // namespace

AlgorithmFactory registry_algorithm_factory() {
  return [](const std::string& name) { return find_algorithm(name).create(); };
}

bool CaseReport::passed() const {
  if (!error.empty()) return false;
  for (const GateResult& g : gates)
    if (!g.passed) return false;
  return true;
}

const GateResult* CaseReport::gate(const std::string& gate_name) const {
  for (const GateResult& g : gates)
    if (g.gate == gate_name) return &g;
  return nullptr;
}

bool CheckReport::passed() const {
  for (const CaseReport& c : cases)
    if (!c.passed()) return false;
  return true;
}

CheckReport run_check(const CheckSuite& suite, const CheckOptions& options) {
  const AlgorithmFactory factory = options.factory ? options.factory : registry_algorithm_factory();
  const Baselines baselines = load_baselines(suite.baselines);
  // Every render of the check runs in a RenderSession with this many worker threads.
  const int threads = options.threads > 0 ? options.threads : tbb::info::default_concurrency();
  CheckReport report;
  report.suite = suite.name;
  const Stopwatch stopwatch;
  Baselines fresh;
  fresh.provenance = provenance_context();
  fresh.provenance["suite"] = suite.name;
  fresh.provenance["suite_file"] = suite.file.string();
  fresh.provenance["seed_offset"] = options.seed_offset;
  fresh.provenance["threads"] = threads;
  CaseRunner runner(suite, options, factory, baselines);
  ProgressMeter meter("check " + suite.name, "case", "cases", stderr, isatty(fileno(stderr)) != 0,
                      options.progress && progress_enabled());
  for (const CheckCase& c : suite.cases) {
    const size_t done = report.cases.size();
    const std::string detail = c.name + " (" + c.algorithm + ")";
    meter.update(static_cast<double>(done) / static_cast<double>(suite.cases.size()), done,
                 stopwatch.seconds(), stopwatch.seconds(), detail);
    std::optional<CaseBaseline> case_baseline;
    try {
      report.cases.push_back(runner.run(c, case_baseline));
    } catch (const Interrupted&) {
      report.interrupted_case = c.name;
      report.seconds = stopwatch.seconds();
      return report;
    }
    if (case_baseline) fresh.cases[c.name] = std::move(*case_baseline);
  }
  report.seconds = stopwatch.seconds();
  meter.finish(report.cases.size(), report.seconds, report.seconds);

  if (options.update_baselines) {
    // A baseline is what a correct algorithm measures: refuse to record one while a gate
    // that does not depend on the baselines fails.
    for (const CaseReport& c : report.cases) {
      if (!c.error.empty()) report.baselines_refused = c.name + " could not run: " + c.error;
      for (const GateResult& g : c.gates)
        if (!g.passed && g.gate != "error_at_budget" && g.gate != "bias" &&
            report.baselines_refused.empty())
          report.baselines_refused = c.name + " fails its " + g.gate + " gate";
    }
    if (report.baselines_refused.empty()) {
      report.baseline_changes = describe_baseline_changes(baselines, fresh);
      write_baselines(suite.baselines, fresh);
      report.baselines_written = true;
    }
  }
  fs::create_directories(options.out);
  write_text_file_atomically(options.out / "check.json", report_json(report).dump(1) + "\n");
  return report;
}

std::string format_check_table(const CheckReport& report) {
  size_t name_width = 4;
  size_t measured_width = 8;
  for (const CaseReport& c : report.cases) {
    name_width = std::max(name_width, c.name.size());
    for (const GateResult& g : c.gates)
      measured_width = std::max(measured_width, g.measured.size());
  }
  std::string out = fmt::format("{:<{}}  {:<15}  {:<6}  {:<{}}  {}\n", "case", name_width, "gate",
                                "result", "measured", measured_width, "criterion");
  for (const CaseReport& c : report.cases) {
    if (!c.error.empty())
      out +=
          fmt::format("{:<{}}  {:<15}  {:<6}  {}\n", c.name, name_width, "(run)", "FAIL", c.error);
    for (const GateResult& g : c.gates)
      out += fmt::format("{:<{}}  {:<15}  {:<6}  {:<{}}  {}\n", c.name, name_width, g.gate,
                         g.passed ? "pass" : "FAIL", g.measured, measured_width, g.criterion);
  }
  size_t gates = 0, failed = 0;
  for (const CaseReport& c : report.cases) {
    gates += c.gates.size();
    for (const GateResult& g : c.gates) failed += !g.passed;
    failed += !c.error.empty();
  }
  out += fmt::format("{}: {}, {}, {} failed, {:.1f} s\n", report.suite,
                     counted(report.cases.size(), "case"), counted(gates, "gate"), failed,
                     report.seconds);
  return out;
}

}  // namespace gibench
