#include "harness/matrix_runner.h"

#include <embree3/rtcore_config.h>
#include <fmt/format.h>
#include <sys/resource.h>
#include <tbb/info.h>
#include <tbb/version.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "algorithms/registry.h"
#include "common/accel.h"
#include "common/image_io.h"
#include "common/input_error.h"
#include "common/json_reader.h"
#include "common/metrics.h"
#include "common/reference_noise.h"
#include "common/stopwatch.h"
#include "harness/child_process.h"
#include "harness/interrupt.h"
#include "harness/matrix_bias_variance.h"
#include "harness/matrix_derived.h"
#include "harness/peer_cell.h"
#include "harness/peer_renderer.h"
#include "harness/progress_meter.h"
#include "harness/reference_store.h"
#include "harness/render_job.h"
#include "harness/render_session.h"
#include "harness/time_budget.h"

namespace gibench {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr int kResultsSchemaVersion = 1;
// How often a supervisor waiting on its cell process looks for Ctrl-C.
constexpr double kInterruptPollSeconds = 0.2;

// The 1-minute load average (/proc/loadavg), or null where it cannot be read.
json load_average() {
  std::ifstream in("/proc/loadavg");
  double one_minute = 0.0;
  if (in >> one_minute) return one_minute;
  return nullptr;
}

uint64_t peak_rss_bytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<uint64_t>(usage.ru_maxrss) * 1024u;  // Linux reports KiB
}

json metrics_json(const ImageMetrics& m) {
  return {{"mse", m.mse},
          {"rmse", m.rmse},
          {"rel_mse", m.rel_mse},
          {"mape", m.mape},
          {"smape", m.smape},
          {"max_abs", m.max_abs},
          {"rel_mse_trimmed", m.rel_mse_trimmed},
          {"ssim", m.ssim}};
}

json machine_context() {
  json context = provenance_context();
#if defined(__clang__)
  context["compiler"] = "clang " __clang_version__;
#else
  context["compiler"] = "g++ " __VERSION__;
#endif
  context["libraries"] = {{"embree", RTC_VERSION_STRING},
                          {"tbb", TBB_VERSION_STRING},
                          {"openimageio", image_library_version()}};
  return context;
}

// The cell's `budget_outcome` and `at_budget` (docs/results-schema.md): whether the budget
// held, and the image error at exactly the budget, or null when no checkpoint comes under it.
std::pair<json, json> budget_outcome(const Budget& budget,
                                     const std::vector<BudgetCheckpoint>& curve) {
  const BudgetCheckpoint& final_point = curve.back();
  if (budget.kind == Budget::Kind::Samples)
    return {{{"kind", "samples"}, {"status", "exact"}, {"samples", budget.samples}},
            {{"method", "final"},
             {"seconds", final_point.total_seconds},
             {"passes", final_point.passes},
             {"metrics", final_point.metrics}}};
  const TimeBudgetOutcome t = classify_time_budget(curve, budget.seconds);
  const json outcome = {{"kind", "seconds"},
                        {"status", time_budget_status_name(t.status)},
                        {"tolerance", kTimeBudgetTolerance},
                        {"budget_seconds", t.budget_seconds},
                        {"cost_seconds", t.cost_seconds},
                        {"ratio", t.ratio()},
                        {"minimum_cost_seconds", t.minimum_cost_seconds}};
  if (t.status == TimeBudgetOutcome::Status::OverBudget) return {outcome, nullptr};
  const bool interpolated = t.status == TimeBudgetOutcome::Status::Interpolated;
  json at = {{"method", interpolated ? "interpolated" : "final"},
             {"seconds", t.at_budget.total_seconds},
             {"passes", t.at_budget.passes},
             {"metrics", t.at_budget.metrics}};
  if (interpolated) at["between_checkpoints"] = {t.before, t.after};
  return {outcome, at};
}

std::optional<json> read_json_file(const fs::path& file) {
  const std::optional<std::string> text = try_read_text_file(file);
  if (!text) return std::nullopt;
  try {
    return parse_json_text(*text, file.string());
  } catch (const std::exception&) {
    return std::nullopt;  // a torn or corrupt file counts as absent
  }
}

// Everything a scene's cells share: loaded once per run.
struct SceneContext {
  std::optional<Scene> scene;
  std::unique_ptr<SceneView> view;
  bool reference_tried = false;
  std::optional<Reference> reference;
  std::string reference_error;
};

class MatrixRun {
 public:
  MatrixRun(const MatrixConfig& config, const MatrixOptions& options)
      : config_(config), options_(options), machine_(provenance_context()) {}

