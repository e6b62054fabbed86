// The HTML report generator: escaping, half-float and base64 encoding, the plot data
// (slopes, bands over seeds, Pareto front), strict reading of results.json, and a report of
// a real tiny matrix whose links resolve. The page's script is tested in a real browser by
// tests/browser_test.sh.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "common/image_io.h"
#include "common/input_error.h"
#include "harness/matrix_runner.h"
#include "reports/base64.h"
#include "reports/convergence.h"
#include "reports/half_float.h"
#include "reports/html_escape.h"
#include "reports/report_html.h"
#include "reports/report_robustness.h"
#include "reports/report_tables.h"
#include "reports/report_writer.h"
#include "tests/report_test_data.h"

namespace gibench {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace report_test;

TEST(HtmlEscape, EscapesTheFiveSpecialCharacters) {
  EXPECT_EQ(escape_html(kInjection), "&lt;script&gt;alert(1)&lt;/script&gt;");
  EXPECT_EQ(escape_html("a & \"b\" 'c'"), "a &amp; &quot;b&quot; &#39;c&#39;");
  EXPECT_EQ(escape_html("plain-text_1.0"), "plain-text_1.0");
}

TEST(HtmlEscape, JsonForScriptCannotCloseTheElementAndParsesBack) {
  const json value = {{"name", std::string(kInjection) + " <!-- & \xE2\x80\xA8"},
                      {"n", 1.5},
                      {"list", {"</SCRIPT>", "a>b"}}};
  const std::string text = json_for_script(value);
  EXPECT_EQ(text.find('<'), std::string::npos);
  EXPECT_EQ(text.find('>'), std::string::npos);
  EXPECT_EQ(text.find('&'), std::string::npos);
  EXPECT_EQ(text.find("\xE2\x80\xA8"), std::string::npos);
  EXPECT_EQ(json::parse(text), value);
}

TEST(HtmlEscape, UrlPathKeepsSlashesAndEncodesTheRest) {
  EXPECT_EQ(escape_url_path("cells/a__b__4spp__seed1/image.exr"),
            "cells/a__b__4spp__seed1/image.exr");
  EXPECT_EQ(escape_url_path("../x y/#?%<.exr"), "../x%20y/%23%3F%25%3C.exr");
}

TEST(Base64, Rfc4648TestVectors) {
  auto encode = [](const std::string& s) {
    return base64_encode(
        std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(s.data()), s.size()));
  };
  EXPECT_EQ(encode(""), "");
  EXPECT_EQ(encode("f"), "Zg==");
  EXPECT_EQ(encode("fo"), "Zm8=");
  EXPECT_EQ(encode("foo"), "Zm9v");
  EXPECT_EQ(encode("foob"), "Zm9vYg==");
  EXPECT_EQ(encode("fooba"), "Zm9vYmE=");
  EXPECT_EQ(encode("foobar"), "Zm9vYmFy");
  const uint8_t high[] = {0xFF, 0xFE, 0xFD};
  EXPECT_EQ(base64_encode(high), "//79");
}

TEST(HalfFloat, KnownValues) {
  EXPECT_EQ(float_to_half(0.0f), 0x0000);
  EXPECT_EQ(float_to_half(-0.0f), 0x8000);
  EXPECT_EQ(float_to_half(1.0f), 0x3C00);
  EXPECT_EQ(float_to_half(-2.0f), 0xC000);
  EXPECT_EQ(float_to_half(0.5f), 0x3800);
  EXPECT_EQ(float_to_half(0.1f), 0x2E66);  // 0.0999755859375, the nearest half
  EXPECT_EQ(float_to_half(65504.0f), 0x7BFF);
  EXPECT_EQ(float_to_half(std::ldexp(1.0f, -14)), 0x0400);  // smallest normal
  EXPECT_EQ(float_to_half(std::ldexp(1.0f, -24)), 0x0001);  // smallest subnormal
  EXPECT_EQ(float_to_half(std::numeric_limits<float>::infinity()), 0x7C00);
  EXPECT_EQ(float_to_half(-std::numeric_limits<float>::infinity()), 0xFC00);
  EXPECT_TRUE(std::isnan(half_to_float(float_to_half(std::nanf("")))));
}

