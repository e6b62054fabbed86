#include "harness/peer_cell.h"

#include <sys/resource.h>

#include <stdexcept>

#include "common/mitsuba_xml_export.h"
#include "common/stopwatch.h"
#include "harness/mitsuba_peer.h"

namespace gibench {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The largest resident set of any child this process has waited for (the peer renderer's
// processes): getrusage(RUSAGE_CHILDREN) reports kilobytes.
uint64_t largest_child_rss_bytes() {
  rusage usage{};
  if (getrusage(RUSAGE_CHILDREN, &usage) != 0) return 0;
  return static_cast<uint64_t>(usage.ru_maxrss) * 1024u;
}

}  // namespace

std::vector<std::string> peer_obstacles(const PeerRendererInfo& peer, const Scene& scene) {
  if (peer.name == "mitsuba:path") return mitsuba_export_obstacles(scene);
  throw std::logic_error("no obstacles known for the peer " + peer.name);
}

PeerCellRun run_peer_cell(const PeerRendererInfo& peer, const Settings& settings,
                          const Scene& scene, const Budget& budget, uint64_t seed, int threads,
                          const fs::path& cell_folder) {
  if (peer.name != "mitsuba:path") throw std::logic_error("no runner for the peer " + peer.name);
  const fs::path folder = cell_folder / "mitsuba";
  const fs::path scene_xml = folder / "scene.xml";
  const Stopwatch export_clock;
  export_mitsuba_xml(scene, scene_xml);
  PeerCellRun out;
  out.export_seconds = export_clock.seconds();

  MitsubaRunRequest request;
  request.scene_xml = scene_xml;
  request.work_folder = folder;
  request.variant = settings.choice("variant");
  request.max_bounces = settings.integer("max_bounces");
  request.rr_depth = settings.integer("rr_depth");
  request.calibration_spp = settings.integer("calibration_spp");
  request.threads = threads;
  request.seed = seed;
  if (budget.kind == Budget::Kind::Samples)
    request.samples_per_pixel = budget.samples;
  else
    request.seconds = budget.seconds;
  const int width = scene.camera.width, height = scene.camera.height;
  const MitsubaRun run = run_mitsuba(request, width, height);

  out.film = Film(width, height);
  json renders = json::array();
  PeerCheckpoint so_far;
  for (const MitsubaRender& render : run.renders) {
    const double n = static_cast<double>(render.samples_per_pixel);
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        PixelAccumulator& pixel = out.film.pixel(x, y);
        const dvec3& m = render.image.at(x, y);
        for (int c = 0; c < 3; ++c) {
          pixel.sum[c] += n * m[c];
          pixel.sum_of_squares[c] += n * m[c] * m[c];  // no spread within a render: unknown
        }
        pixel.samples += render.samples_per_pixel;
      }
    so_far.samples_per_pixel += render.samples_per_pixel;
    so_far.render_seconds += render.seconds;
    so_far.nonfinite_values += render.nonfinite_values;
    so_far.mean = mean_image(out.film);
    out.checkpoints.push_back(so_far);
    renders.push_back({{"samples_per_pixel", render.samples_per_pixel},
                       {"seed", render.seed},
                       {"seconds", render.seconds},
                       {"nonfinite_values", render.nonfinite_values}});
  }

  const json& r = run.record;
  out.threads = r.value("threads", 0);
  const std::string cell_name = cell_folder.filename().string();
  out.record = {{"renderer", "mitsuba"},
                {"name", peer.name},
                {"version", r.value("mitsuba_version", "")},
                {"drjit_version", r.value("drjit_version", "")},
                {"variant", r.value("variant", "")},
                {"scene_xml", "cells/" + cell_name + "/mitsuba/scene.xml"},
                {"export_seconds", out.export_seconds},
                {"load_seconds", r.value("load_seconds", 0.0)},
                {"warmup_seconds", r.value("warmup_seconds", 0.0)},
                {"renders", renders},
                {"film_variance", "not estimated: a peer returns only each render's mean"},
                {"largest_child_peak_rss_bytes", largest_child_rss_bytes()}};
  if (budget.kind == Budget::Kind::Seconds)
    out.record["time_budget_conversion"] = {
        {"method",
         "a calibration render, then renders each sized to the rest of the budget at the "
         "samples per pixel per second of the largest render so far"},
        {"calibration_samples_per_pixel", request.calibration_spp},
        {"calibration_samples_per_pixel_per_second", r.value("calibration_spp_per_second", 0.0)},
        {"samples_per_pixel_per_second", r.value("final_spp_per_second", 0.0)}};
  return out;
}

}  // namespace gibench