  // Loads every scene that `cells` use and checks that its reference can be had, before any
  // cell runs or anything is written: a bad scene is an InputError naming the scene file,
  // the JSON path in it and the configuration entry that names it.
  void load_scenes(const std::vector<CellSpec>& cells) {
    for (const CellSpec& cell : cells) {
      auto& slot = scenes_[cell.scene];
      if (slot) continue;
      const fs::path& file = config_.scenes[cell.scene];
      const std::string named_by =
          " (" + config_.file + ": " + config_.scene_paths[cell.scene] + ")";
      try {
        slot = std::make_unique<SceneContext>();
        slot->scene = load_scene_for_render(file, config_.resolution);
        // The reference is needed only when some variant can model the scene.
        const FeatureSet required = required_features(*slot->scene);
        bool any_applicable = false;
        for (const AlgorithmVariant& variant : config_.variants)
          any_applicable |= required.missing_from(variant.supported_features()).empty();
        if (any_applicable) look_up_reference(reference_request(cell.scene), options_.store);
      } catch (const InputError& e) {
        throw InputError(e.file(), e.where(), e.detail() + named_by);
      } catch (const std::exception& e) {
        throw InputError(file.string(), "",
                         std::string("cannot load the scene: ") + e.what() + named_by);
      }
    }
  }

  SceneContext& scene(size_t index) {
    SceneContext& context = *scenes_.at(index);
    if (!context.view) context.view = std::make_unique<SceneView>(*context.scene);
    return context;
  }

  ReferenceRequest reference_request(size_t index) const {
    ReferenceRequest request;
    request.scene_file = config_.scenes[index];
    request.samples_per_pixel = config_.reference_samples;
    request.resolution = config_.resolution;
    request.seed = config_.reference_seed;
    request.threads = options_.threads;
    request.pinned_folder = config_.reference_pinned_folder;
    return request;
  }

  // Built (or read) once per scene, by the process that supervises the cells when the
  // watchdog is on: a reference is not a cell and gets no cell deadline.
  const Reference* reference(size_t index) {
    SceneContext& context = *scenes_.at(index);
    if (!context.reference_tried) {
      context.reference_tried = true;
      const ReferenceRequest request = reference_request(index);
      // Whether the scene's reference was built now (and how long that took) or reused,
      // on stderr: the difference between a minute's run and an hour's.
      const std::string scene = config_.scenes[index].string();
      const bool terminal = isatty(fileno(stderr)) != 0;
      std::fprintf(stderr, "%sreference for %s ...\n", terminal ? "\r\033[K" : "", scene.c_str());
      const Stopwatch stopwatch;
      try {
        context.reference = obtain_reference(request, options_.store);
        const Reference& ref = *context.reference;
        const double seconds = stopwatch.seconds();
        if (ref.origin == Reference::Origin::Built)
          std::fprintf(
              stderr, "reference for %s: built in %s (%s)%s%s\n", scene.c_str(),
              format_duration(seconds).c_str(), ref.folder.string().c_str(),
              ref.rebuild_reason.empty() ? "" : "; rebuilt because: ", ref.rebuild_reason.c_str());
        else
          std::fprintf(stderr, "reference for %s: %s from the %s (%s)\n", scene.c_str(),
                       ref.origin == Reference::Origin::Pinned ? "pinned, reused" : "reused",
                       ref.origin == Reference::Origin::Pinned ? "pin" : "store",
                       ref.folder.string().c_str());
      } catch (const std::exception& e) {
        context.reference_error = e.what();
        std::fprintf(stderr, "reference for %s: failed after %s: %s\n", scene.c_str(),
                     format_duration(stopwatch.seconds()).c_str(), e.what());
      }
    }
    return context.reference ? &*context.reference : nullptr;
  }

  // What every cell record starts with: which cell, and where and when it ran.
  json cell_header(const CellSpec& cell) const {
    const AlgorithmVariant& variant = config_.variants[cell.variant];
    const Budget& budget = config_.budgets[cell.budget];
    return {{"id", cell.id},
            {"index", cell.index},
            {"scene", config_.scenes[cell.scene].string()},
            {"scene_index", cell.scene},
            {"algorithm", variant.algorithm},
            {"label", variant.label},
            {"budget", budget.to_json()},
            {"budget_label", budget.label()},
            {"budget_index", cell.budget},
            {"seed", cell.seed},
            // Where the cell ran: a distributed run spreads cells over nodes, and
            // equal-time comparisons are only fair on one CPU model (matrix_derived.h).
            {"host", machine_["host"]},
            {"cpu", machine_["cpu"]},
            // Times from a machine busy with other work are slower and noisier.
            {"load_average_at_start", load_average()}};
  }

  json failed_record(const CellSpec& cell, const std::string& reason) const {
    return failed_with(cell_header(cell), reason);
  }

  // The record of a cell that has nothing to render: not applicable (the algorithm cannot
  // model the scene) or failed for want of a reference. Nothing when the cell renders.
  std::optional<json> record_without_render(const CellSpec& cell) {
    const AlgorithmVariant& variant = config_.variants[cell.variant];
    const SceneContext& context = *scenes_.at(cell.scene);
    const FeatureSet missing =
        required_features(*context.scene).missing_from(variant.supported_features());
    if (!missing.empty()) {
      json out = cell_header(cell);
      out["status"] = "not_applicable";
      out["missing_features"] = missing.names();
      out["reason"] = "'" + variant.algorithm + "' cannot model " + join_feature_names(missing);
      return out;
    }
    // A peer models a feature only as far as the scene can be handed to it exactly.
    if (variant.is_peer()) {
      const std::vector<std::string> obstacles =
          peer_obstacles(find_peer_renderer(variant.algorithm), *context.scene);
      if (!obstacles.empty()) {
        json out = cell_header(cell);
        out["status"] = "not_applicable";
        out["missing_features"] = json::array();
        std::string reason = "'" + variant.algorithm + "' cannot be given this scene exactly:";
        for (const std::string& obstacle : obstacles) reason += " " + obstacle;
        out["reason"] = reason;
        return out;
      }
    }
    if (!reference(cell.scene))
      return failed_record(cell, "no reference: " + context.reference_error);
    return std::nullopt;
  }

