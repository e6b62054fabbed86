// Making a pinned reference (`gibench reference --pin`, docs/references.md): the scene's
// reference algorithm rendered exactly as the reference store renders it (run_render), or
// the scene's closed form, written into PINNED/<scene stem>-<W>x<H>/ through a hidden
// temporary folder that is renamed into place once reference.exr and then provenance.json
// are complete, so no reader ever sees half a pin.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>

#include "harness/reference_store.h"

namespace gibench {

struct PinRequest {
  std::filesystem::path scene_file;
  std::optional<std::pair<int, int>> resolution;
  std::filesystem::path pinned_folder;
  std::filesystem::path source_dir;  // the repository: the recorded scene path is relative to it
  std::optional<uint64_t> samples_per_pixel;  // a rendered pin ...
  bool closed_form = false;                   // ... or the closed form, exactly one of them
  uint64_t seed = 0;
  int threads = 0;
  std::map<std::string, std::string> settings;  // for the reference algorithm
  bool replace = false;   // an existing pin of the scene and resolution is refused otherwise
  bool progress = false;  // progress lines on stderr while rendering
};

// Makes the pin and returns it as read back from its folder. InputError (before anything is
// rendered) for a budget that is not exactly one of samples and closed form, settings given
// with the closed form, a scene without a closed form (naming the failing condition), a
// reference algorithm that cannot sample the scene, or an existing pin without `replace`.
Reference make_pin(const PinRequest& request);

}  // namespace gibench
