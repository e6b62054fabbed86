// Writing films: OpenEXR (linear float RGB, optionally the per-pixel variance of the mean as
// extra channels) and PNG previews (sRGB-encoded, with an exposure in stops). Every file is
// written under a temporary name in the same folder and renamed into place, so a crash
// never leaves a half-written image behind.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "common/film.h"

namespace gibench {

struct ExrOptions {
  bool include_variance = false;  // adds variance.R, variance.G, variance.B
};

void write_exr(const std::filesystem::path& file, const Film& film, const ExrOptions& options = {});
void write_png(const std::filesystem::path& file, const Film& film, float exposure_stops = 0.0f);

// A float image read back (for tests and, later, references): channel names and
// interleaved pixel data.
struct FloatImage {
  int width = 0, height = 0;
  std::vector<std::string> channel_names;
  std::vector<float> pixels;  // width * height * channel_names.size()
};
FloatImage read_image(const std::filesystem::path& file);

// OpenImageIO's version, for the machine context of results.
std::string image_library_version();

// The sRGB transfer function (IEC 61966-2-1) for one linear value in [0, 1].
float linear_to_srgb(float linear);

// Writes `content` to `file` through a temporary file and a rename.
void write_text_file_atomically(const std::filesystem::path& file, const std::string& content);

}  // namespace gibench