TEST(HalfFloat, RoundsToNearestTiesToEven) {
  // Halfway between 1 and the next half (1 + 2^-10): ties go to the even mantissa.
  EXPECT_EQ(float_to_half(1.0f + std::ldexp(1.0f, -11)), 0x3C00);
  EXPECT_EQ(float_to_half(1.0f + 3.0f * std::ldexp(1.0f, -11)), 0x3C02);
  EXPECT_EQ(float_to_half(1.0f + 1.1f * std::ldexp(1.0f, -11)), 0x3C01);
  // 65520 is halfway between 65504 and 65536 (not representable): rounds to Inf.
  EXPECT_EQ(float_to_half(65519.0f), 0x7BFF);
  EXPECT_EQ(float_to_half(65520.0f), 0x7C00);
  // Subnormals: 2^-25 is halfway between 0 and 2^-24 and ties to 0; 1.5·2^-25 rounds up.
  EXPECT_EQ(float_to_half(std::ldexp(1.0f, -25)), 0x0000);
  EXPECT_EQ(float_to_half(1.5f * std::ldexp(1.0f, -25)), 0x0001);
  EXPECT_EQ(float_to_half(3.0f * std::ldexp(1.0f, -25)), 0x0002);  // 1.5·2^-24 ties up to even 2
}

TEST(HalfFloat, EveryFiniteHalfRoundTrips) {
  for (uint32_t h = 0; h < 65536; ++h) {
    if (((h >> 10) & 0x1F) == 31) continue;  // Inf and NaN
    const float f = half_to_float(static_cast<uint16_t>(h));
    ASSERT_EQ(float_to_half(f), h) << "half 0x" << std::hex << h << " = " << f;
  }
}

TEST(HalfFloat, ImageEncodingIsLittleEndianAndSaturates) {
  const float values[] = {1.0f, 1e6f, -1e6f};
  const HalfImage image = encode_half_image(values);
  EXPECT_EQ(image.saturated_values, 2u);
  EXPECT_EQ(image.nonfinite_values, 0u);
  const std::vector<uint16_t> expected = {0x3C00, 0x7BFF, 0xFBFF};
  EXPECT_EQ(image.halves, expected);
  EXPECT_EQ(unpack_halves(image.packed), expected);
  EXPECT_THROW(unpack_halves(base64_encode(std::vector<uint8_t>{1, 2, 3})), std::runtime_error);
}

TEST(Convergence, LogLogSlopeOfAPowerLaw) {
  std::vector<double> x, y;
  for (double v : {1.0, 2.0, 4.0, 8.0, 16.0}) {
    x.push_back(v);
    y.push_back(3.0 / v);
  }
  EXPECT_NEAR(log_log_slope(x, y), -1.0, 1e-12);
  EXPECT_TRUE(std::isnan(log_log_slope({1.0, 2.0}, {1.0, 0.5})));
  // Non-positive values cannot be on a log axis and are skipped, not fitted.
  EXPECT_NEAR(log_log_slope({0.0, 1.0, 2.0, 4.0}, {5.0, 1.0, 0.25, 0.0625}), -2.0, 1e-12);
}

ReportCell ok_cell(uint64_t seed, size_t budget, std::vector<std::pair<uint64_t, double>> points,
                   double seconds_per_pass) {
  ReportCell cell;
  cell.label = "path";
  cell.status = "ok";
  cell.ran = true;
  cell.seed = seed;
  cell.budget_index = budget;
  cell.noise_floor_rel_mse = 0.002;
  for (const auto& [passes, error] : points)
    cell.checkpoints.push_back({passes, static_cast<double>(passes) * seconds_per_pass,
                                static_cast<double>(passes) * seconds_per_pass, error, false});
  cell.render_seconds = cell.checkpoints.back().render_seconds;
  return cell;
}

