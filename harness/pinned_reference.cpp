#include "harness/pinned_reference.h"

#include <fmt/format.h>

#include <algorithm>

#include "common/content_hash.h"
#include "common/input_error.h"
#include "common/json_reader.h"
#include "harness/reference_exr.h"
#include "harness/render_job.h"

namespace gibench {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// What identifies a pin without loading its image.
struct PinSummary {
  std::string scene_content_hash;
  int width = 0, height = 0;
};

json read_provenance(const fs::path& file) {
  if (!fs::is_regular_file(file))
    throw InputError(file.string(), "",
                     "is missing: a pin folder holds reference.exr and provenance.json");
  const json provenance = load_json_file(file);
  if (!provenance.is_object() || provenance.value("pinned", false) != true)
    throw InputError(file.string(), "pinned", "is not the provenance of a pinned reference");
  if (provenance.value("pin_format", 0) != kPinFormat)
    throw InputError(file.string(), "pin_format",
                     fmt::format("expected {}, the pin format this gibench reads", kPinFormat));
  for (const char* key : {"scene_content_hash", "exr_hash_xxh3", "scene_file", "key"})
    if (!provenance.contains(key) || !provenance[key].is_string())
      throw InputError(file.string(), key, "missing (a string)");
  if (!provenance.contains("algorithm") || !provenance["algorithm"].is_object() ||
      !provenance["algorithm"].value("name", json()).is_string())
    throw InputError(file.string(), "algorithm", "missing (an object with a \"name\")");
  const json resolution = provenance.value("resolution", json());
  if (!resolution.is_array() || resolution.size() != 2 || !resolution[0].is_number_integer() ||
      !resolution[1].is_number_integer())
    throw InputError(file.string(), "resolution", "missing (an array [width, height])");
  return provenance;
}

PinSummary summarize(const json& provenance) {
  return {provenance["scene_content_hash"].get<std::string>(),
          provenance["resolution"][0].get<int>(), provenance["resolution"][1].get<int>()};
}

std::string resolution_text(int width, int height) {
  return fmt::format("{}x{}", width, height);
}

std::string make_pin_command(const fs::path& scene_file, int width, int height,
                             const fs::path& pinned_folder) {
  return fmt::format("gibench reference --scene {} --resolution {} --pin --pinned-dir {}",
                     scene_file.string(), resolution_text(width, height), pinned_folder.string());
}

std::string stale_message(const fs::path& pin_folder, const std::string& pinned_hash,
                          const std::string& scene_hash, const std::string& make_command) {
  return "the pinned reference " + pin_folder.string() +
         " was made for other scene content (content hash " + pinned_hash + " when pinned, " +
         scene_hash +
         " now): the scene changed since it was pinned. Restore the scene, or make the pin "
         "again with `" +
         make_command + " --replace --spp N` (or --closed-form) and commit it";
}

}  // namespace

std::string pin_folder_name(const fs::path& scene_file, int width, int height) {
  return scene_file.stem().string() + "-" + resolution_text(width, height);
}

std::vector<fs::path> list_pin_folders(const fs::path& pinned_folder) {
  std::vector<fs::path> folders;
  std::error_code error;
  if (!fs::is_directory(pinned_folder, error)) return folders;
  for (const auto& item : fs::directory_iterator(pinned_folder)) {
    const std::string name = item.path().filename().string();
    if (name.empty() || name[0] == '.' || !item.is_directory()) continue;
    if (fs::exists(item.path() / "provenance.json")) folders.push_back(item.path());
  }
  std::sort(folders.begin(), folders.end());
  return folders;
}

Reference read_pin_folder(const fs::path& folder) {
  Reference ref;
  ref.folder = folder;
  ref.exr = folder / "reference.exr";
  ref.provenance_file = folder / "provenance.json";
  ref.origin = Reference::Origin::Pinned;
  ref.provenance = read_provenance(ref.provenance_file);
  const PinSummary summary = summarize(ref.provenance);
  std::string exr_hash;
  try {
    exr_hash = hash_file(ref.exr);
  } catch (const std::exception&) {
    throw InputError(ref.exr.string(), "",
                     "is missing (provenance.json describes it); restore the pin folder from "
                     "version control or make the pin again");
  }
  if (exr_hash != ref.provenance["exr_hash_xxh3"].get<std::string>())
    throw InputError(ref.exr.string(), "",
                     "does not match the exr_hash_xxh3 recorded in provenance.json (" +
                         ref.provenance["exr_hash_xxh3"].get<std::string>() +
                         ", the file hashes to " + exr_hash +
                         "): the file is truncated or corrupt; restore the pin folder from "
                         "version control or make the pin again with --replace");
  ReferenceImages images;
  std::string reason;
  if (!read_reference_exr(ref.exr, images, reason)) throw InputError(ref.exr.string(), "", reason);
  if (images.mean.width != summary.width || images.mean.height != summary.height)
    throw InputError(ref.exr.string(), "",
                     "is " + resolution_text(images.mean.width, images.mean.height) +
                         " but provenance.json records " +
                         resolution_text(summary.width, summary.height));
  ref.mean = std::move(images.mean);
  ref.variance_of_mean = std::move(images.variance_of_mean);
  return ref;
}

