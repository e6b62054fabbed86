#include "common/image_io.h"

#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <atomic>
#include <fstream>
#include <stdexcept>

namespace gibench {

namespace fs = std::filesystem;

namespace {

// A sibling path with the same extension (OpenImageIO picks the format from it) that no
// other writer in this or another process uses. The host name is part of it because the
// processes of a distributed run share folders over the network, and pids repeat across
// hosts.
fs::path temporary_sibling(const fs::path& file) {
  static std::atomic<uint64_t> counter{0};
  static const std::string host = [] {
    char buffer[256] = {0};
    gethostname(buffer, sizeof buffer - 1);
    return std::string(buffer);
  }();
  std::string name(".");
  name.append(file.stem().string());
  name.append(".partial-");
  name.append(host);
  name.append("-");
  name.append(std::to_string(getpid()));
  name.append("-");
  name.append(std::to_string(counter++));
  name.append(file.extension().string());
  return file.parent_path() / name;
}

// A library's message about the temporary file, told about the file the user asked for:
// the temporary name is an implementation detail that names nothing they can find.
std::string about_requested_file(std::string message, const fs::path& temporary,
                                 const fs::path& file) {
  const std::string from = temporary.string(), to = file.string();
  for (size_t at = message.find(from); at != std::string::npos; at = message.find(from, at))
    message.replace(at, from.size(), to), at += to.size();
  return message;
}

void rename_into_place(const fs::path& temporary, const fs::path& file) {
  std::error_code error;
  fs::rename(temporary, file, error);
  if (error) {
    fs::remove(temporary, error);
    throw std::runtime_error("cannot write " + file.string() +
                             " (moving the finished file into place): " + error.message());
  }
}

void write_float_image(const fs::path& file, int width, int height,
                       const std::vector<std::string>& channels, const std::vector<float>& data,
                       OIIO::TypeDesc file_type) {
  if (!file.parent_path().empty()) fs::create_directories(file.parent_path());
  const fs::path temporary = temporary_sibling(file);
  auto output = OIIO::ImageOutput::create(temporary.string());
  if (!output)
    throw std::runtime_error("cannot write " + file.string() + ": " +
                             about_requested_file(OIIO::geterror(), temporary, file));
  OIIO::ImageSpec spec(width, height, static_cast<int>(channels.size()), file_type);
  spec.channelnames = channels;
  if (file_type == OIIO::TypeDesc::FLOAT) spec.attribute("compression", "zip");
  const bool ok = output->open(temporary.string(), spec) &&
                  output->write_image(OIIO::TypeDesc::FLOAT, data.data()) && output->close();
  if (!ok) {
    const std::string message = about_requested_file(output->geterror(), temporary, file);
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw std::runtime_error("cannot write " + file.string() + ": " + message);
  }
  output.reset();
  rename_into_place(temporary, file);
}

}  // namespace

std::string image_library_version() {
  return OIIO_VERSION_STRING;
}

float linear_to_srgb(float linear) {
  if (!(linear > 0.0f)) return 0.0f;
  if (linear >= 1.0f) return 1.0f;
  return linear <= 0.0031308f ? 12.92f * linear : 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f;
}

void write_exr(const fs::path& file, const Film& film, const ExrOptions& options) {
  std::vector<std::string> channels = {"R", "G", "B"};
  if (options.include_variance) {
    channels.insert(channels.end(), {"variance.R", "variance.G", "variance.B"});
  }
  const size_t stride = channels.size();
  std::vector<float> data(film.pixel_count() * stride);
  for (int y = 0; y < film.height(); ++y) {
    for (int x = 0; x < film.width(); ++x) {
      float* out = &data[(static_cast<size_t>(y) * static_cast<size_t>(film.width()) +
                          static_cast<size_t>(x)) *
                         stride];
      const dvec3 mean = film.mean(x, y);
      for (int c = 0; c < 3; ++c) out[c] = static_cast<float>(mean[c]);
      if (options.include_variance) {
        const dvec3 variance = film.variance_of_mean(x, y);
        for (int c = 0; c < 3; ++c) out[3 + c] = static_cast<float>(variance[c]);
      }
    }
  }
  write_float_image(file, film.width(), film.height(), channels, data, OIIO::TypeDesc::FLOAT);
}

void write_png(const fs::path& file, const Film& film, float exposure_stops) {
  const float scale = std::exp2(exposure_stops);
  std::vector<float> data(film.pixel_count() * 3);
  for (int y = 0; y < film.height(); ++y) {
    for (int x = 0; x < film.width(); ++x) {
      const dvec3 mean = film.mean(x, y);
      float* out = &data[(static_cast<size_t>(y) * static_cast<size_t>(film.width()) +
                          static_cast<size_t>(x)) *
                         3];
      // Values above 1 saturate in the preview only; the EXR keeps them.
      for (int c = 0; c < 3; ++c) out[c] = linear_to_srgb(static_cast<float>(mean[c]) * scale);
    }
  }
  write_float_image(file, film.width(), film.height(), {"R", "G", "B"}, data,
                    OIIO::TypeDesc::UINT8);
}

FloatImage read_image(const fs::path& file) {
  auto input = OIIO::ImageInput::open(file.string());
  if (!input) throw std::runtime_error("cannot read " + file.string() + ": " + OIIO::geterror());
  const OIIO::ImageSpec& spec = input->spec();
  FloatImage image;
  image.width = spec.width;
  image.height = spec.height;
  image.channel_names = spec.channelnames;
  image.pixels.resize(static_cast<size_t>(spec.width) * static_cast<size_t>(spec.height) *
                      static_cast<size_t>(spec.nchannels));
  if (!input->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image.pixels.data()))
    throw std::runtime_error("cannot read " + file.string() + ": " + input->geterror());
  input->close();
  return image;
}

void write_text_file_atomically(const fs::path& file, const std::string& content) {
  if (!file.parent_path().empty()) fs::create_directories(file.parent_path());
  const fs::path temporary = temporary_sibling(file);
  {
    std::ofstream out(temporary, std::ios::binary);
    out << content;
    out.flush();
    if (!out) {
      std::error_code ignored;
      fs::remove(temporary, ignored);
      throw std::runtime_error("cannot write " + file.string());
    }
  }
  rename_into_place(temporary, file);
}

}  // namespace gibench
