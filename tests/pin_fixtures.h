// Shared by the pinned-reference tests: small furnace scenes written to a scratch folder, and
// the mutation that breaks a pin on purpose (its image scaled, its hashes updated so that
// only the numbers are wrong, as after a silent change of the code that made it).
#pragma once

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "common/content_hash.h"
#include "common/film.h"
#include "common/image_io.h"
#include "common/json_reader.h"
#include "harness/reference_exr.h"

namespace gibench::testing_pins {

namespace fs = std::filesystem;

struct FurnaceSpec {
  double albedo = 0.5;
  double emission = 1.0;
  bool two_sided = true;
  double camera_z = 0.0;  // the sphere has radius 1 around the origin
  int size = 8;
  std::string extra_shapes;  // appended to "shapes", starting with ','
  std::string lights;        // the "lights" member, or empty
};

inline fs::path write_furnace(const fs::path& file, const FurnaceSpec& spec = {}) {
  std::ofstream out(file);
  out << R"({"format": 1, "reference_algorithm": "path",
    "camera": {"position": [0, 0, )"
      << spec.camera_z << R"(], "direction": [0, 0, 1], "fov_y": 60,
               "resolution": [)"
      << spec.size << ", " << spec.size << R"(]},
    "materials": {"grey": {"type": "diffuse", "albedo": [)"
      << spec.albedo << ", " << spec.albedo << ", " << spec.albedo << R"(]},
                  "chrome": {"type": "mirror", "reflectance": [0.9, 0.9, 0.9]}},
    "shapes": [{"type": "sphere", "material": "grey", "center": [0, 0, 0], "radius": 1,
                "emission": [)"
      << spec.emission << ", " << spec.emission << ", " << spec.emission
      << R"(], "two_sided_emission": )" << (spec.two_sided ? "true" : "false") << "}"
      << spec.extra_shapes << "]" << (spec.lights.empty() ? "" : ", " + spec.lights) << "}";
  return file;
}

// Scales the pin's mean by `factor` (its variance by factor²), rewrites reference.exr and
// records the new EXR hash, so the pin loads as intact and only its values are wrong.
inline void scale_pin_image(const fs::path& folder, double factor) {
  ReferenceImages images;
  std::string reason;
  if (!read_reference_exr(folder / "reference.exr", images, reason))
    throw std::runtime_error(reason);
  Film film(images.mean.width, images.mean.height);
  // Two samples m ± d per pixel have mean m and variance of the mean d², so the film
  // reproduces any mean and variance of the mean exactly (up to float rounding).
  for (int y = 0; y < film.height(); ++y) {
    for (int x = 0; x < film.width(); ++x) {
      PixelAccumulator& p = film.pixel(x, y);
      for (int c = 0; c < 3; ++c) {
        const double m = factor * images.mean.at(x, y)[c];
        const double d = factor * std::sqrt(std::max(images.variance_of_mean.at(x, y)[c], 0.0));
        p.sum[c] = 2.0 * m;
        p.sum_of_squares[c] = (m + d) * (m + d) + (m - d) * (m - d);
      }
      p.samples = 2;
    }
  }
  write_exr(folder / "reference.exr", film, ExrOptions{true});
  nlohmann::json provenance = load_json_file(folder / "provenance.json");
  provenance["exr_hash_xxh3"] = hash_file(folder / "reference.exr");
  std::ofstream(folder / "provenance.json") << provenance.dump(2) << "\n";
}

}  // namespace gibench::testing_pins
