// Pinned references: making a pin (the store's image, provenance, no overwrite without
// --replace, nothing half-written), finding it by content hash, the errors for a missing,
// stale or corrupt pin, the white furnace's closed form and its refusals, and the
// "reference": {"pinned": ...} configuration of matrices and check suites.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "common/content_hash.h"
#include "common/input_error.h"
#include "harness/check_suite.h"
#include "harness/closed_form_reference.h"
#include "harness/matrix_config.h"
#include "harness/matrix_runner.h"
#include "harness/pin_maker.h"
#include "harness/pinned_reference.h"
#include "harness/render_job.h"
#include "pin_fixtures.h"
#include "reports/report_writer.h"

namespace gibench {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing_pins::FurnaceSpec;
using testing_pins::write_furnace;

class PinnedReferenceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("gibench_test_pinned_" + std::to_string(getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
    pins_ = root_ / "pins";
  }
  void TearDown() override { fs::remove_all(root_); }

  PinRequest rendered(const fs::path& scene, uint64_t spp = 16) const {
    PinRequest r;
    r.scene_file = scene;
    r.pinned_folder = pins_;
    r.source_dir = root_;
    r.samples_per_pixel = spp;
    return r;
  }
  PinRequest closed_form(const fs::path& scene) const {
    PinRequest r = rendered(scene);
    r.samples_per_pixel.reset();
    r.closed_form = true;
    return r;
  }

  // The InputError's message, or a test failure when `body` does not throw one.
  template <class Body>
  std::string input_error(Body body) {
    try {
      body();
    } catch (const InputError& e) {
      return e.what();
    }
    ADD_FAILURE() << "expected an InputError";
    return "";
  }

  fs::path root_, pins_;
};

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST_F(PinnedReferenceTest, RenderedPinIsTheStoreImageWithItsProvenance) {
  const fs::path scene = write_furnace(root_ / "furnace.json");
  PinRequest request = rendered(scene);
  request.progress = true;  // rendered in steps: the same image as one call
  const Reference pin = make_pin(request);
  EXPECT_EQ(pin.origin, Reference::Origin::Pinned);
  EXPECT_EQ(pin.folder, pins_ / "furnace-8x8");

  ReferenceRequest store_request;
  store_request.scene_file = scene;
  store_request.samples_per_pixel = 16;
  const Reference stored = obtain_reference(store_request, root_ / "store");
  EXPECT_EQ(pin.mean.pixels, stored.mean.pixels);
  EXPECT_EQ(pin.variance_of_mean.pixels, stored.variance_of_mean.pixels);

  const json& p = pin.provenance;
  EXPECT_EQ(p["pinned"], true);
  EXPECT_EQ(p["scene_file"], "furnace.json");  // relative to the source folder
  EXPECT_EQ(p["scene_content_hash"],
            scene_content_hash(load_scene_for_render(scene, std::nullopt)));
  EXPECT_EQ(p["exr_hash_xxh3"], hash_file(pin.exr));
  EXPECT_EQ(p["resolution"], json({8, 8}));
  EXPECT_EQ(p["algorithm"]["name"], "path");
  EXPECT_TRUE(p["algorithm"]["settings"].contains("max_bounces"));
  EXPECT_EQ(p["passes"], 16);
  EXPECT_EQ(p["seed"], 0);
  EXPECT_GT(p["wall_seconds"].get<double>(), 0.0);
  EXPECT_TRUE(p["provenance"].contains("code_version"));
  EXPECT_TRUE(p["provenance"].contains("cpu"));
  const double noise = p["noise_mean_relative_standard_error"];
  EXPECT_GT(noise, 0.0);
  EXPECT_DOUBLE_EQ(p["noise_floor_rel_mse"].get<double>(), noise * noise);
  EXPECT_NE(p["key"], stored.provenance["key"]);  // a pin is not a store entry
  // Nothing but the pin is left in the folder.
  size_t entries = 0;
  for ([[maybe_unused]] const auto& item : fs::directory_iterator(pins_)) ++entries;
  EXPECT_EQ(entries, 1u);
}

TEST_F(PinnedReferenceTest, LookupLoadsThePinAndRendersNothing) {
  const fs::path scene = write_furnace(root_ / "furnace.json");
  const Reference made = make_pin(rendered(scene));
  ReferenceRequest request;
  request.scene_file = scene;
  request.pinned_folder = pins_;
  request.samples_per_pixel = 4096;  // does not apply to a pin
  const Reference loaded = obtain_reference(request, root_ / "store");
  EXPECT_EQ(loaded.origin, Reference::Origin::Pinned);
  EXPECT_EQ(loaded.mean.pixels, made.mean.pixels);
  EXPECT_EQ(loaded.provenance, made.provenance);
  EXPECT_FALSE(fs::exists(root_ / "store"));
  const ReferenceLookup lookup = look_up_reference(request, root_ / "store");
  ASSERT_TRUE(lookup.stored.has_value());
  EXPECT_EQ(lookup.key, made.provenance["key"]);

  // The same content under another file name finds the same pin.
  const fs::path copy = write_furnace(root_ / "copy.json");
  EXPECT_EQ(load_pinned_reference(copy, std::nullopt, pins_).folder, made.folder);
  // The resolution is part of the content: 4x4 has no pin.
  EXPECT_THROW(load_pinned_reference(scene, std::make_pair(4, 4), pins_), InputError);
}

TEST_F(PinnedReferenceTest, MissingPinSaysHowToMakeOne) {
  const fs::path scene = write_furnace(root_ / "furnace.json");
  const std::string message =
      input_error([&] { load_pinned_reference(scene, std::make_pair(4, 4), pins_); });
  EXPECT_TRUE(contains(message, scene.string())) << message;
  EXPECT_TRUE(contains(message, pins_.string())) << message;
  EXPECT_TRUE(contains(message, "at 4x4")) << message;
  EXPECT_TRUE(contains(message, "does not exist")) << message;
  EXPECT_TRUE(
      contains(message, "gibench reference --scene " + scene.string() + " --resolution 4x4 --pin"))
      << message;
}

TEST_F(PinnedReferenceTest, StalePinIsRefusedWithBothHashes) {
  const fs::path scene = write_furnace(root_ / "furnace.json");
  const Reference pin = make_pin(rendered(scene));
  FurnaceSpec changed;
  changed.albedo = 0.6;
  write_furnace(scene, changed);
  const std::string message =
      input_error([&] { load_pinned_reference(scene, std::nullopt, pins_); });
  EXPECT_TRUE(contains(message, scene.string())) << message;
  EXPECT_TRUE(contains(message, pin.folder.string())) << message;
  EXPECT_TRUE(contains(message, "changed since it was pinned")) << message;
  EXPECT_TRUE(contains(message, pin.provenance["scene_content_hash"].get<std::string>()))
      << message;
  EXPECT_TRUE(contains(message, "--replace")) << message;
  // Verification sees the same.
  EXPECT_THROW(check_pin_matches_scene(pin, scene), InputError);
}

TEST_F(PinnedReferenceTest, CorruptOrMissingFilesAreRefusedNeverRead) {
  const fs::path scene = write_furnace(root_ / "furnace.json");
  const Reference pin = make_pin(rendered(scene));
  const std::string good_exr = read_text_file(pin.exr);

  std::string bytes = good_exr;
  bytes[bytes.size() / 2] ^= 0x40;
  std::ofstream(pin.exr, std::ios::binary) << bytes;
  std::string message = input_error([&] { load_pinned_reference(scene, std::nullopt, pins_); });
  EXPECT_TRUE(contains(message, scene.string())) << message;
  EXPECT_TRUE(contains(message, pin.exr.string())) << message;
  EXPECT_TRUE(contains(message, "truncated or corrupt")) << message;

  fs::resize_file(pin.exr, good_exr.size() / 2);
  message = input_error([&] { load_pinned_reference(scene, std::nullopt, pins_); });
  EXPECT_TRUE(contains(message, "truncated or corrupt")) << message;

  fs::remove(pin.exr);
  message = input_error([&] { load_pinned_reference(scene, std::nullopt, pins_); });
  EXPECT_TRUE(contains(message, "is missing")) << message;

  std::ofstream(pin.exr, std::ios::binary) << good_exr;
  std::ofstream(pin.provenance_file) << "{\"pinned\": ";
  message = input_error([&] { load_pinned_reference(scene, std::nullopt, pins_); });
  EXPECT_TRUE(contains(message, pin.provenance_file.string())) << message;
}

TEST_F(PinnedReferenceTest, ExistingPinIsReplacedOnlyWhenAsked) {
  const fs::path scene = write_furnace(root_ / "furnace.json");
  const Reference first = make_pin(rendered(scene));
  const std::string hash = hash_file(first.exr);
  PinRequest again = rendered(scene);
  again.seed = 7;
  const std::string message = input_error([&] { make_pin(again); });
  EXPECT_TRUE(contains(message, first.folder.string())) << message;
  EXPECT_TRUE(contains(message, "already there")) << message;
  EXPECT_TRUE(contains(message, "--replace")) << message;
  EXPECT_EQ(hash_file(first.exr), hash);

  again.replace = true;
  const Reference second = make_pin(again);
  EXPECT_EQ(second.folder, first.folder);
  EXPECT_EQ(second.provenance["seed"], 7);
  EXPECT_NE(hash_file(second.exr), hash);
  size_t entries = 0;
  for ([[maybe_unused]] const auto& item : fs::directory_iterator(pins_)) ++entries;
  EXPECT_EQ(entries, 1u);  // the old pin and the temporary folder are gone
}

TEST_F(PinnedReferenceTest, PinRequestsNeedExactlyOneBudget) {
  const fs::path scene = write_furnace(root_ / "furnace.json");
  PinRequest neither = rendered(scene);
  neither.samples_per_pixel.reset();
  EXPECT_TRUE(contains(input_error([&] { make_pin(neither); }), "--closed-form"));
  PinRequest both = closed_form(scene);
  both.samples_per_pixel = 16;
  EXPECT_TRUE(contains(input_error([&] { make_pin(both); }), "exactly one"));
  PinRequest with_settings = closed_form(scene);
  with_settings.settings["max_bounces"] = "3";
  EXPECT_TRUE(contains(input_error([&] { make_pin(with_settings); }), "no algorithm settings"));
  EXPECT_FALSE(fs::exists(pins_));
}

TEST_F(PinnedReferenceTest, ClosedFormFurnaceIsExactWithZeroVariance) {
  FurnaceSpec spec;
  spec.albedo = 0.75;
  spec.emission = 1.5;
  spec.camera_z = 0.4;  // anywhere strictly inside
  const Reference pin = make_pin(closed_form(write_furnace(root_ / "furnace.json", spec)));
  const float expected = 1.5f / (1.0f - 0.75f);  // 6, exact in float
  for (size_t i = 0; i < pin.mean.pixels.size(); ++i) {
    EXPECT_EQ(pin.mean.pixels[i], dvec3(expected));
    EXPECT_EQ(pin.variance_of_mean.pixels[i], dvec3(0.0));
  }
  const json& p = pin.provenance;
  EXPECT_EQ(p["algorithm"]["name"], "closed_form");
  EXPECT_EQ(p["algorithm"]["formula"], "L = Le / (1 - rho)");
  EXPECT_EQ(p["algorithm"]["rho"], json({0.75, 0.75, 0.75}));
  EXPECT_EQ(p["algorithm"]["Le"], json({1.5, 1.5, 1.5}));
  EXPECT_EQ(p["scene_reference_algorithm"], "path");
  EXPECT_EQ(p["noise_mean_relative_standard_error"], 0.0);
  EXPECT_EQ(p["noise_floor_rel_mse"], 0.0);
  EXPECT_TRUE(p["passes"].is_null());
}

TEST_F(PinnedReferenceTest, ClosedFormNamesTheConditionThatFails) {
  struct Case {
    const char* what;
    FurnaceSpec spec;
    const char* where;
    const char* says;
  };
  FurnaceSpec two_shapes, bright, one_sided, outside, lit;
  two_shapes.extra_shapes =
      R"(, {"type": "sphere", "material": "grey", "center": [0, 0, 0], "radius": 0.1})";
  bright.albedo = 1.0;
  one_sided.two_sided = false;
  outside.camera_z = -1.0;  // on the surface is not strictly inside
  lit.lights = R"("lights": [{"type": "point", "position": [0, 0.5, 0], "intensity": [1, 1, 1]}])";
  const Case cases[] = {
      {"two shapes", two_shapes, "shapes", "2 shapes"},
      {"albedo 1", bright, "materials.grey.albedo", "0 <= rho < 1"},
      {"one-sided", one_sided, "shapes[0].two_sided_emission", "both sides"},
      {"camera outside", outside, "camera.position", "not strictly inside"},
      {"point light", lit, "lights", "1 point"},
  };
  for (const Case& c : cases) {
    const fs::path file = write_furnace(root_ / "furnace.json", c.spec);
    const std::string message = input_error(
        [&] { white_furnace_closed_form(load_scene_for_render(file, std::nullopt), file); });
    EXPECT_TRUE(contains(message, file.string() + ": " + c.where)) << c.what << ": " << message;
    EXPECT_TRUE(contains(message, c.says)) << c.what << ": " << message;
  }
  // A mirror sphere and a mesh: the material and the shape kind.
  const fs::path mirror_file = root_ / "mirror.json";
  write_furnace(mirror_file);
  std::string text = read_text_file(mirror_file);
  text.replace(text.find("\"material\": \"grey\""), 18, "\"material\": \"chrome\"");
  std::ofstream(mirror_file) << text;
  EXPECT_TRUE(contains(input_error([&] {
                         white_furnace_closed_form(load_scene_for_render(mirror_file, std::nullopt),
                                                   mirror_file);
                       }),
                       "is not diffuse"));
  const fs::path box = fs::path(GIBENCH_SCENES_DIR) / "cornell-box.json";
  const std::string message = input_error([&] { make_pin(closed_form(box)); });
  EXPECT_TRUE(contains(message, box.string() + ": shapes")) << message;
  EXPECT_FALSE(fs::exists(pins_));
  // The shipped furnaces have closed forms.
  const fs::path furnace = fs::path(GIBENCH_SCENES_DIR) / "check" / "furnace-rho09.json";
  EXPECT_NEAR(
      white_furnace_closed_form(load_scene_for_render(furnace, std::nullopt), furnace).radiance[0],
      10.0, 1e-5);
}

TEST_F(PinnedReferenceTest, ConfigurationsChooseExactlyOneReferenceForm) {
  const json matrix = {{"format", 1},         {"scenes", {"furnace.json"}},
                       {"algorithms", "all"}, {"budgets", {{{"samples", 4}}}},
                       {"seeds", {1}},        {"reference", {{"pinned", "refs"}}}};
  const MatrixConfig config = parse_matrix_config(matrix, "m.json", root_);
  ASSERT_TRUE(config.reference_pinned_folder.has_value());
  EXPECT_EQ(*config.reference_pinned_folder, root_ / "refs");
  EXPECT_EQ(config.source["reference"]["pinned"], (root_ / "refs").string());
  EXPECT_FALSE(parse_matrix_config(config.source, "again.json", "/elsewhere")
                   .reference_pinned_folder->is_relative());

  json both = matrix;
  both["reference"]["samples"] = 64;
  EXPECT_TRUE(
      contains(input_error([&] { parse_matrix_config(both, "m.json", root_); }),
               "m.json: reference.samples: a pinned reference was made with its own samples"));
  json empty = matrix;
  empty["reference"]["pinned"] = "";
  EXPECT_TRUE(contains(input_error([&] { parse_matrix_config(empty, "m.json", root_); }),
                       "m.json: reference.pinned"));

  const json suite = {{"format", 1},
                      {"baselines", "b.json"},
                      {"reference", {{"pinned", "../references"}}},
                      {"cases",
                       {{{"name", "c"},
                         {"scene", "s.json"},
                         {"algorithm", "path"},
                         {"seeds", {1}},
                         {"samples", 4},
                         {"gates", {{"consistency", json::object()}}}}}}};
  const CheckSuite parsed = parse_check_suite(suite, "suite.json", root_ / "check");
  EXPECT_EQ(*parsed.reference_pinned_folder, root_ / "references");
  json suite_both = suite;
  suite_both["reference"]["seed"] = 1;
  EXPECT_TRUE(contains(input_error([&] { parse_check_suite(suite_both, "suite.json", root_); }),
                       "suite.json: reference.seed"));
}

TEST_F(PinnedReferenceTest, MatrixCellsRecordThePinTheyWereMeasuredAgainst) {
  const fs::path scene = write_furnace(root_ / "furnace.json");
  make_pin(rendered(scene, 64));
  json matrix = {{"format", 1},
                 {"scenes", {"furnace.json"}},
                 {"algorithms", {{{"name", "path"}}}},
                 {"budgets", {{{"samples", 4}}}},
                 {"seeds", {1}},
                 {"reference", {{"pinned", "pins"}}}};
  MatrixOptions options;
  options.out = root_ / "out";
  options.store = root_ / "store";
  const MatrixSummary summary = run_matrix(parse_matrix_config(matrix, "m.json", root_), options);
  EXPECT_EQ(summary.cells_failed, 0u);
  const json pinned =
      load_json_file(options.out / "cells" / "furnace__path__4spp__seed1" / "cell.json");
  EXPECT_EQ(pinned["status"], "ok");
  EXPECT_EQ(pinned["reference"]["origin"], "pinned");
  EXPECT_EQ(pinned["reference"]["folder"], fs::absolute(pins_ / "furnace-8x8").string());
  EXPECT_FALSE(fs::exists(options.store / "references"));  // nothing was rendered for it
  // The report's reference table says where the reference came from.
  const std::string html = read_text_file(write_report(options.out).file);
  EXPECT_TRUE(contains(html, "pinned: committed to the repository")) << "no origin row";
  EXPECT_TRUE(contains(html, "pin key"));

  // A scene without a pin stops the matrix before anything is written.
  FurnaceSpec other;
  other.albedo = 0.3;
  write_furnace(root_ / "unpinned.json", other);
  matrix["scenes"].push_back("unpinned.json");
  options.out = root_ / "out-missing";
  const std::string message =
      input_error([&] { run_matrix(parse_matrix_config(matrix, "m.json", root_), options); });
  EXPECT_TRUE(contains(message, "unpinned.json")) << message;
  EXPECT_TRUE(contains(message, "no pinned reference")) << message;
  EXPECT_FALSE(fs::exists(options.out / "cells"));
}

}  // namespace
}  // namespace gibench