  // The cell's "reference" object: which reference its metrics are against.
  static json reference_record(const Reference& reference, double noise_floor) {
    return {// Absolute, so `gibench report` finds it from any working directory.
            {"folder", fs::absolute(reference.folder).string()},
            {"key", reference.provenance.value("key", "")},
            {"origin", reference_origin_name(reference.origin)},
            {"algorithm", reference.provenance["algorithm"].value("name", "")},
            {"samples_per_pixel", reference.provenance.value("passes", json(nullptr))},
            {"noise_mean_relative_standard_error",
             reference.provenance.value("noise_mean_relative_standard_error", json(nullptr))},
            {"noise_floor_rel_mse", noise_floor}};
  }

  static double noise_floor_of(const Reference& reference) {
    return std::pow(reference.provenance.value("noise_mean_relative_standard_error", 0.0), 2.0);
  }

  // A peer renderer's cell (harness/peer_cell.h): the same record as an algorithm's, its
  // passes the peer's samples per pixel, one checkpoint after each of its renders, and the
  // peer's own account under "peer".
  json run_peer_cell_record(const CellSpec& cell) {
    const AlgorithmVariant& variant = config_.variants[cell.variant];
    const PeerRendererInfo& peer = find_peer_renderer(variant.algorithm);
    const Budget& budget = config_.budgets[cell.budget];
    json out = cell_header(cell);
    const SceneContext& context = *scenes_.at(cell.scene);
    const Reference& reference = *this->reference(cell.scene);
    try {
      const Settings settings =
          Settings::resolve_json(peer.settings, variant.settings, peer.name, "matrix", "settings");
      out["settings"] = settings.to_json();
      const fs::path folder = options_.out / "cells" / cell.id;
      const PeerCellRun run = gibench::run_peer_cell(peer, settings, *context.scene, budget,
                                                     cell.seed, options_.threads, folder);
      const double noise_floor = noise_floor_of(reference);
      const Stopwatch stopwatch;
      json checkpoints = json::array();
      std::vector<BudgetCheckpoint> curve;
      for (const PeerCheckpoint& point : run.checkpoints) {
        const ImageMetrics m = compute_metrics(point.mean, reference.mean);
        const json metrics = metrics_json(m);
        checkpoints.push_back(
            {{"passes", point.samples_per_pixel},
             {"render_seconds", point.render_seconds},
             {"total_seconds", point.render_seconds},
             {"metrics", metrics},
             {"below_reference_noise_floor", within_reference_noise(m.rel_mse, noise_floor)},
             {"nonfinite_samples", point.nonfinite_values}});
        curve.push_back(
            {static_cast<double>(point.samples_per_pixel), point.render_seconds, metrics});
      }
      const PeerCheckpoint& last = run.checkpoints.back();
      out["threads"] = run.threads;
      // Mitsuba's scene load is not part of its cost (docs/peers.md): it is recorded apart.
      out["prepare_seconds"] = 0.0;
      out["render_seconds"] = last.render_seconds;
      out["cost_seconds"] = last.render_seconds;
      out["harness_seconds"] = run.export_seconds + stopwatch.seconds();
      out["passes"] = last.samples_per_pixel;
      out["advance_calls"] = run.checkpoints.size();
      out["pass_unit"] = peer.pass_unit;
      out["pass_is_sample_per_pixel"] = true;
      out["stats"] = json::object();
      out["peer"] = run.record;
      out["process_peak_rss_bytes"] = peak_rss_bytes();
      out["nonfinite_samples"] = last.nonfinite_values;
      out["checkpoints"] = checkpoints;
      out["final_metrics"] = checkpoints.back()["metrics"];
      // Before the budget's outcome, which may throw: a failed cell with checkpoints still
      // names its reference (the report reads both).
      out["reference"] = reference_record(reference, noise_floor);
      const auto [outcome, at_budget] = budget_outcome(budget, curve);
      out["budget_outcome"] = outcome;
      out["at_budget"] = at_budget;
      write_exr(folder / "image.exr", run.film);
      write_png(folder / "image.png", run.film);
      out["images"] = {{"exr", "cells/" + cell.id + "/image.exr"},
                       {"png", "cells/" + cell.id + "/image.png"}};
      if (last.nonfinite_values > 0)
        return failed_with(out, fmt::format("{} NaN/Inf pixel values", last.nonfinite_values));
      out["status"] = "ok";
      return out;
    } catch (const std::exception& e) {
      return failed_with(out, e.what());
    }
  }

  static json failed_with(json out, const std::string& reason) {
    out["status"] = "failed";
    out["reason"] = reason;
    return out;
  }

