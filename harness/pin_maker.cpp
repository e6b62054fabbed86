#include "harness/pin_maker.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>

#include "common/content_hash.h"
#include "common/image_io.h"
#include "common/input_error.h"
#include "common/json_reader.h"
#include "common/stopwatch.h"
#include "harness/closed_form_reference.h"
#include "harness/pinned_reference.h"
#include "harness/reference_exr.h"
#include "harness/render_job.h"

namespace gibench {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// One sample of `value` in every pixel: the EXR then holds exactly `value` with zero
// variance (a single sample has no spread, common/film.h).
Film constant_film(int width, int height, const dvec3& value) {
  Film film(width, height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      PixelAccumulator& p = film.pixel(x, y);
      for (int c = 0; c < 3; ++c) p.sum[c] = value[c];
      p.samples = 1;
    }
  }
  return film;
}

json rgb(const dvec3& v) {
  return json::array({v[0], v[1], v[2]});
}

// Deletes a half-written temporary folder unless it was moved into place.
class TemporaryFolder {
 public:
  explicit TemporaryFolder(fs::path path) : path_(std::move(path)) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TemporaryFolder() {
    std::error_code ignored;
    if (!path_.empty()) fs::remove_all(path_, ignored);
  }
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;
  const fs::path& path() const { return path_; }
  void release() { path_.clear(); }

 private:
  fs::path path_;
};

void refuse_existing(const fs::path& folder) {
  std::string made;
  try {
    const json p = load_json_file(folder / "provenance.json");
    made = fmt::format(" (made with {} on {})", p["algorithm"].value("name", "?"),
                       p["provenance"].value("started_at", "?"));
  } catch (const std::exception&) {
  }
  throw InputError(folder.string(), "",
                   "a pinned reference is already there" + made +
                       "; pass --replace to make it again (the old one is replaced only once "
                       "the new one is complete)");
}

// Moves the finished temporary folder to `folder`, replacing what is there when allowed.
void install(TemporaryFolder& temporary, const fs::path& folder, bool replace) {
  if (!fs::exists(folder)) {
    fs::rename(temporary.path(), folder);
    temporary.release();
    return;
  }
  if (!replace) refuse_existing(folder);  // appeared while we rendered
  const fs::path old =
      folder.parent_path() / fmt::format(".{}.replaced-{}", folder.filename().string(), getpid());
  fs::remove_all(old);
  fs::rename(folder, old);
  fs::rename(temporary.path(), folder);
  temporary.release();
  fs::remove_all(old);
}

}  // namespace

Reference make_pin(const PinRequest& request) {
  const Stopwatch stopwatch;
  if (request.closed_form == request.samples_per_pixel.has_value())
    throw InputError("gibench reference --pin", "",
                     "give exactly one of --spp N (render the reference algorithm) and "
                     "--closed-form");
  if (request.closed_form && !request.settings.empty())
    throw InputError("--set", request.settings.begin()->first,
                     "a closed-form pin has no algorithm settings");
  const Scene scene = load_scene_for_render(request.scene_file, request.resolution);
  const int width = scene.camera.width, height = scene.camera.height;
  const fs::path folder =
      request.pinned_folder / pin_folder_name(request.scene_file, width, height);
  if (fs::exists(folder) && !request.replace) refuse_existing(folder);
  const std::string content_hash = scene_content_hash(scene);
  const std::string scene_path = recorded_scene_path(request.scene_file, request.source_dir);

  json provenance;
  json identity = {{"pinned", true}, {"scene_content_hash", content_hash}};
  std::optional<Film> film;
  if (request.closed_form) {
    const Stopwatch computing;
    const ClosedFormImage image = white_furnace_closed_form(scene, request.scene_file);
    film = constant_film(width, height, image.radiance);
    provenance["provenance"] = provenance_context();
    provenance["scene"] = {{"file", scene_path},
                           {"file_hash_xxh3", hash_file(request.scene_file)},
                           {"content_hash_xxh3", content_hash},
                           {"name", scene.metadata.name}};
    provenance["algorithm"] = {
        {"name", "closed_form"},
        {"closed_form", image.name},
        {"formula", image.formula},
        {"rho", rgb(image.albedo)},
        {"Le", rgb(image.emission)},
        {"L", rgb(image.radiance)},
        {"note",
         "exact with unlimited bounces; a path tracer with max_bounces = n converges to "
         "Le (1 - rho^(n+1)) / (1 - rho), so compare with max_bounces = -1"}};
    provenance["scene_reference_algorithm"] = scene.metadata.reference_algorithm;
    provenance["passes"] = nullptr;
    provenance["seed"] = nullptr;
    provenance["resolution"] = {width, height};
    provenance["time_seconds"] = {{"render", computing.seconds()}};
    identity["algorithm"] = "closed_form";
    identity["formula"] = image.formula;
  } else {
    RenderRequest render;
    render.scene_file = request.scene_file;
    render.algorithm = scene.metadata.reference_algorithm;
    render.budget.samples_per_pixel = request.samples_per_pixel;
    render.resolution = request.resolution;
    render.seed = request.seed;
    render.threads = request.threads;
    render.settings = request.settings;
    if (request.progress)
      render.progress_label =
          pin_folder_name(request.scene_file, width, height) + " (" + render.algorithm + ")";
    RenderOutcome outcome = run_render(render);
    if (outcome.failed)
      throw std::runtime_error("the pin's render failed: " +
                               outcome.record["failure"].get<std::string>());
    film = std::move(outcome.film);
    provenance = outcome.record;
    provenance["scene"]["file"] = scene_path;
    identity["algorithm"] = provenance["algorithm"]["name"];
    identity["settings"] = provenance["algorithm"]["settings"];
    identity["samples_per_pixel"] = *request.samples_per_pixel;
    identity["seed"] = request.seed;
  }

  TemporaryFolder temporary(request.pinned_folder /
                            fmt::format(".{}.partial-{}", folder.filename().string(), getpid()));
  const fs::path exr = temporary.path() / "reference.exr";
  write_exr(exr, *film, ExrOptions{true});
  ReferenceImages written;
  std::string reason;
  if (!read_reference_exr(exr, written, reason))
    throw std::runtime_error("cannot read back " + exr.string() + ": " + reason);
  const double noise = mean_relative_standard_error(written.mean, written.variance_of_mean);
  identity["exr_hash_xxh3"] = hash_file(exr);

  provenance["pinned"] = true;
  provenance["pin_format"] = kPinFormat;
  provenance["key"] = hash_bytes(identity.dump());
  provenance["identity"] = identity;
  provenance["scene_file"] = scene_path;
  provenance["scene_content_hash"] = content_hash;
  provenance["noise_mean_relative_standard_error"] = noise;
  provenance["noise_floor_rel_mse"] = noise * noise;
  provenance["exr_hash_xxh3"] = identity["exr_hash_xxh3"];
  provenance["exr_bytes"] = fs::file_size(exr);
  provenance["wall_seconds"] = stopwatch.seconds();
  write_text_file_atomically(temporary.path() / "provenance.json", provenance.dump(2) + "\n");
  install(temporary, folder, request.replace);
  return read_pin_folder(folder);
}

}  // namespace gibench
