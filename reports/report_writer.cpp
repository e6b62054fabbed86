#include "reports/report_writer.h"

#include <fmt/chrono.h>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "common/image_io.h"
#include "common/input_error.h"
#include "gibench_version.h"
#include "reports/half_float.h"
#include "reports/html_escape.h"

namespace gibench {

namespace fs = std::filesystem;

namespace {

// Interleaved values of the named channels (for example R, G, B), or empty when the image
// lacks one.
std::vector<float> channels(const FloatImage& image, std::initializer_list<const char*> names) {
  std::vector<size_t> index;
  for (const char* name : names) {
    const auto it = std::find(image.channel_names.begin(), image.channel_names.end(), name);
    if (it == image.channel_names.end()) return {};
    index.push_back(static_cast<size_t>(it - image.channel_names.begin()));
  }
  const size_t stride = image.channel_names.size();
  const size_t pixels = static_cast<size_t>(image.width) * static_cast<size_t>(image.height);
  std::vector<float> out;
  out.reserve(pixels * index.size());
  for (size_t p = 0; p < pixels; ++p)
    for (size_t c : index) out.push_back(image.pixels[p * stride + c]);
  return out;
}

std::string href(const fs::path& file, const fs::path& report_dir) {
  return escape_url_path(fs::proximate(file, report_dir).generic_string());
}

// A folder name for a scene's files: its index keeps two scenes with the same file stem
// apart.
std::string scene_folder_name(size_t index, const std::string& key) {
  return fmt::format("scene{}-{}", index, key);
}

// Per pixel, the sample standard deviation over the seeds' images of the mean over R, G, B
// (Welford's update, in double), as halves: the standard error of any one seed's image. The
// cells' EXRs hold no variance channels (docs/results-schema.md), so the seeds are the only
// honest estimate; with k seeds it has k − 1 degrees of freedom.
void seed_sigma(const ReportData& data, const std::vector<const ReportCell*>& cells,
                const std::vector<float>& shown_rgb, const ReportCell* shown, int width, int height,
                ViewerImage& image) {
  const size_t pixels = static_cast<size_t>(width) * static_cast<size_t>(height);
  std::vector<double> mean(pixels, 0.0), m2(pixels, 0.0);
  size_t seeds = 0;
  auto add = [&](const std::vector<float>& rgb) {
    ++seeds;
    for (size_t p = 0; p < pixels; ++p) {
      const double x = (double{rgb[3 * p]} + rgb[3 * p + 1] + rgb[3 * p + 2]) / 3.0;
      const double delta = x - mean[p];
      mean[p] += delta / static_cast<double>(seeds);
      m2[p] += delta * (x - mean[p]);
    }
  };
  add(shown_rgb);
  std::string unreadable;
  for (const ReportCell* cell : cells) {
    if (cell == shown || cell->status != "ok" || cell->exr.empty()) continue;
    try {
      const FloatImage other = read_image(data.folder / cell->exr);
      const std::vector<float> rgb = channels(other, {"R", "G", "B"});
      if (rgb.empty() || other.width != width || other.height != height) {
        unreadable = cell->exr + " has no R, G, B channels of the reference's size";
        continue;
      }
      add(rgb);
    } catch (const std::exception& e) {
      unreadable = e.what();
    }
  }
  image.sigma_seeds = seeds;
  if (seeds < 2) {
    image.sigma_problem = unreadable.empty() ? "one seed with an image: no spread over seeds"
                                             : "one readable seed (" + unreadable + ")";
    return;
  }
  std::vector<float> sigma(pixels);
  for (size_t p = 0; p < pixels; ++p)
    sigma[p] = static_cast<float>(std::sqrt(m2[p] / static_cast<double>(seeds - 1)));
  image.sigma_packed = encode_half_image(sigma).packed;
}

ViewerImage cell_image(const ReportData& data, const std::vector<const ReportCell*>& cells,
                       const std::string& variant, int width, int height,
                       const fs::path& report_dir) {
  ViewerImage image;
  image.variant = variant;
  const ReportCell* chosen = nullptr;
  for (const ReportCell* cell : cells)
    if (cell->status == "ok" && !cell->exr.empty()) {
      chosen = cell;
      break;
    }
  if (!chosen) {
    if (cells.empty()) {
      image.problem = "no cell in the results";
    } else {
      const ReportCell* first = cells.front();
      image.problem =
          (first->status == "not_applicable" ? "not applicable: " : "failed: ") + first->reason;
    }
    return image;
  }
  image.seed = chosen->seed;
  image.rel_mse = chosen->checkpoints.back().rel_mse;
  const fs::path exr = data.folder / chosen->exr;
  image.exr_href = href(exr, report_dir);
  try {
    const FloatImage pixels = read_image(exr);
    const std::vector<float> rgb = channels(pixels, {"R", "G", "B"});
    if (rgb.empty()) {
      image.problem = exr.string() + " has no R, G, B channels";
    } else if (pixels.width != width || pixels.height != height) {
      image.problem = fmt::format("{} is {}×{}, the reference {}×{}", exr.string(), pixels.width,
                                  pixels.height, width, height);
    } else {
      const HalfImage half = encode_half_image(rgb);
      image.rgb_packed = half.packed;
      image.saturated_values = half.saturated_values;
      seed_sigma(data, cells, rgb, chosen, width, height, image);
    }
  } catch (const std::exception& e) {
    image.problem = e.what();
  }
  return image;
}

std::string utc_now() {
  return fmt::format(
      "{:%Y-%m-%dT%H:%M:%SZ}",
      fmt::gmtime(std::chrono::system_clock::to_time_t(std::chrono::system_clock::now())));
}

}  // namespace

SceneImages load_scene_images(const ReportData& data, size_t s, const fs::path& report_dir,
                              const fs::path& report_files) {
  const ReportScene& scene = data.scenes[s];
  SceneImages out;
  if (!scene.reference.found) {
    out.problem = scene.reference.problem;
    return out;
  }
  // The reference beside the report, with its provenance, so the page's links work even
  // after the reference store is cleaned.
  const fs::path folder = report_files / scene_folder_name(s, scene.key);
  const fs::path reference_exr = folder / "reference.exr";
  try {
    fs::create_directories(folder);
    fs::copy_file(scene.reference.folder / "reference.exr", reference_exr,
                  fs::copy_options::overwrite_existing);
    fs::copy_file(scene.reference.folder / "provenance.json", folder / "provenance.json",
                  fs::copy_options::overwrite_existing);
    out.reference_exr_href = href(reference_exr, report_dir);
    const FloatImage reference = read_image(reference_exr);
    const std::vector<float> rgb = channels(reference, {"R", "G", "B"});
    if (rgb.empty()) {
      out.problem = reference_exr.string() + " has no R, G, B channels";
      return out;
    }
    out.width = reference.width;
    out.height = reference.height;
    out.reference_rgb_packed = encode_half_image(rgb).packed;
    const std::vector<float> variance =
        channels(reference, {"variance.R", "variance.G", "variance.B"});
    if (!variance.empty()) out.reference_variance_packed = encode_half_image(variance).packed;
  } catch (const std::exception& e) {
    out.problem = e.what();
    return out;
  }
  for (size_t b = 0; b < data.budgets.size(); ++b) {
    std::vector<ViewerImage> row;
    for (const std::string& variant : data.variants)
      row.push_back(
          cell_image(data, data.group(s, variant, b), variant, out.width, out.height, report_dir));
    out.by_budget.push_back(std::move(row));
  }
  return out;
}

ReportResult write_report(const fs::path& folder, const std::optional<fs::path>& output) {
  if (output && fs::is_directory(*output))
    throw InputError(output->string(), "", "is a folder; give the report's file name (-o FILE)");
  const ReportData data = load_report_data(folder);
  ReportResult result;
  result.file = output ? *output : folder / "report.html";
  const fs::path report_dir = fs::absolute(result.file).parent_path();
  const fs::path report_files = report_dir / "report-files";
  std::vector<SceneImages> images;
  for (size_t s = 0; s < data.scenes.size(); ++s) {
    images.push_back(load_scene_images(data, s, report_dir, report_files));
    result.images += !images.back().reference_rgb_packed.empty();
    for (const auto& row : images.back().by_budget)
      for (const ViewerImage& image : row) result.images += !image.rgb_packed.empty();
  }
  ReportPageInfo info{utc_now(), std::string(GIBENCH_CODE_VERSION), ""};
  const fs::path stress_docs = fs::path(GIBENCH_REPORT_DOCS_DIR) / "stress.md";
  std::error_code ignored;
  if (!data.stress.is_null() && fs::is_regular_file(stress_docs, ignored))
    info.stress_docs_href = escape_html(href(stress_docs, report_dir));
  const std::string html = render_report_html(data, images, info);
  write_text_file_atomically(result.file, html);
  result.bytes = fs::file_size(result.file);
  result.scenes = data.scenes.size();
  return result;
}

}  // namespace gibench
