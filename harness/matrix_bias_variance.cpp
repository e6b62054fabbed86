#include "harness/matrix_bias_variance.h"

#include <algorithm>
#include <map>
#include <memory>
#include <stdexcept>

#include "common/image_io.h"

namespace gibench {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

RgbImage read_rgb_exr(const fs::path& file) {
  const FloatImage image = read_image(file);
  auto channel = [&](const char* name) {
    const auto it = std::find(image.channel_names.begin(), image.channel_names.end(), name);
    if (it == image.channel_names.end())
      throw std::runtime_error(file.string() + " has no " + name + " channel");
    return static_cast<size_t>(it - image.channel_names.begin());
  };
  const size_t r = channel("R"), g = channel("G"), b = channel("B");
  const size_t stride = image.channel_names.size();
  RgbImage out(image.width, image.height);
  for (size_t i = 0; i < out.pixels.size(); ++i) {
    const float* p = &image.pixels[i * stride];
    out.pixels[i] = dvec3(p[r], p[g], p[b]);
  }
  return out;
}

json split_unavailable(size_t seeds, const std::string& problem) {
  return {{"seeds", seeds},      {"bias_squared", nullptr}, {"variance", nullptr},
          {"mean_mse", nullptr}, {"stddev_mse", nullptr},   {"problem", problem}};
}

}  // namespace

MatrixImageLoader exr_image_loader(const fs::path& output_folder) {
  // A reference (the store's reference.exr, docs/results-schema.md) is shared by every cell
  // of its scene, so it is kept; a final image is read once per split and is not.
  auto references = std::make_shared<std::map<fs::path, RgbImage>>();
  return [output_folder, references](const fs::path& file) {
    const fs::path resolved = output_folder / file;  // an absolute `file` stays as it is
    if (file.filename() != "reference.exr") return read_rgb_exr(resolved);
    const auto it = references->find(resolved);
    if (it != references->end()) return it->second;
    return references->emplace(resolved, read_rgb_exr(resolved)).first->second;
  };
}

json bias_variance_over_seeds(const std::vector<const json*>& cells,
                              const MatrixImageLoader& load) {
  if (cells.size() < 2)
    return split_unavailable(cells.size(), "one seed: bias and variance cannot be told apart");
  if (!load) return split_unavailable(cells.size(), "the derive step was given no images");
  std::vector<RgbImage> images;
  RgbImage reference;
  std::string file;
  try {
    for (const json* cell : cells) {
      file = cell->at("images").at("exr").get<std::string>();
      images.push_back(load(file));
    }
    file =
        (fs::path(cells.front()->at("reference").at("folder").get<std::string>()) / "reference.exr")
            .string();
    reference = load(file);
  } catch (const std::exception& e) {
    return split_unavailable(cells.size(), "cannot read " + file + ": " + e.what());
  }
  try {
    const SeedSpread spread = seed_spread(images, reference);
    return {{"seeds", spread.seeds},
            {"bias_squared", spread.bias_squared},
            {"variance", spread.variance},
            {"mean_mse", spread.mean_mse},
            {"stddev_mse", spread.stddev_mse}};
  } catch (const std::invalid_argument& e) {
    return split_unavailable(cells.size(), e.what());  // images of different sizes
  }
}

}  // namespace gibench