  json run_cell(const CellSpec& cell) {
    if (std::optional<json> record = record_without_render(cell)) return *record;
    if (config_.variants[cell.variant].is_peer()) return run_peer_cell_record(cell);
    const AlgorithmVariant& variant = config_.variants[cell.variant];
    const Budget& budget = config_.budgets[cell.budget];
    json out = cell_header(cell);

    SceneContext& context = scene(cell.scene);
    const AlgorithmEntry& entry = find_algorithm(variant.algorithm);
    const AlgorithmInfo info = entry.info();
    const Reference* reference = this->reference(cell.scene);

    try {
      const Settings settings =
          Settings::resolve_json(info.settings, variant.settings, info.name, "matrix", "settings");
      out["settings"] = settings.to_json();
      RenderSession session(*context.view, entry.create(), options_.threads);
      out["threads"] = session.threads();
      session.prepare(settings, cell.seed);

      const double noise_floor = noise_floor_of(*reference);
      json checkpoints = json::array();
      std::vector<BudgetCheckpoint> curve;
      double harness_seconds = 0.0;
      auto checkpoint = [&](const RenderProgress& progress, const Film& film) {
        const Stopwatch stopwatch;
        const ImageMetrics m = compute_metrics(mean_image(film), reference->mean);
        const json metrics = metrics_json(m);
        checkpoints.push_back(
            {{"passes", progress.passes},
             {"render_seconds", progress.render_seconds},
             {"total_seconds", progress.total_seconds()},
             {"metrics", metrics},
             {"below_reference_noise_floor", within_reference_noise(m.rel_mse, noise_floor)},
             {"nonfinite_samples", film.total_nonfinite_samples()},
             {"rays_cast", session.stats().value("rays_cast", json(nullptr))}});
        curve.push_back({static_cast<double>(progress.passes), progress.total_seconds(), metrics});
        harness_seconds += stopwatch.seconds();
      };
      // Passes double between checkpoints; a sample budget ends exactly on its count, a time
      // budget within 5% of its seconds of prepare + render (harness/time_budget.h).
      session.run(budget, CheckpointSchedule::doubling(), checkpoint);

      const RenderProgress& progress = session.progress();
      const uint64_t nonfinite = session.nonfinite_samples();
      out["prepare_seconds"] = progress.prepare_seconds;
      out["render_seconds"] = progress.render_seconds;
      out["cost_seconds"] = progress.total_seconds();
      out["harness_seconds"] = harness_seconds;
      out["passes"] = progress.passes;
      out["advance_calls"] = progress.advance_calls;
      out["pass_unit"] = info.pass_unit;
      out["pass_is_sample_per_pixel"] = info.pass_is_sample_per_pixel;
      out["stats"] = session.stats();
      out["process_peak_rss_bytes"] = peak_rss_bytes();
      out["nonfinite_samples"] = nonfinite;
      out["checkpoints"] = checkpoints;
      out["final_metrics"] = checkpoints.back()["metrics"];
      // Before the budget's outcome, which may throw: a failed cell with checkpoints still
      // names its reference (the report reads both).
      out["reference"] = reference_record(*reference, noise_floor);
      const auto [outcome, at_budget] = budget_outcome(budget, curve);
      out["budget_outcome"] = outcome;
      out["at_budget"] = at_budget;

      const fs::path folder = options_.out / "cells" / cell.id;
      write_exr(folder / "image.exr", session.film());
      write_png(folder / "image.png", session.film());
      out["images"] = {{"exr", "cells/" + cell.id + "/image.exr"},
                       {"png", "cells/" + cell.id + "/image.png"}};
      if (nonfinite > 0) return failed_with(out, fmt::format("{} NaN/Inf samples", nonfinite));
      out["status"] = "ok";
      return out;
    } catch (const std::exception& e) {
      return failed_with(out, e.what());
    }
  }

 private:
  const MatrixConfig& config_;
  const MatrixOptions& options_;
  const json machine_;
  std::map<size_t, std::unique_ptr<SceneContext>> scenes_;
};

fs::path cell_file(const fs::path& out, const CellSpec& cell) {
  return out / "cells" / cell.id / "cell.json";
}

// The cell's record when it is committed: a valid cell.json whose status is ok or
// not_applicable. A failed cell is not a result to keep: a resumed run computes it again
// (a deterministic failure, such as NaN samples, then fails again and says so).
std::optional<json> committed_cell(const fs::path& out, const CellSpec& cell) {
  auto record = read_json_file(cell_file(out, cell));
  if (!record || !record->is_object() || record->value("status", "") == "failed") return {};
  return record;
}

// What the finished ok cells of `cell`'s scene and variant cost per pass: the estimate behind
// a sample-budget cell's deadline (harness/cell_watchdog.h).
std::optional<PassCost> finished_pass_cost(const fs::path& out, const std::vector<CellSpec>& all,
                                           const CellSpec& cell) {
  std::vector<json> finished;
  for (const CellSpec& other : all)
    if (other.scene == cell.scene && other.variant == cell.variant && other.index != cell.index)
      if (auto record = read_json_file(cell_file(out, other))) finished.push_back(*record);
  return pass_cost_of(finished);
}

struct SupervisedCell {
  json record;
  bool committed_by_child = false;  // the child wrote cell.json itself
};