TEST(Convergence, CurveTakesEachSeedsLongestCellAndBandsOverSeeds) {
  const ReportCell short1 = ok_cell(1, 0, {{1, 0.9}, {2, 0.5}}, 0.1);
  const ReportCell long1 = ok_cell(1, 1, {{1, 0.8}, {2, 0.4}, {4, 0.2}, {8, 0.001}}, 0.1);
  const ReportCell long2 = ok_cell(2, 1, {{1, 1.2}, {2, 0.6}, {4, 0.3}}, 0.2);
  ReportCell failed = long1;
  failed.status = "failed";
  failed.seed = 3;
  const ConvergenceCurve curve = convergence_curve({&short1, &long1, &long2, &failed});
  EXPECT_EQ(curve.seeds, 2u);
  // Pass 8 exists only for seed 1, so it is left out.
  ASSERT_EQ(curve.points.size(), 3u);
  EXPECT_EQ(curve.points[2].passes, 4u);
  EXPECT_DOUBLE_EQ(curve.points[0].mean_rel_mse, 1.0);
  EXPECT_DOUBLE_EQ(curve.points[0].min_rel_mse, 0.8);
  EXPECT_DOUBLE_EQ(curve.points[0].max_rel_mse, 1.2);
  EXPECT_NEAR(curve.points[1].mean_total_seconds, 0.3, 1e-12);
  EXPECT_NEAR(curve.slope_per_sample, -1.0, 1e-12);
  EXPECT_NEAR(curve.slope_per_second, -1.0, 1e-12);
  EXPECT_FALSE(curve.points[2].below_noise_floor);
  // Hollow within 10× the noise floor (0.002): 0.01 is above the floor but not measured.
  const ReportCell floor = ok_cell(1, 0, {{1, 0.5}, {2, 0.01}, {4, 0.03}}, 0.1);
  EXPECT_TRUE(convergence_curve({&floor}).points[1].below_noise_floor);
  EXPECT_FALSE(convergence_curve({&floor}).points[2].below_noise_floor);
}

// The time axis is prepare + render (checkpoint total_seconds), and each seed's curve comes
// from its costliest cell, prepare included.
TEST(Convergence, TimeAxisCountsPrepareAndRender) {
  ReportCell cheap_prepare = ok_cell(1, 0, {{1, 0.8}, {2, 0.4}}, 0.2);
  ReportCell costly_prepare = ok_cell(1, 1, {{1, 0.6}, {2, 0.3}, {4, 0.15}}, 0.1);
  costly_prepare.prepare_seconds = 1.0;
  for (ReportCheckpoint& c : costly_prepare.checkpoints) c.total_seconds += 1.0;
  const ConvergenceCurve curve = convergence_curve({&cheap_prepare, &costly_prepare});
  ASSERT_EQ(curve.points.size(), 3u);  // the costlier cell, though it renders for less time
  EXPECT_NEAR(curve.points[0].mean_total_seconds, 1.1, 1e-12);
  EXPECT_NEAR(curve.points[2].mean_total_seconds, 1.4, 1e-12);
}

TEST(Convergence, ParetoFrontKeepsTheUndominated) {
  const std::vector<SpeedAccuracyPoint> points = {{1.0, 0.5}, {2.0, 0.1},  {2.0, 0.3}, {0.5, 0.9},
                                                  {3.0, 0.1}, {4.0, 0.05}, {0.5, 0.9}};
  // {2, 0.3} is beaten by {2, 0.1}; {3, 0.1} by {2, 0.1}; the two {0.5, 0.9} tie and stay.
  const std::vector<size_t> front = pareto_front(points);
  EXPECT_EQ(front, (std::vector<size_t>{3, 6, 0, 1, 5}));
  EXPECT_TRUE(pareto_front({}).empty());
}

class ReportFolderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("gibench_test_report_" + std::to_string(getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_ / "out");
  }
  void TearDown() override { fs::remove_all(root_); }

  void write_results(const std::string& text) const {
    std::ofstream(root_ / "out" / "results.json") << text;
  }
  // The InputError load_report_data throws, or a failure.
  InputError load_error() const {
    try {
      load_report_data(root_ / "out");
    } catch (const InputError& e) {
      return e;
    }
    ADD_FAILURE() << "no InputError";
    return InputError("", "", "");
  }

  static json minimal_results() {
    return {{"schema_version", 1},
            {"machine", {{"code_version", "abc"}}},
            {"config",
             {{"name", "m"},
              {"scenes", {"/x/furnace.json"}},
              {"algorithms", {{{"name", "path"}}}},
              {"budgets", {{{"samples", 4}}}},
              {"seeds", {1}}}},
            {"cells_expected", 1},
            {"cells_finished", 1},
            {"complete", true},
            {"summary", {{"ok", 0}, {"failed", 0}, {"not_applicable", 1}}},
            {"cells",
             {{{"id", "furnace__path__4spp__seed1"},
               {"algorithm", "path"},
               {"label", "path"},
               {"budget_label", "4spp"},
               {"scene_index", 0},
               {"budget_index", 0},
               {"seed", 1},
               {"status", "not_applicable"},
               {"reason", "'path' cannot model <b>"},
               {"missing_features", {"x"}}}}},
            {"derived", json::object()}};
  }

  fs::path root_;
};

