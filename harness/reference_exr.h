// Reading a reference EXR back: the mean R, G, B channels and, when present, the variance of
// the mean (variance.R, .G, .B), as the reference store and pinned references write them
// (docs/references.md).
#pragma once

#include <filesystem>
#include <string>

#include "common/metrics.h"

namespace gibench {

struct ReferenceImages {
  RgbImage mean, variance_of_mean;  // variance zero where the file has none
  bool has_variance = false;
};

// False, with the reason, when `file` is not a readable image with R, G and B channels.
bool read_reference_exr(const std::filesystem::path& file, ReferenceImages& out,
                        std::string& reason);

}  // namespace gibench