// The bytes of `file` from `offset` on: the part of a cell process's log written while it ran
// one cell.
std::string file_tail(const fs::path& file, std::uintmax_t offset) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return {};
  in.seekg(static_cast<std::streamoff>(offset));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The last nonblank line of `text` (for a failure's reason), shortened.
std::string last_output_line(const std::string& text) {
  std::istringstream in(text);
  std::string line, last;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  constexpr size_t kLongest = 300;
  if (last.size() > kLongest) last = last.substr(0, kLongest) + "...";
  return last;
}

// Runs the computed cells of a run under the watchdog (docs/results-schema.md, "The
// watchdog") in one long-lived child process, `gibench matrix --worker`, so that the process
// start (0.5 s of loading shared libraries, docs/performance.md) is paid once per run rather
// than once per cell. The cells go to the child one at a time, each with its own deadline;
// the child measures and records each exactly as an in-process run does. When one hangs past
// its deadline or the child dies before committing it, the record says so here, and the next
// cell gets a new child.
class CellSupervisor {
 public:
  CellSupervisor(const MatrixRun& run, const MatrixConfig& config, const MatrixOptions& options,
                 const std::vector<CellSpec>& all)
      : run_(run), config_(config), options_(options), all_(all) {}
  CellSupervisor(const CellSupervisor&) = delete;
  CellSupervisor& operator=(const CellSupervisor&) = delete;
  // A child left by an exception is killed with its group (~ChildProcess).
  ~CellSupervisor() { remove_worker_log(); }

  SupervisedCell run(const CellSpec& cell) {
    const fs::path folder = options_.out / "cells" / cell.id;
    fs::create_directories(folder);
    // A failed record or log from an earlier attempt must not pass for this attempt's.
    std::error_code ignored;
    fs::remove(cell_file(options_.out, cell), ignored);
    const fs::path log = folder / "process.log";
    fs::remove(log, ignored);
    const std::optional<CellDeadline> deadline =
        cell_deadline(options_.watchdog, config_.budgets[cell.budget],
                      finished_pass_cost(options_.out, all_, cell));
    // Made now: its load average is the one at the cell's start.
    json header = run_.cell_header(cell);

    // A child that died while it waited for work (nothing of a cell was running) is replaced
    // without a record; the one that dies running this cell is this cell's failure.
    if (worker_ && !worker_->running()) {
      worker_->kill_group(kWatchdogGraceSeconds);
      std::fprintf(stderr, "gibench: the cell process ended between cells (%s); starting another\n",
                   describe_end(worker_->exit_status()).c_str());
      end_worker();
    }
    if (!worker_) start_worker(cell);
    std::error_code no_size;
    std::uintmax_t log_offset = fs::file_size(worker_log_, no_size);
    if (no_size) log_offset = 0;
    worker_->send_line(std::to_string(cell.index));
    // Until the child says it has started the cell, it has kWatchdogStartSeconds to do so;
    // from then on the cell's deadline runs (harness/cell_watchdog.h).
    const CellDeadline start_bound = {
        kWatchdogStartSeconds,
        fmt::format("{:g} s for the cell process to start the cell", kWatchdogStartSeconds)};
    const std::string started = "started " + std::to_string(cell.index);
    const std::string done = "done " + std::to_string(cell.index);
    bool has_started = false;
    Stopwatch stopwatch;  // from the handover, then from "started"
    ChildProcess::Event event;
    while (true) {
      std::optional<double> left;
      if (!has_started)
        left = start_bound.seconds - stopwatch.seconds();
      else if (deadline)
        left = deadline->seconds - stopwatch.seconds();
      // Waits in short slices, looking for Ctrl-C between them: the cell process has a
      // process group of its own, so the terminal's SIGINT reaches only this process, which
      // stops the child and discards its cell.
      if (interrupt_requested()) {
        worker_->kill_group(kWatchdogGraceSeconds);
        end_worker();
        throw Interrupted{};
      }
      const double slice = left ? std::min(*left, kInterruptPollSeconds) : kInterruptPollSeconds;
      event = worker_->next(std::max(slice, 0.0));
      if (event.kind == ChildProcess::Event::Kind::TimedOut && (!left || *left > slice)) continue;
      if (!has_started && event.kind == ChildProcess::Event::Kind::Line && event.line == started) {
        has_started = true;
        stopwatch.restart();
      }
      if (event.kind != ChildProcess::Event::Kind::Line || event.line == done) break;
    }
    int signal_sent = 0;
    if (event.kind == ChildProcess::Event::Kind::TimedOut)
      signal_sent = worker_->kill_group(kWatchdogGraceSeconds);
    const double seconds = stopwatch.seconds();
    const std::string output = file_tail(worker_log_, log_offset);
    const bool child_goes_on = event.kind == ChildProcess::Event::Kind::Line;
    const ChildExit exit = child_goes_on ? ChildExit{} : worker_->exit_status();
    if (!child_goes_on) end_worker();

    SupervisedCell result;
    std::optional<json> record = read_json_file(cell_file(options_.out, cell));
    if (record && record->is_object() && record->contains("status")) {
      // Committed by the child. Even if the watchdog fired as the child was reporting it, the
      // record was complete and measured: it stands.
      result.record = std::move(*record);
      result.committed_by_child = true;
      if (result.record["status"] == "failed") write_text_file_atomically(log, output);
      return result;
    }
    auto failed = [&](const std::string& reason) {
      header["status"] = "failed";
      header["reason"] = reason;
      return header;
    };
    const std::string last_line = last_output_line(output);
    const std::string said = last_line.empty() ? "" : "; its last output: " + last_line;
    if (event.kind == ChildProcess::Event::Kind::TimedOut) {
      // Once started, only a cell with a deadline can time out.
      const CellDeadline& missed = has_started ? *deadline : start_bound;
      result.record = failed(watchdog_reason(missed, seconds));
      result.record["watchdog"] = {{"deadline_seconds", missed.seconds},
                                   {"rule", missed.rule},
                                   {"killed_after_seconds", seconds},
                                   {"signal", describe_signal(signal_sent)}};
    } else if (child_goes_on) {
      // It said "done" without a valid cell.json: the record was lost (the folder's disk).
      result.record = failed(fmt::format(
          "the cell's process reported the cell committed, but its cell.json cannot be read{}",
          said));
    } else if (exit.signaled) {
      result.record =
          failed(fmt::format("crashed: the cell's process was killed by {} after {:.1f} s{}",
                             describe_signal(exit.signal), seconds, said));
      result.record["process"] = {{"signal", describe_signal(exit.signal)}};
    } else {
      result.record =
          failed(fmt::format("crashed: the cell's process exited with code {} after {:.1f} s "
                             "without recording the cell{}",
                             exit.exit_code, seconds, said));
      result.record["process"] = {{"exit_code", exit.exit_code}};
    }
    write_text_file_atomically(log, output);
    result.record["process_log"] = "cells/" + cell.id + "/process.log";
    return result;
  }

  // The end of the run: the child reads end-of-file and exits.
  void finish() {
    if (!worker_) return;
    worker_->finish(kWatchdogGraceSeconds);
    const ChildExit& exit = worker_->exit_status();
    if (exit.signaled || exit.exit_code != 0)
      std::fprintf(stderr, "gibench: the cell process ended with %s after its last cell\n",
                   describe_end(exit).c_str());
    end_worker();
  }

 private:
  static std::string describe_end(const ChildExit& exit) {
    return exit.signaled ? describe_signal(exit.signal)
                         : fmt::format("exit code {}", exit.exit_code);
  }

  void start_worker(const CellSpec& first) {
    // The same binary (a fault-injection build runs its own faulty copy), with the watchdog
    // off in the child: it is the cells' process, not another supervisor.
    const std::vector<std::string> argv = {"/proc/self/exe", "matrix",
                                           "--out",          fs::absolute(options_.out).string(),
                                           "--store",        fs::absolute(options_.store).string(),
                                           "--threads",      std::to_string(options_.threads),
                                           "--watchdog",     "0",
                                           "--worker"};
    // The whole log of the child, of which each failed cell keeps its own part. It lives in
    // the folder of the child's first cell, which no other supervisor runs at the same time
    // (a Slurm task owns its cell, docs/distributed.md); a leading dot keeps it out of a merge.
    worker_log_ = options_.out / "cells" / first.id / ".worker.log";
    worker_ = std::make_unique<ChildProcess>(argv, worker_log_);
  }

  void end_worker() {
    worker_.reset();
    remove_worker_log();
  }

  void remove_worker_log() {
    if (worker_log_.empty()) return;
    std::error_code ignored;
    fs::remove(worker_log_, ignored);
    worker_log_.clear();
  }

  const MatrixRun& run_;
  const MatrixConfig& config_;
  const MatrixOptions& options_;
  const std::vector<CellSpec>& all_;
  std::unique_ptr<ChildProcess> worker_;
  fs::path worker_log_;
};

// One line from `fd`, without its newline; nothing at end-of-file.
std::optional<std::string> read_line(int fd, std::string& buffer) {
  while (true) {
    const size_t end = buffer.find('\n');
    if (end != std::string::npos) {
      std::string line = buffer.substr(0, end);
      buffer.erase(0, end + 1);
      return line;
    }
    char chunk[256];
    const ssize_t n = ::read(fd, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return std::nullopt;
    buffer.append(chunk, static_cast<size_t>(n));
  }
}

void write_line(int fd, const std::string& line) {
  const std::string text = line + "\n";
  size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error("cannot report to the supervising gibench process");
    written += static_cast<size_t>(n);
  }
}

// The child of CellSupervisor: takes cell indices on kChildSocketFd, one a line, and for each
// says "started I", runs and commits the cell (cell.json written atomically, last), and says
// "done I". Ends at end-of-file. Scenes are loaded as their first cell comes, and kept for the
// scene's later cells, as in an in-process run.
void run_matrix_worker(const MatrixConfig& config, const MatrixOptions& options) {
  const std::vector<CellSpec> all = enumerate_cells(config);
  MatrixRun run(config, options);
  // Whatever a cell prints reaches the log before its "done", so that it is in that cell's
  // part of the log.
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  std::string buffer;
  while (const std::optional<std::string> line = read_line(kChildSocketFd, buffer)) {
    size_t index = 0;
    char extra = 0;
    if (std::sscanf(line->c_str(), "%zu%c", &index, &extra) != 1 || index >= all.size())
      throw std::runtime_error("the supervisor sent '" + *line + "', which is not a cell index");
    const CellSpec& cell = all[index];
    write_line(kChildSocketFd, "started " + std::to_string(index));
    std::fprintf(stderr, "gibench matrix --worker: cell %zu, %s\n", index, cell.id.c_str());
    run.load_scenes({cell});
    json result;
    if (std::optional<json> record = run.record_without_render(cell))
      result = std::move(*record);
    else
      result = run.run_cell(cell);
    write_text_file_atomically(cell_file(options.out, cell), result.dump(1) + "\n");
    std::fflush(stdout);
    write_line(kChildSocketFd, "done " + std::to_string(index));
  }
}

// results.json from the cell files present in `out`, for the cells in `cells`. The
// bias/variance split over seeds reads every cell's image, so it is computed only by the
// final assembly of a run (and by merge), not after every cell.
enum class Assembly { AfterCell, Final };
void assemble_results(const MatrixConfig& config, const std::vector<CellSpec>& cells,
                      const fs::path& out, const json& shard, Assembly assembly) {
  std::vector<json> finished;
  json summary = {{"ok", 0}, {"failed", 0}, {"not_applicable", 0}};
  for (const CellSpec& cell : cells) {
    if (auto j = read_json_file(cell_file(out, cell))) {
      summary[(*j)["status"].get<std::string>()] =
          summary[(*j)["status"].get<std::string>()].get<int>() + 1;
      finished.push_back(std::move(*j));
    }
  }
  json results = {{"schema_version", kResultsSchemaVersion},
                  {"machine", machine_context()},
                  {"config", config.source},
                  {"shard", shard},
                  {"cells_expected", cells.size()},
                  {"cells_finished", finished.size()},
                  {"complete", finished.size() == cells.size()},
                  {"summary", summary}};
  results["derived"] = assembly == Assembly::Final
                           ? derive_matrix_conclusions(config, finished, exr_image_loader(out))
                           : derive_matrix_conclusions(config, finished);
  results["cells"] = finished;
  write_text_file_atomically(out / "results.json", results.dump(1) + "\n");
}

}  // namespace

