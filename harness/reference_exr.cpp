#include "harness/reference_exr.h"

#include "common/image_io.h"

namespace gibench {

bool read_reference_exr(const std::filesystem::path& file, ReferenceImages& out,
                        std::string& reason) {
  FloatImage image;
  try {
    image = read_image(file);
  } catch (const std::exception& e) {
    reason = e.what();
    return false;
  }
  auto channel = [&](const std::string& name) -> int {
    for (size_t c = 0; c < image.channel_names.size(); ++c)
      if (image.channel_names[c] == name) return static_cast<int>(c);
    return -1;
  };
  const int r = channel("R"), g = channel("G"), b = channel("B");
  if (r < 0 || g < 0 || b < 0) {
    reason = file.string() + " has no R, G and B channels";
    return false;
  }
  const int vr = channel("variance.R"), vg = channel("variance.G"), vb = channel("variance.B");
  out.has_variance = vr >= 0 && vg >= 0 && vb >= 0;
  out.mean = RgbImage(image.width, image.height);
  out.variance_of_mean = RgbImage(image.width, image.height);
  const size_t stride = image.channel_names.size();
  for (size_t i = 0; i < out.mean.pixels.size(); ++i) {
    const float* p = &image.pixels[i * stride];
    out.mean.pixels[i] = dvec3(p[r], p[g], p[b]);
    if (out.has_variance) out.variance_of_mean.pixels[i] = dvec3(p[vr], p[vg], p[vb]);
  }
  return true;
}

}  // namespace gibench
