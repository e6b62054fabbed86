#include "harness/render_job.h"

#include <tbb/info.h>
#include <unistd.h>

#include <algorithm>
#include <ctime>
#include <sstream>

#include "algorithms/registry.h"
#include "common/accel.h"
#include "common/content_hash.h"
#include "common/input_error.h"
#include "common/scene_loader.h"
#include "common/stopwatch.h"
#include "gibench_version.h"
#include "harness/progress_meter.h"
#include "harness/render_session.h"
#include "harness/time_budget.h"
#include "harness/version_info.h"

namespace gibench {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

}  // namespace

std::pair<int, int> parse_resolution(const std::string& text) {
  int width = 0, height = 0;
  char x = 0, extra = 0;
  std::istringstream in(text);
  if (!(in >> width >> x >> height) || (x != 'x' && x != 'X') || (in >> extra))
    throw InputError("--resolution", text, "expected WIDTHxHEIGHT, for example 128x128");
  if (width < 1 || height < 1 || width > kMaxResolution || height > kMaxResolution)
    throw InputError("--resolution", text,
                     "each side must be in [1, " + std::to_string(kMaxResolution) + "]");
  return {width, height};
}

Scene load_scene_for_render(const fs::path& file,
                            const std::optional<std::pair<int, int>>& resolution) {
  Scene scene = load_scene(file);
  if (resolution) {
    CameraDesc& camera = scene.camera;
    // Keep the field of view: the vertical extent stays, the horizontal follows the new
    // aspect ratio around the same centre.
    const float old_aspect = static_cast<float>(camera.width) / static_cast<float>(camera.height);
    const float new_aspect =
        static_cast<float>(resolution->first) / static_cast<float>(resolution->second);
    const float center = 0.5f * (camera.left + camera.right);
    const float half = 0.5f * (camera.right - camera.left) * new_aspect / old_aspect;
    camera.left = center - half;
    camera.right = center + half;
    camera.width = resolution->first;
    camera.height = resolution->second;
  }
  return scene;
}

json provenance_context() {
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  return {{"code_version", GIBENCH_CODE_VERSION},
          {"host", host},
          {"cpu", cpu_model()},
          {"hardware_threads", tbb::info::default_concurrency()},
          {"started_at", utc_now()}};
}

RenderOutcome run_render(const RenderRequest& request) {
  if (!request.budget.samples_per_pixel && !request.budget.seconds)
    throw InputError("gibench render", "", "give a budget: --spp N or --time SECONDS");
  const AlgorithmEntry& entry = find_algorithm(request.algorithm);
  const AlgorithmInfo info = entry.info();
  Scene scene = load_scene_for_render(request.scene_file, request.resolution);
  for (const std::string& warning : scene.load_report.warnings)
    std::fprintf(stderr, "gibench: warning: %s\n", warning.c_str());

  const FeatureSet required = required_features(scene);
  const FeatureSet missing = required.missing_from(info.supported);
  if (!missing.empty())
    throw InputError(request.scene_file.string(), "",
                     "algorithm '" + info.name + "' cannot model this scene: it lacks " +
                         join_feature_names(missing));
  const Settings settings = Settings::resolve(info.settings, request.settings, info.name);

  const int threads = request.threads > 0 ? request.threads : tbb::info::default_concurrency();

  RenderOutcome outcome;
  json& record = outcome.record;
  record["provenance"] = provenance_context();
  record["scene"] = {
      {"file", request.scene_file.string()},
      {"file_hash_xxh3", hash_file(request.scene_file)},
      {"content_hash_xxh3", scene_content_hash(scene)},
      {"name", scene.metadata.name},
      {"required_features", required.names()},
      {"zero_area_triangles_skipped", scene.load_report.zero_area_triangles_skipped}};
  record["algorithm"] = {{"name", info.name}, {"settings", settings.to_json()}};
  record["seed"] = request.seed;
  record["threads"] = threads;
  record["resolution"] = {scene.camera.width, scene.camera.height};
  record["budget"] = request.budget.samples_per_pixel
                         ? json{{"kind", "samples"}, {"value", *request.budget.samples_per_pixel}}
                         : json{{"kind", "time"},
                                {"value", *request.budget.seconds},
                                {"covers", "prepare + render"}};

  const Stopwatch build;
  const SceneView view(scene);
  const double build_seconds = build.seconds();

  const Budget budget = request.budget.samples_per_pixel
                            ? Budget::of_samples(*request.budget.samples_per_pixel)
                            : Budget::of_seconds(*request.budget.seconds);
  RenderSession session(view, entry.create(), request.threads);
  std::optional<ProgressMeter> meter;
  if (request.progress_label) {
    meter.emplace(*request.progress_label, "pass", "passes");
    session.show_progress(&*meter);
  }
  session.prepare(settings, request.seed);
  session.run(budget, CheckpointSchedule::final_only());
  const RenderProgress& progress = session.progress();
  outcome.film.emplace(session.take_film());
  const Film& film = *outcome.film;
  const uint64_t passes = progress.passes;
  const double prepare_seconds = progress.prepare_seconds;
  const double render_seconds = progress.render_seconds;
  if (budget.kind == Budget::Kind::Seconds)
    record["budget_outcome"] = {
        {"budget_seconds", budget.seconds},
        {"cost_seconds", progress.total_seconds()},
        {"ratio", progress.total_seconds() / budget.seconds},
        {"tolerance", kTimeBudgetTolerance},
        {"within_tolerance",
         std::fabs(progress.total_seconds() / budget.seconds - 1.0) <= kTimeBudgetTolerance}};

  const uint64_t nonfinite = film.total_nonfinite_samples();
  record["passes"] = passes;
  record["pass_unit"] = info.pass_unit;
  record["time_seconds"] = {
      {"scene_build", build_seconds}, {"prepare", prepare_seconds}, {"render", render_seconds}};
  record["advance_calls"] = progress.advance_calls;
  record["stats"] = session.stats();
  record["stats"]["geometry_bytes"] = view.geometry_bytes();
  record["samples_total"] = film.total_samples();
  record["nonfinite_samples"] = nonfinite;
  outcome.failed = nonfinite > 0;
  record["status"] = outcome.failed ? "failed" : "ok";
  if (outcome.failed)
    record["failure"] = std::to_string(nonfinite) + " NaN/Inf samples (kept out of the image)";
  return outcome;
}

}  // namespace gibench