std::pair<size_t, size_t> parse_shard(const std::string& text) {
  size_t index = 0, count = 0;
  char slash = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%zu%c%zu%c", &index, &slash, &count, &extra) != 3 ||
      slash != '/' || count == 0 || index >= count)
    throw InputError("--shard", text, "expected I/N with 0 <= I < N, for example 0/4");
  return {index, count};
}

void prepare_matrix_output(const MatrixConfig& config, const fs::path& out, bool resume) {
  const fs::path saved_config = out / "matrix-config.json";
  if (fs::exists(saved_config)) {
    if (!resume)
      throw InputError("--out", out.string(),
                       "already holds a matrix run; use --resume to finish it or choose "
                       "another folder");
    const auto saved = read_json_file(saved_config);
    if (!saved || *saved != config.source)
      throw InputError("--out", out.string(),
                       "holds a run of a different configuration; --resume needs the same one");
  }
  fs::create_directories(out);
  write_text_file_atomically(saved_config, config.source.dump(2) + "\n");
}

std::vector<CellSpec> uncommitted_cells(const MatrixConfig& config, const fs::path& out) {
  std::vector<CellSpec> missing;
  for (const CellSpec& cell : enumerate_cells(config))
    if (!committed_cell(out, cell)) missing.push_back(cell);
  return missing;
}

