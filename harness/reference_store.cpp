#include "harness/reference_store.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "algorithms/registry.h"
#include "common/content_hash.h"
#include "common/image_io.h"
#include "common/input_error.h"
#include "common/json_reader.h"
#include "harness/pinned_reference.h"
#include "harness/reference_exr.h"
#include "harness/render_job.h"

namespace gibench {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr int kStoreFormat = 1;

// The stored reference in `folder` if it is intact and made for `key`; otherwise nothing,
// with the reason.
std::optional<Reference> load_stored(const fs::path& folder, const std::string& key,
                                     std::string& reason) {
  Reference ref;
  ref.folder = folder;
  ref.exr = folder / "reference.exr";
  ref.provenance_file = folder / "provenance.json";
  if (!fs::exists(ref.provenance_file)) {
    if (fs::exists(ref.exr)) reason = "reference.exr has no provenance.json (interrupted write)";
    return std::nullopt;
  }
  try {
    ref.provenance = load_json_file(ref.provenance_file);
  } catch (const std::exception&) {
    reason = "provenance.json is corrupt";
    return std::nullopt;
  }
  if (!ref.provenance.is_object() || ref.provenance.value("key", "") != key ||
      ref.provenance.value("store_format", 0) != kStoreFormat) {
    reason = "provenance.json does not describe this reference";
    return std::nullopt;
  }
  std::string exr_hash;
  try {
    exr_hash = hash_file(ref.exr);
  } catch (const std::exception&) {
    reason = "reference.exr is missing";
    return std::nullopt;
  }
  if (exr_hash != ref.provenance.value("exr_hash_xxh3", "")) {
    reason =
        "reference.exr does not match the hash recorded when it was written "
        "(truncated or corrupt)";
    return std::nullopt;
  }
  ReferenceImages images;
  if (!read_reference_exr(ref.exr, images, reason)) return std::nullopt;
  ref.mean = std::move(images.mean);
  ref.variance_of_mean = std::move(images.variance_of_mean);
  ref.origin = Reference::Origin::Reused;
  return ref;
}

// What decides a reference's image, and so its key and folder in the store.
struct ReferencePlan {
  std::string algorithm;
  json identity;
  std::string key;
  fs::path folder;
};

ReferencePlan plan_reference(const ReferenceRequest& request, const fs::path& store) {
  const Scene scene = load_scene_for_render(request.scene_file, request.resolution);
  const std::string& algorithm = scene.metadata.reference_algorithm;
  const AlgorithmEntry& entry = find_algorithm(algorithm);
  const AlgorithmInfo info = entry.info();
  const FeatureSet missing = required_features(scene).missing_from(info.supported);
  if (!missing.empty())
    throw InputError(request.scene_file.string(), "reference_algorithm",
                     "the reference algorithm '" + algorithm +
                         "' cannot sample this scene's light paths: it lacks " +
                         join_feature_names(missing));
  const Settings settings = Settings::resolve(info.settings, request.settings, algorithm);
  ReferencePlan plan;
  plan.algorithm = algorithm;
  plan.identity = {{"scene_content_hash", scene_content_hash(scene)},
                   {"algorithm", algorithm},
                   {"settings", settings.to_json()},
                   {"samples_per_pixel", request.samples_per_pixel},
                   {"seed", request.seed}};
  plan.key = hash_bytes(plan.identity.dump());
  plan.folder = store / "references" / plan.key;
  return plan;
}

// An exclusive flock(2) on STORE/references/<key>.lock, held while one process builds that
// reference: tasks of a distributed run (or two local runs) that need the same reference at
// once then build it once, the others wait and reuse it, and no two writers interleave the
// EXR and provenance of one folder. flock works across the nodes of an NFS mount (the
// Linux client maps it to NFS locks); Lustre needs the `flock` mount option.
class BuildLock {
 public:
  explicit BuildLock(const fs::path& file) {
    fs::create_directories(file.parent_path());
    fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0)
      throw std::runtime_error("cannot open the store lock " + file.string() + ": " +
                               std::strerror(errno));
    while (::flock(fd_, LOCK_EX) != 0) {
      if (errno == EINTR) continue;
      const int error = errno;
      ::close(fd_);
      throw std::runtime_error("cannot lock " + file.string() + ": " + std::strerror(error));
    }
  }
  ~BuildLock() { ::close(fd_); }  // closing releases the lock
  BuildLock(const BuildLock&) = delete;
  BuildLock& operator=(const BuildLock&) = delete;

