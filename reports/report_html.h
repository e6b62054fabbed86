// The report page: one self-contained HTML document (no network, no CDN) with the tables
// as HTML, and the images and plot data as one JSON element that the embedded script
// (reports/assets/*.js) draws from. Pure: it formats what it is given; report_writer
// reads the files.
#pragma once

#include <string>
#include <vector>

#include "reports/report_data.h"

namespace gibench {

// One image in the viewer: a cell's final image (first seed with an image) as base64 half
// RGB, or why there is none.
struct ViewerImage {
  std::string variant;
  uint64_t seed = 0;
  std::string rgb_packed;  // empty when `problem` says why
  std::string exr_href;    // relative to the report file
  size_t saturated_values = 0;
  double rel_mse = 0.0;  // the cell's final relMSE (full precision, from results.json)
  std::string problem;
  // Per pixel, the sample standard deviation over the seeds' final images of the pixel's
  // mean over R, G, B: the standard error of the one seed shown (docs/report.md, "Per-pixel
  // standard error"). Base64 half; empty when fewer than two seeds have an image, and
  // `sigma_problem` says why.
  std::string sigma_packed;
  size_t sigma_seeds = 0;  // the seeds it was estimated from
  std::string sigma_problem;
};

struct SceneImages {
  int width = 0, height = 0;
  std::string reference_rgb_packed;  // empty when `problem` says why
  // The reference's variance of the mean per channel: the viewer shows its relative
  // variance as the reference's own error map. Empty when the reference has none.
  std::string reference_variance_packed;
  std::string reference_exr_href;
  std::string problem;
  std::vector<std::vector<ViewerImage>> by_budget;  // [budget][variant], variants in order
};

struct ReportPageInfo {
  std::string generated_at;       // UTC, ISO 8601
  std::string generator_version;  // the gibench code version that wrote the report
  // docs/stress.md of the gibench source, relative to the report file; empty when that file
  // was not there when the report was written (the page then names the path unlinked).
  std::string stress_docs_href = {};
};

// A fixed palette: variant i gets colour i mod its size, the same in every plot and legend.
std::string variant_colour(size_t variant_index);

// The page data (images and plot series) as JSON, for the script element.
nlohmann::json report_page_data(const ReportData& data, const std::vector<SceneImages>& images);

// The whole HTML document. `images` has one entry per scene of `data`.
std::string render_report_html(const ReportData& data, const std::vector<SceneImages>& images,
                               const ReportPageInfo& info);

}  // namespace gibench