MatrixSummary run_matrix(const MatrixConfig& config, const MatrixOptions& options) {
  const bool single_cell = options.cell_index.has_value();
  if (single_cell || options.worker) {
    // Tasks of one distributed run share the folder: the configuration was written once
    // before they started, and rewriting it here would race with the other tasks.
    const auto saved = read_json_file(options.out / "matrix-config.json");
    if (!saved)
      throw InputError("--out", options.out.string(),
                       "holds no matrix-config.json; --cell runs one cell of a prepared run "
                       "(see gibench slurm)");
    if (*saved != config.source)
      throw InputError("--out", options.out.string(),
                       "holds a run of a different configuration; --cell needs the same one");
  }
  if (options.worker) {
    run_matrix_worker(config, options);
    return {};
  }

  const std::vector<CellSpec> all = enumerate_cells(config);
  if (single_cell && *options.cell_index >= all.size())
    throw InputError("--cell", std::to_string(*options.cell_index),
                     fmt::format("the matrix has cells 0 to {}", all.size() - 1));
  std::vector<CellSpec> mine;
  for (const CellSpec& cell : all)
    if (single_cell ? cell.index == *options.cell_index
                    : cell.index % options.shard_count == options.shard_index)
      mine.push_back(cell);
  const json shard = {{"index", options.shard_index}, {"count", options.shard_count}};

  // Every input is checked before anything is written (exit 2 on a bad scene).
  MatrixRun run(config, options);
  run.load_scenes(mine);
  if (!single_cell) prepare_matrix_output(config, options.out, options.resume);

  MatrixSummary summary;
  summary.cells_in_run = mine.size();
  std::optional<CellSupervisor> supervisor;
  if (options.watchdog.enabled()) supervisor.emplace(run, config, options, all);
  const bool terminal = isatty(fileno(stderr));
  const bool show_progress = progress_enabled();
  const Stopwatch stopwatch;
  size_t done = 0, computed_now = 0;
  const CellSpec* running = nullptr;
  try {
    for (const CellSpec& cell : mine) {
      ++done;
      running = nullptr;
      if (options.resume || single_cell) {
        if (auto existing = committed_cell(options.out, cell)) {
          summary.cells_not_applicable += (*existing)["status"] == "not_applicable";
          continue;
        }
      }
      const double elapsed = stopwatch.seconds();
      const double eta = computed_now > 0 ? elapsed / static_cast<double>(computed_now) *
                                                static_cast<double>(mine.size() - done + 1)
                                          : std::nan("");
      if (show_progress) {
        std::fprintf(stderr, "%s[%zu/%zu] %s  (elapsed %s, ETA %s)%s", terminal ? "\r\033[K" : "",
                     done, mine.size(), cell.id.c_str(), format_duration(elapsed).c_str(),
                     format_duration(eta).c_str(), terminal ? "" : "\n");
        std::fflush(stderr);
      }
      running = &cell;
      json result;
      bool committed_by_child = false;
      if (std::optional<json> record = run.record_without_render(cell)) {
        result = std::move(*record);
      } else if (supervisor) {
        SupervisedCell supervised = supervisor->run(cell);
        result = std::move(supervised.record);
        committed_by_child = supervised.committed_by_child;
      } else {
        result = run.run_cell(cell);
      }
      // The cell file is the commit point: written last, atomically, after its images.
      if (!committed_by_child)
        write_text_file_atomically(cell_file(options.out, cell), result.dump(1) + "\n");
      running = nullptr;
      ++computed_now;
      ++summary.cells_computed;
      const std::string status = result["status"];
      summary.cells_failed += status == "failed";
      summary.cells_not_applicable += status == "not_applicable";
      if (status == "failed")
        std::fprintf(stderr, "%s  failed: %s\n", terminal ? "\n" : "",
                     result["reason"].get<std::string>().c_str());
      if (!single_cell) assemble_results(config, mine, options.out, shard, Assembly::AfterCell);
    }
  } catch (const Interrupted&) {
    // Ctrl-C (harness/interrupt.h): the committed cells stay, and results.json lists them
    // (it was assembled after each); the cell in progress, uncommitted, goes with its files.
    // A supervised cell's process was stopped before Interrupted reached here.
    supervisor.reset();
    if (terminal && show_progress) std::fprintf(stderr, "\n");
    summary.interrupted = true;
    if (running && committed_cell(options.out, *running)) {
      // Committed by its process just before that was stopped: a cell like the others.
      ++summary.cells_computed;
      if (!single_cell) assemble_results(config, mine, options.out, shard, Assembly::AfterCell);
    } else if (running) {
      summary.interrupted_cell = running->id;
      std::error_code ignored;
      fs::remove_all(options.out / "cells" / running->id, ignored);
    }
    return summary;
  }
  if (supervisor) supervisor->finish();
  if (terminal && show_progress) std::fprintf(stderr, "\n");
  if (!single_cell) assemble_results(config, mine, options.out, shard, Assembly::Final);
  return summary;
}

