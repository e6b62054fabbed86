// High-sample references with provenance, kept in a store keyed by content hash.
//
// Layout: STORE/references/<key>/reference.exr (mean R, G, B and the variance of the mean
// variance.R, .G, .B) and provenance.json, written last. The key hashes everything that
// decides the image: the loaded scene's content (camera and resolution included), the
// reference algorithm and its effective settings, the sample count and the seed. A stored
// reference is reused only when its provenance parses, names the same key, and the EXR's
// bytes still hash to the value recorded at writing time; anything else (a truncated or
// corrupt file, a missing half) is rebuilt, never read.
#pragma once

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "common/metrics.h"

namespace gibench {

struct ReferenceRequest {
  std::filesystem::path scene_file;
  uint64_t samples_per_pixel = 1024;
  std::optional<std::pair<int, int>> resolution;
  uint64_t seed = 0;
  int threads = 0;
  std::map<std::string, std::string> settings;  // for the reference algorithm
  bool force_rebuild = false;
  // When set, the reference is the pin of this scene in this folder (pinned_reference.h): it
  // is loaded, never rendered, and samples_per_pixel, seed, settings and force_rebuild do not
  // apply.
  std::optional<std::filesystem::path> pinned_folder;
};

struct Reference {
  std::filesystem::path folder, exr, provenance_file;
  nlohmann::json provenance;
  RgbImage mean;
  RgbImage variance_of_mean;  // zero where unknown (external references without it)
  // Pinned: committed to the repository (docs/references.md), never rebuilt.
  enum class Origin { Reused, Built, Imported, Pinned } origin = Origin::Built;
  std::string rebuild_reason;  // why a stored reference was not reused, if one existed
};

// --store, else $GIBENCH_STORE, else $XDG_CACHE_HOME/gibench, else ~/.cache/gibench.
std::filesystem::path reference_store_folder(const std::optional<std::filesystem::path>& option);

// "reused", "built", "imported" or "pinned".
const char* reference_origin_name(Reference::Origin origin);

// Reuses or renders the reference of a scene with its declared reference algorithm; with
// `pinned_folder` set, loads the scene's pin instead (load_pinned_reference's InputErrors).
// InputError when that algorithm does not exist or cannot sample the scene's light paths.
// Processes building the same reference at once (the tasks of a distributed run) take turns
// on a lock file beside its folder: it is built once, and the others reuse it.
Reference obtain_reference(const ReferenceRequest& request, const std::filesystem::path& store);

// The store key of `request`'s reference (identical references share it) and the intact
// stored reference, or nothing when it would have to be built (a pin, when `pinned_folder` is
// set, is always there or an InputError). Same InputErrors as obtain_reference; loads the
// scene, renders nothing.
struct ReferenceLookup {
  std::string key;
  std::optional<Reference> stored;
};
ReferenceLookup look_up_reference(const ReferenceRequest& request,
                                  const std::filesystem::path& store);

// Checks an EXR from another renderer against the scene's resolution (InputError naming
// both sizes otherwise) and files it in the store with provenance "external".
Reference import_external_reference(const std::filesystem::path& scene_file,
                                    const std::optional<std::pair<int, int>>& resolution,
                                    const std::filesystem::path& exr,
                                    const std::filesystem::path& store);

// Mean over pixels and channels of √(variance of the mean) / (|mean| + 0.01): the
// reference's own relative noise floor.
double mean_relative_standard_error(const RgbImage& mean, const RgbImage& variance_of_mean);

}  // namespace gibench