Reference load_pinned_reference(const fs::path& scene_file,
                                const std::optional<std::pair<int, int>>& resolution,
                                const fs::path& pinned_folder) {
  const Scene scene = load_scene_for_render(scene_file, resolution);
  const std::string content_hash = scene_content_hash(scene);
  const int width = scene.camera.width, height = scene.camera.height;
  const std::string size = resolution_text(width, height);
  const fs::path named = pinned_folder / pin_folder_name(scene_file, width, height);
  const std::string make_command = make_pin_command(scene_file, width, height, pinned_folder);

  auto use = [&](const fs::path& folder) {
    try {
      return read_pin_folder(folder);
    } catch (const InputError& e) {
      throw InputError(scene_file.string(), "",
                       "its pinned reference " + folder.string() + " is unusable: " + e.what());
    }
  };

  std::optional<std::string> stale_hash;
  if (fs::exists(named)) {
    json provenance;
    try {
      provenance = read_provenance(named / "provenance.json");
    } catch (const InputError& e) {
      throw InputError(scene_file.string(), "",
                       "its pinned reference " + named.string() + " is unusable: " + e.what());
    }
    const PinSummary summary = summarize(provenance);
    if (summary.scene_content_hash == content_hash) return use(named);
    stale_hash = summary.scene_content_hash;
  }
  // The same content under another file name (a copied or renamed scene) has the same pin.
  for (const fs::path& folder : list_pin_folders(pinned_folder)) {
    if (folder == named) continue;
    PinSummary summary;
    try {
      summary = summarize(read_provenance(folder / "provenance.json"));
    } catch (const InputError&) {
      continue;  // another scene's broken pin: reported when that scene asks for it
    }
    if (summary.scene_content_hash == content_hash && summary.width == width &&
        summary.height == height)
      return use(folder);
  }
  if (stale_hash)
    throw InputError(scene_file.string(), "",
                     stale_message(named, *stale_hash, content_hash, make_command));
  throw InputError(
      scene_file.string(), "",
      "no pinned reference of this scene at " + size + " in " + pinned_folder.string() +
          (fs::is_directory(pinned_folder) ? "" : ", which does not exist,") + " (no folder " +
          named.filename().string() + "/ and no pin with its content hash " + content_hash +
          "): make one with `" + make_command +
          " --spp N` (or --closed-form for a white furnace) and commit it");
}

void check_pin_matches_scene(const Reference& pin, const fs::path& scene_file) {
  const PinSummary summary = summarize(pin.provenance);
  const Scene scene =
      load_scene_for_render(scene_file, std::make_pair(summary.width, summary.height));
  const std::string content_hash = scene_content_hash(scene);
  if (content_hash != summary.scene_content_hash)
    throw InputError(scene_file.string(), "",
                     stale_message(pin.folder, summary.scene_content_hash, content_hash,
                                   make_pin_command(scene_file, summary.width, summary.height,
                                                    pin.folder.parent_path())));
}

fs::path pinned_scene_file(const Reference& pin, const fs::path& source_dir) {
  const fs::path recorded = pin.provenance.value("scene_file", "");
  return recorded.is_absolute() ? recorded : (source_dir / recorded).lexically_normal();
}

std::string recorded_scene_path(const fs::path& scene_file, const fs::path& source_dir) {
  const fs::path scene = fs::weakly_canonical(fs::absolute(scene_file));
  const fs::path source = fs::weakly_canonical(fs::absolute(source_dir));
  const fs::path relative = scene.lexically_relative(source);
  if (relative.empty() || *relative.begin() == "..") return scene.string();
  return relative.generic_string();
}

}  // namespace gibench