MergeSummary merge_matrix_outputs(const std::vector<fs::path>& shards, const fs::path& out) {
  if (shards.empty()) throw InputError("gibench merge", "", "give at least one shard folder");
  std::optional<json> source;
  for (const fs::path& shard : shards) {
    const auto saved = read_json_file(shard / "matrix-config.json");
    if (!saved)
      throw InputError(shard.string(), "", "is not a matrix output (no matrix-config.json)");
    if (source && *saved != *source)
      throw InputError(shard.string(), "", "was run with a different configuration");
    source = *saved;
  }
  const MatrixConfig config =
      parse_matrix_config(*source, (shards[0] / "matrix-config.json").string(), "");
  const std::vector<CellSpec> all = enumerate_cells(config);
  fs::create_directories(out / "cells");
  for (const fs::path& shard : shards) {
    std::error_code not_there;
    if (fs::equivalent(shard, out, not_there)) continue;  // its cells are already in place
    for (const CellSpec& cell : all) {
      const fs::path from = shard / "cells" / cell.id;
      if (!fs::exists(from / "cell.json") || !read_json_file(from / "cell.json")) continue;
      const fs::path to = out / "cells" / cell.id;
      fs::create_directories(to);
      for (const auto& item : fs::directory_iterator(from))
        if (item.is_regular_file() && item.path().filename().string()[0] != '.')
          fs::copy_file(item.path(), to / item.path().filename(),
                        fs::copy_options::overwrite_existing);
    }
  }
  write_text_file_atomically(out / "matrix-config.json", source->dump(2) + "\n");
  // Exactly what one unsharded run writes.
  assemble_results(config, all, out, {{"index", 0}, {"count", 1}}, Assembly::Final);
  MergeSummary summary;
  summary.cells_expected = all.size();
  for (const CellSpec& cell : all)
    if (!read_json_file(cell_file(out, cell))) summary.missing.push_back(cell.id);
  return summary;
}

}  // namespace gibench