 private:
  int fd_ = -1;
};

void write_provenance(Reference& ref) {
  ref.provenance["store_format"] = kStoreFormat;
  ref.provenance["exr_hash_xxh3"] = hash_file(ref.exr);
  write_text_file_atomically(ref.provenance_file, ref.provenance.dump(2) + "\n");
}

}  // namespace

double mean_relative_standard_error(const RgbImage& mean, const RgbImage& variance_of_mean) {
  if (mean.pixels.empty()) return 0.0;
  double sum = 0.0;
  for (size_t i = 0; i < mean.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c)
      sum += std::sqrt(std::max(variance_of_mean.pixels[i][c], 0.0)) /
             (std::fabs(mean.pixels[i][c]) + kRelativeErrorEpsilon);
  return sum / (3.0 * static_cast<double>(mean.pixels.size()));
}

fs::path reference_store_folder(const std::optional<fs::path>& option) {
  if (option) return *option;
  if (const char* store = std::getenv("GIBENCH_STORE"); store && *store) return store;
  if (const char* cache = std::getenv("XDG_CACHE_HOME"); cache && *cache)
    return fs::path(cache) / "gibench";
  if (const char* home = std::getenv("HOME"); home && *home)
    return fs::path(home) / ".cache" / "gibench";
  throw InputError("--store", "", "no store folder: give --store DIR or set GIBENCH_STORE");
}

const char* reference_origin_name(Reference::Origin origin) {
  switch (origin) {
    case Reference::Origin::Reused:
      return "reused";
    case Reference::Origin::Built:
      return "built";
    case Reference::Origin::Imported:
      return "imported";
    case Reference::Origin::Pinned:
      return "pinned";
  }
  return "?";
}

ReferenceLookup look_up_reference(const ReferenceRequest& request, const fs::path& store) {
  if (request.pinned_folder) {
    Reference pin =
        load_pinned_reference(request.scene_file, request.resolution, *request.pinned_folder);
    const std::string key = pin.provenance["key"].get<std::string>();
    return {key, std::move(pin)};
  }
  const ReferencePlan plan = plan_reference(request, store);
  std::string reason;
  return {plan.key, load_stored(plan.folder, plan.key, reason)};
}