TEST_F(ReportFolderTest, MissingFolderAndMissingResultsAreInputErrors) {
  try {
    load_report_data(root_ / "absent");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is not a folder"), std::string::npos) << e.what();
  }
  const InputError e = load_error();
  EXPECT_NE(std::string(e.what()).find("results.json"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("is missing"), std::string::npos) << e.what();
}

TEST_F(ReportFolderTest, MalformedJsonNamesLineAndColumn) {
  write_results("{\n  \"schema_version\": 1,\n  oops\n}");
  EXPECT_EQ(load_error().where(), "3:3");
}

TEST_F(ReportFolderTest, WrongContentNamesTheJsonPath) {
  json r = minimal_results();
  r["cells"][0]["status"] = "finished";
  write_results(r.dump());
  EXPECT_EQ(load_error().where(), "cells[0].status");
  r = minimal_results();
  r["cells"][0]["budget_index"] = 3;
  write_results(r.dump());
  EXPECT_EQ(load_error().where(), "cells[0].budget_index");
  r = minimal_results();
  r["cells"][0]["status"] = "ok";  // an ok cell must have checkpoints
  write_results(r.dump());
  EXPECT_NE(std::string(load_error().what()).find("checkpoints"), std::string::npos);
  // A sample budget is a whole number of passes; 1e30 would overflow the label's integer
  // (found by fuzzing results.json, docs/stress.md).
  for (const json& samples : {json(1e30), json(2.5), json(0)}) {
    r = minimal_results();
    r["config"]["budgets"][0]["samples"] = samples;
    write_results(r.dump());
    EXPECT_EQ(load_error().where(), "config.budgets[0].samples") << samples;
  }
  r = minimal_results();
  r["schema_version"] = 7;
  write_results(r.dump());
  EXPECT_EQ(load_error().where(), "schema_version");
}

TEST_F(ReportFolderTest, MinimalResultsLoadWithTheReferenceMissingNoted) {
  write_results(minimal_results().dump());
  const ReportData data = load_report_data(root_ / "out");
  ASSERT_EQ(data.scenes.size(), 1u);
  EXPECT_EQ(data.scenes[0].key, "furnace");
  EXPECT_FALSE(data.scenes[0].reference.found);
  EXPECT_EQ(data.variants, std::vector<std::string>{"path"});
  ASSERT_EQ(data.budgets.size(), 1u);
  EXPECT_EQ(data.budgets[0].label, "4spp");
  // A report of it still renders, saying why there are no images.
  const ReportResult result = write_report(root_ / "out");
  std::ifstream in(result.file);
  const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(html.find("Reference unavailable"), std::string::npos);
  EXPECT_NE(html.find("cannot model &lt;b&gt;"), std::string::npos);
  EXPECT_EQ(html.find("cannot model <b>"), std::string::npos);
}

// Every string that comes from a results file (matrix name, scene name, labels, settings,
// reasons, machine strings) is escaped; the page has exactly its own two script elements and
// no external URL.
TEST(ReportHtml, EveryResultsStringIsEscaped) {
  ReportData data;
  data.folder = "/out";
  data.matrix_name = kInjection;
  data.machine = {{"code_version", kInjection}, {"libraries", {{"x", kInjection}}}};
  data.config = {{"name", kInjection}};
  data.summary = {{"ok", 1}, {"failed", 1}, {"not_applicable", 0}};
  data.budgets = {{"4spp", false, {{"samples", 4}}}};
  data.variants = {"path"};
  data.seeds = {1};
  ReportScene scene;
  scene.key = "s";
  scene.display_name = kInjection;
  scene.file = std::string("/scenes/") + kInjection;
  scene.reference.found = true;
  scene.reference.provenance = {
      {"algorithm", {{"name", kInjection}, {"settings", {{"k", kInjection}}}}}};
  json listed = ranked(kInjection, nullptr, 0.1, 0.1, 0.1);
  listed["not_ranked_because"] = "pass_is_not_sample_per_pixel";
  listed["pass_unit"] = kInjection;
  listed["bias_variance"] = {{"seeds", 2}, {"problem", kInjection}};
  scene.derived = {
      {"equal_samples",
       {{"4spp", conclusions("samples", 4, 0.0, {ranked(kInjection, 1, 0.1, 0.1, 0.1)}, {listed},
                             {{"kind", "win"}, {"labels", {kInjection}}})}}}};
  scene.cells = {0, 1};
  data.scenes.push_back(scene);
  ReportCell ok = ok_cell(1, 0, {{1, 0.2}, {2, 0.1}, {4, 0.05}}, 0.01);
  ok.final_metrics = {{"rel_mse", 0.05}};
  ReportCell failed;
  failed.label = "path";
  failed.seed = 2;
  failed.status = "failed";
  failed.reason = kInjection;
  data.cells = {ok, failed};
  SceneImages images;
  images.problem = kInjection;
  const std::string html = render_report_html(data, {images}, {kInjection, kInjection});
  EXPECT_EQ(html.find(kInjection), std::string::npos);
  EXPECT_NE(html.find("&lt;script&gt;alert(1)&lt;/script&gt;"), std::string::npos);
  EXPECT_EQ(count_of(html, "<script"), 2u);
  EXPECT_EQ(count_of(html, "</script>"), 2u);
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_EQ(html.find("//cdn"), std::string::npos);
}

// The viewer's per-pixel standard error of a variant (docs/report.md, "Per-pixel standard
// error"): the standard deviation over the seeds' images of each pixel's RGB mean.
TEST_F(ReportFolderTest, SigmaIsTheSpreadOverSeedsOfTheRgbMean) {
  const json config = {{"format", 1},
                       {"name", "tiny"},
                       {"scenes", {std::string(GIBENCH_SCENES_DIR) + "/cornell-spheres.json"}},
                       {"resolution", {8, 8}},
                       {"algorithms", {{{"name", "path"}}}},
                       {"budgets", {{{"samples", 2}}}},
                       {"seeds", {1, 2}},
                       {"reference", {{"samples", 16}}}};
  MatrixOptions options;
  options.out = root_ / "out";
  options.store = root_ / "store";
  run_matrix(parse_matrix_config(config, "tiny.json", root_), options);
  const ReportData data = load_report_data(root_ / "out");
  const SceneImages images =
      load_scene_images(data, 0, root_ / "out", root_ / "out" / "report-files");
  ASSERT_EQ(images.by_budget.size(), 1u);
  const ViewerImage& image = images.by_budget[0][0];
  ASSERT_TRUE(image.problem.empty()) << image.problem;
  EXPECT_EQ(image.sigma_seeds, 2u);
  EXPECT_TRUE(image.sigma_problem.empty());
  const std::vector<uint16_t> halves = unpack_halves(image.sigma_packed);
  ASSERT_EQ(halves.size(), 8u * 8u);
  std::vector<FloatImage> seeds;
  for (const ReportCell* cell : data.group(0, "path", 0))
    seeds.push_back(read_image(data.folder / cell->exr));
  ASSERT_EQ(seeds.size(), 2u);
  size_t spread = 0;
  for (size_t p = 0; p < 64; ++p) {
    double m[2];
    for (size_t k = 0; k < 2; ++k) {
      const size_t stride = seeds[k].channel_names.size();
      m[k] = (double{seeds[k].pixels[p * stride]} + seeds[k].pixels[p * stride + 1] +
              seeds[k].pixels[p * stride + 2]) /
             3.0;
    }
    const double expected = std::abs(m[0] - m[1]) / std::sqrt(2.0);  // s of two values
    const float got = half_to_float(halves[p]);
    EXPECT_NEAR(got, expected, 1e-3 * expected + 1e-7) << "pixel " << p;
    spread += expected > 0.0;
  }
  EXPECT_GT(spread, 0u);  // two seeds of a path tracer differ somewhere

  // One seed: σ is not known, and the page data says why.
  ReportData one = data;
  one.cells.erase(std::remove_if(one.cells.begin(), one.cells.end(),
                                 [](const ReportCell& c) { return c.seed == 2; }),
                  one.cells.end());
  for (ReportScene& scene : one.scenes) {
    scene.cells.clear();
    for (size_t i = 0; i < one.cells.size(); ++i)
      if (one.cells[i].scene_index == 0) scene.cells.push_back(i);
  }
  const ViewerImage lone =
      load_scene_images(one, 0, root_ / "out", root_ / "out" / "report-files").by_budget[0][0];
  EXPECT_TRUE(lone.sigma_packed.empty());
  EXPECT_EQ(lone.sigma_seeds, 1u);
  EXPECT_NE(lone.sigma_problem.find("one seed"), std::string::npos) << lone.sigma_problem;
}

// A real tiny matrix: the report embeds the reference and one image per variant and budget,
// copies the reference beside the report, and every href it writes resolves to a file,
// wherever the report is written.
TEST_F(ReportFolderTest, ReportOfATinyMatrixLinksExistingFiles) {
  const json config = {{"format", 1},
                       {"name", "tiny"},
                       {"scenes", {std::string(GIBENCH_SCENES_DIR) + "/furnace.json"}},
                       {"resolution", {8, 8}},
                       {"algorithms", {{{"name", "path"}}, {{"name", "whitted"}}}},
                       {"budgets", {{{"samples", 2}}, {{"samples", 4}}}},
                       {"seeds", {1, 2}},
                       {"reference", {{"samples", 16}}}};
  MatrixOptions options;
  options.out = root_ / "out";
  options.store = root_ / "store";
  run_matrix(parse_matrix_config(config, "tiny.json", root_), options);

  for (const fs::path& file : {root_ / "out" / "report.html", root_ / "elsewhere" / "r.html"}) {
    const ReportResult result = file.filename() == "report.html"
                                    ? write_report(root_ / "out")
                                    : write_report(root_ / "out", file);
    EXPECT_EQ(result.file, file);
    EXPECT_EQ(result.scenes, 1u);
    EXPECT_EQ(result.images, 1u + 2u * 2u);  // reference + 2 variants × 2 budgets
    EXPECT_TRUE(
        fs::exists(file.parent_path() / "report-files" / "scene0-furnace" / "reference.exr"));
    EXPECT_TRUE(
        fs::exists(file.parent_path() / "report-files" / "scene0-furnace" / "provenance.json"));
    std::ifstream in(file);
    const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(result.bytes, html.size());
    // Every "exr":"<href>" in the page data (a plain scan: <regex> trips GCC 12's
    // -Wmaybe-uninitialized in the sanitizer build).
    const std::string key = "\"exr\":\"";
    size_t links = 0;
    for (size_t at = html.find(key); at != std::string::npos; at = html.find(key, at + 1)) {
      const size_t begin = at + key.size(), end = html.find('"', begin);
      ASSERT_NE(end, std::string::npos);
      const std::string href = html.substr(begin, end - begin);
      ++links;
      EXPECT_TRUE(fs::exists(file.parent_path() / href)) << href;
    }
    EXPECT_EQ(links, 5u);
    EXPECT_NE(html.find("Reference provenance"), std::string::npos);
    EXPECT_NE(html.find("noise floor"), std::string::npos);
    EXPECT_EQ(html.find("http://"), std::string::npos);
    EXPECT_EQ(html.find("https://"), std::string::npos);
  }
}

// A stress.json in the matrix folder becomes the robustness section, escaped; a malformed
// one is an InputError naming its JSON path; without one there is no section.
TEST_F(ReportFolderTest, StressResultsBecomeTheRobustnessSection) {
  write_results(minimal_results().dump());
  const fs::path folder = root_ / "out";
  EXPECT_TRUE(load_report_data(folder).stress.is_null());
  EXPECT_EQ(robustness_section(load_report_data(folder)), "");
  EXPECT_EQ(robustness_banner(load_report_data(folder), ""), "");
  const json stress = {
      {"schema", "gibench-stress/1"},
      {"summary", {{"pass", 1}, {"fail", 1}, {"known_limit", 0}, {"not_applicable", 0}}},
      {"cases",
       {{{"case", "scale-sweep"},
         {"algorithm", "path"},
         {"status", "pass"},
         {"figure_name", "lowest pass fraction"},
         {"figure", 1.0},
         {"threshold", ">= 0.9975"}},
        {{"case", kInjection},
         {"algorithm", "sppm"},
         {"status", "fail"},
         {"figure_name", "mean radiance"},
         {"figure", 59.6},
         {"detail", "leak"}}}}};
  std::ofstream(folder / "stress.json") << stress.dump();
  const std::string section = robustness_section(load_report_data(folder));
  const std::string banner = robustness_banner(load_report_data(folder), "");
  EXPECT_NE(banner.find("1 of 2 stress rows fails. 0 are known limits"), std::string::npos)
      << banner;
  EXPECT_NE(banner.find("1 is not a known limit: new findings"), std::string::npos) << banner;
  EXPECT_NE(banner.find("<code>docs/stress.md</code>"), std::string::npos);
  EXPECT_EQ(banner.find("<a href=\"docs"), std::string::npos);
  EXPECT_NE(robustness_banner(load_report_data(folder), "../docs/stress.md")
                .find("<a href=\"../docs/stress.md\">"),
            std::string::npos);
  EXPECT_NE(section.find("scale-sweep"), std::string::npos);
  EXPECT_NE(section.find("mean radiance: 59.6"), std::string::npos);
  EXPECT_EQ(section.find(kInjection), std::string::npos);
  EXPECT_NE(section.find("&lt;script&gt;"), std::string::npos);
  json broken = stress;
  broken["cases"][1]["status"] = "passed";
  std::ofstream(folder / "stress.json") << broken.dump();
  try {
    load_report_data(folder);
    ADD_FAILURE() << "a bad status was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cases[1].status"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gibench