Reference obtain_reference(const ReferenceRequest& request, const fs::path& store) {
  if (request.pinned_folder)
    return load_pinned_reference(request.scene_file, request.resolution, *request.pinned_folder);
  const ReferencePlan plan = plan_reference(request, store);
  const std::string& algorithm = plan.algorithm;
  const json& identity = plan.identity;
  const std::string& key = plan.key;
  const fs::path& folder = plan.folder;

  std::string reason;
  if (!request.force_rebuild) {
    if (auto stored = load_stored(folder, key, reason)) return std::move(*stored);
  } else {
    reason = "rebuild forced";
  }
  const BuildLock lock(store / "references" / (key + ".lock"));
  // Whoever held the lock before us may have just built it.
  if (!request.force_rebuild) {
    std::string ignored;
    if (auto stored = load_stored(folder, key, ignored)) return std::move(*stored);
  }

  RenderRequest render;
  render.scene_file = request.scene_file;
  render.algorithm = algorithm;
  render.budget.samples_per_pixel = request.samples_per_pixel;
  render.resolution = request.resolution;
  render.seed = request.seed;
  render.threads = request.threads;
  render.settings = request.settings;
  render.progress_label =
      "reference " + request.scene_file.stem().string() + " (" + algorithm + ")";
  RenderOutcome outcome = run_render(render);
  if (outcome.failed)
    throw std::runtime_error("reference render failed: " +
                             outcome.record["failure"].get<std::string>());

  Reference ref;
  ref.folder = folder;
  ref.exr = folder / "reference.exr";
  ref.provenance_file = folder / "provenance.json";
  ref.origin = Reference::Origin::Built;
  ref.rebuild_reason = reason;
  // Held at the EXR's float precision, so a built reference and the same one reused later
  // are the same numbers.
  ref.mean = mean_image(*outcome.film);
  ref.variance_of_mean = RgbImage(ref.mean.width, ref.mean.height);
  for (int y = 0; y < ref.mean.height; ++y) {
    for (int x = 0; x < ref.mean.width; ++x) {
      const dvec3 mean = ref.mean.at(x, y);
      const dvec3 variance = outcome.film->variance_of_mean(x, y);
      for (int c = 0; c < 3; ++c) {
        ref.mean.at(x, y)[c] = static_cast<float>(mean[c]);
        ref.variance_of_mean.at(x, y)[c] = static_cast<float>(variance[c]);
      }
    }
  }
  // A provenance file left from a broken reference goes first: until the new one is written,
  // the folder holds no claim about the EXR.
  std::error_code ignored;
  fs::remove(ref.provenance_file, ignored);
  write_exr(ref.exr, *outcome.film, ExrOptions{true});
  ref.provenance = outcome.record;
  ref.provenance["key"] = key;
  ref.provenance["identity"] = identity;
  ref.provenance["noise_mean_relative_standard_error"] =
      mean_relative_standard_error(ref.mean, ref.variance_of_mean);
  write_provenance(ref);
  return ref;
}

Reference import_external_reference(const fs::path& scene_file,
                                    const std::optional<std::pair<int, int>>& resolution,
                                    const fs::path& exr, const fs::path& store) {
  const Scene scene = load_scene_for_render(scene_file, resolution);
  ReferenceImages images;
  std::string reason;
  if (!read_reference_exr(exr, images, reason)) throw InputError(exr.string(), "", reason);
  if (images.mean.width != scene.camera.width || images.mean.height != scene.camera.height)
    throw InputError(exr.string(), "",
                     "the external reference is " + std::to_string(images.mean.width) + "x" +
                         std::to_string(images.mean.height) + " but the scene renders at " +
                         std::to_string(scene.camera.width) + "x" +
                         std::to_string(scene.camera.height) + " (use --resolution)");
  const std::string source_hash = hash_file(exr);
  const json identity = {{"scene_content_hash", scene_content_hash(scene)},
                         {"algorithm", "external"},
                         {"source_hash_xxh3", source_hash}};
  const std::string key = hash_bytes(identity.dump());

  Reference ref;
  ref.folder = store / "references" / key;
  ref.exr = ref.folder / "reference.exr";
  ref.provenance_file = ref.folder / "provenance.json";
  ref.origin = Reference::Origin::Imported;
  ref.mean = std::move(images.mean);
  ref.variance_of_mean = std::move(images.variance_of_mean);
  std::error_code ignored;
  fs::remove(ref.provenance_file, ignored);
  fs::create_directories(ref.folder);
  const fs::path partial = ref.folder / ".reference.exr.partial";
  fs::copy_file(exr, partial, fs::copy_options::overwrite_existing);
  fs::rename(partial, ref.exr);
  ref.provenance = {{"key", key},
                    {"identity", identity},
                    {"provenance", provenance_context()},
                    {"scene", {{"file", scene_file.string()}, {"name", scene.metadata.name}}},
                    {"algorithm", {{"name", "external"}}},
                    {"source_file", exr.string()},
                    {"resolution", {scene.camera.width, scene.camera.height}},
                    {"has_variance", images.has_variance}};
  ref.provenance["noise_mean_relative_standard_error"] =
      images.has_variance ? json(mean_relative_standard_error(ref.mean, ref.variance_of_mean))
                          : json(nullptr);
  write_provenance(ref);
  return ref;
}

}  // namespace gibench
