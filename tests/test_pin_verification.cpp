// Verifying pins (`gibench reference --verify`): a correct pin agrees, a closed-form pin is
// compared with unlimited bounces, and a pin whose image is 3 % off — too little for the
// per-pixel test — is caught by the image-mean test (the mutation check). Bad options and
// pins that cannot be verified are InputErrors.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "common/input_error.h"
#include "harness/pin_maker.h"
#include "harness/pin_verification.h"
#include "harness/pinned_reference.h"
#include "pin_fixtures.h"

namespace gibench {
namespace {

namespace fs = std::filesystem;
using testing_pins::FurnaceSpec;
using testing_pins::scale_pin_image;
using testing_pins::write_furnace;

class PinVerificationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("gibench_test_pin_verification_" + std::to_string(getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
    pins_ = root_ / "pins";
  }
  void TearDown() override { fs::remove_all(root_); }

  Reference pin(const fs::path& scene, std::optional<uint64_t> spp) {
    PinRequest r;
    r.scene_file = scene;
    r.pinned_folder = pins_;
    r.source_dir = root_;
    r.samples_per_pixel = spp;
    r.closed_form = !spp;
    return make_pin(r);
  }
  // `seeds` 0: the default for the pin's algorithm.
  VerifyOptions options(uint64_t spp, size_t seeds = 4) const {
    VerifyOptions o;
    o.samples_per_pixel = spp;
    if (seeds > 0) o.seeds = seeds;
    o.source_dir = root_;
    return o;
  }
  PinVerdict verify(const fs::path& folder, const VerifyOptions& o) {
    return verify_pin(resolve_pin_for_verification(folder, root_), o);
  }

  fs::path root_, pins_;
};

TEST_F(PinVerificationTest, CorrectRenderedPinAgrees) {
  const Reference made = pin(write_furnace(root_ / "furnace.json"), 1024);
  const PinVerdict verdict = verify(made.folder, options(64));
  EXPECT_TRUE(verdict.agrees()) << verdict.summary_line();
  EXPECT_TRUE(verdict.pixel_test_applied);
  EXPECT_EQ(verdict.pixel.tests, 8u * 8u * 3u);
  EXPECT_EQ(verdict.seeds, (std::vector<uint64_t>{1, 2, 3, 4}));  // none is the pin's seed 0
  EXPECT_EQ(verdict.passes, (std::vector<uint64_t>(4, 64)));
  EXPECT_EQ(verdict.mean.fresh_error_source, "film variance");
  EXPECT_GT(verdict.mean.pinned_standard_error, 0.0);
  EXPECT_NEAR(verdict.mean.pinned, 2.0 * (1.0 - std::pow(0.5, 65)), 0.02);
  EXPECT_NE(verdict.summary_line().find("agrees   furnace-8x8 (path vs path, 4 seeds x 64"),
            std::string::npos)
      << verdict.summary_line();
}

TEST_F(PinVerificationTest, ClosedFormPinIsComparedWithUnlimitedBounces) {
  FurnaceSpec spec;
  spec.albedo = 0.9;  // at 64 bounces the path tracer would be 0.1 % low: L (1 − 0.9^65)
  const Reference made = pin(write_furnace(root_ / "furnace.json", spec), std::nullopt);
  const PinVerdict verdict = verify(made.folder, options(64));
  EXPECT_EQ(verdict.pinned_algorithm, "closed_form");
  EXPECT_EQ(verdict.fresh_algorithm, "path");
  EXPECT_EQ(verdict.fresh_settings["settings"]["max_bounces"], -1);
  EXPECT_EQ(verdict.mean.pinned_standard_error, 0.0);
  EXPECT_NEAR(verdict.mean.pinned, 10.0, 1e-5);
  EXPECT_TRUE(verdict.agrees()) << verdict.summary_line();
}

TEST_F(PinVerificationTest, ThreePercentScaledPinFailsTheImageMeanNotThePixels) {
  const Reference made = pin(write_furnace(root_ / "furnace.json"), 1024);
  const fs::path broken = root_ / "broken" / made.folder.filename();
  fs::create_directories(broken);
  fs::copy(made.folder, broken, fs::copy_options::recursive);
  scale_pin_image(broken, 0.97);
  const PinVerdict verdict = verify(broken, options(64));
  EXPECT_FALSE(verdict.agrees()) << verdict.summary_line();
  EXPECT_FALSE(verdict.mean.passed);
  EXPECT_GT(verdict.mean.z, kMeanZLimit);  // fresh above the lowered pin
  EXPECT_NEAR(verdict.mean.relative_difference, 1.0 / 0.97 - 1.0, 0.01);
  // Each pixel moved by less than its standard error: the per-pixel test cannot see it.
  EXPECT_TRUE(verdict.pixel_gate.passed) << verdict.summary_line();
  EXPECT_NE(verdict.summary_line().find("DISAGREES"), std::string::npos);
  // The unbroken pin, same seeds, agrees: the mutation is what fails.
  EXPECT_TRUE(verify(made.folder, options(64)).agrees());
}

// The spheres' caustics reach the path tracer through rare, bright paths: a short fresh run
// misses most of them and its own per-pixel variance comes out far too small (at 16x16, 4 x
// 256 spp against a 65,536-spp pin, 8 % of the pixel tests failed on unmodified code before
// verify took the pin's per-sample variance where it is larger). Here the pin agrees, and a
// 3 % error still fails (4 x 2,048 spp, so the image mean's standard error is well below 1 %).
TEST_F(PinVerificationTest, HeavyTailedPixelsUseThePinsSampleVariance) {
  PinRequest request;
  request.scene_file = fs::path(GIBENCH_SCENES_DIR) / "cornell-spheres.json";
  request.resolution = std::make_pair(16, 16);
  request.pinned_folder = pins_;
  request.source_dir = GIBENCH_SOURCE_DIR;
  request.samples_per_pixel = 16384;
  const Reference made = make_pin(request);
  auto check = [&](const fs::path& folder) {
    return verify_pin(resolve_pin_for_verification(folder, GIBENCH_SOURCE_DIR), options(2048));
  };
  const PinVerdict verdict = check(made.folder);
  EXPECT_TRUE(verdict.agrees()) << verdict.summary_line();
  const fs::path broken = root_ / "broken" / made.folder.filename();
  fs::create_directories(broken);
  fs::copy(made.folder, broken, fs::copy_options::recursive);
  scale_pin_image(broken, 0.97);
  const PinVerdict low = check(broken);
  EXPECT_FALSE(low.agrees()) << low.summary_line();
  EXPECT_FALSE(low.mean.passed) << low.summary_line();
}

// SPPM's film variance is no variance of the mean: its pins are judged by the spread of 16
// seeds' image means with Student's t, and the pixel test is reported without deciding.
TEST_F(PinVerificationTest, SppmPinsAreJudgedBySeedSpread) {
  const fs::path scene = root_ / "caustic.json";
  std::ofstream(scene) << R"({"format": 1, "reference_algorithm": "sppm",
    "camera": {"position": [0, 1, -3], "look_at": [0, 0.3, 0], "fov_y": 50,
               "resolution": [16, 16]},
    "materials": {"white": {"type": "diffuse", "albedo": [0.7, 0.7, 0.7]},
                  "glass": {"type": "dielectric", "ior": 1.5}},
    "shapes": [{"type": "quad", "material": "white",
                "vertices": [[-2, 0, -2], [-2, 0, 2], [2, 0, 2], [2, 0, -2]]},
               {"type": "sphere", "material": "glass", "center": [0, 0.5, 0], "radius": 0.4}],
    "lights": [{"type": "point", "position": [0, 3, 0], "intensity": [10, 10, 10]}]})";
  PinRequest request;
  request.scene_file = scene;
  request.pinned_folder = pins_;
  request.source_dir = root_;
  request.samples_per_pixel = 512;
  request.settings["photons_per_pass"] = "10000";
  const Reference made = make_pin(request);

  const PinVerdict verdict = verify(made.folder, options(16, 0));
  EXPECT_EQ(verdict.seeds.size(), kSeedsForSpread);
  EXPECT_EQ(verdict.fresh_settings["settings"]["photons_per_pass"], 10000);  // the pin's own
  EXPECT_FALSE(verdict.pixel_test_applied);
  EXPECT_GT(verdict.pixel.tests, 0u);  // computed and reported all the same
  EXPECT_EQ(verdict.mean.degrees_of_freedom, kSeedsForSpread - 1);
  EXPECT_GT(verdict.mean.limit, kMeanZLimit);
  EXPECT_NE(verdict.mean.fresh_error_source.find("16 seeds"), std::string::npos);
  EXPECT_TRUE(verdict.agrees()) << verdict.summary_line();

  // A pin 10 % low is caught (a 3 % one needs more photons than a unit test can afford:
  // tests/committed_pins_verify.sh scales the shipped caustic pin by 0.97).
  const fs::path broken = root_ / "broken" / made.folder.filename();
  fs::create_directories(broken);
  fs::copy(made.folder, broken, fs::copy_options::recursive);
  scale_pin_image(broken, 0.9);
  const PinVerdict low = verify(broken, options(16, 0));
  EXPECT_FALSE(low.agrees()) << low.summary_line();

  EXPECT_THROW(verify(made.folder, options(8, 2)), InputError);  // no spread from 2 seeds
}

TEST_F(PinVerificationTest, BadOptionsAndUnverifiablePinsAreInputErrors) {
  const fs::path scene = write_furnace(root_ / "furnace.json");
  const Reference made = pin(scene, 64);
  VerifyOptions no_budget = options(64);
  no_budget.samples_per_pixel.reset();
  EXPECT_THROW(verify(made.folder, no_budget), InputError);
  VerifyOptions both = options(64);
  both.seconds = 1.0;
  EXPECT_THROW(verify(made.folder, both), InputError);

  EXPECT_EQ(pins_to_verify(pins_, {}, root_), std::vector<fs::path>{made.folder});
  EXPECT_EQ(pins_to_verify(pins_, {{scene}, std::make_pair(8, 8)}, root_),
            std::vector<fs::path>{made.folder});
  EXPECT_THROW(pins_to_verify(pins_, {{scene}, std::make_pair(4, 4)}, root_), InputError);
  EXPECT_THROW(pins_to_verify(pins_, {{}, std::make_pair(4, 4)}, root_), InputError);
  EXPECT_THROW(pins_to_verify(pins_, {{write_furnace(root_ / "other.json")}, {}}, root_),
               InputError);
  EXPECT_THROW(pins_to_verify(root_ / "empty", {}, root_), InputError);

  fs::remove(scene);
  EXPECT_THROW(resolve_pin_for_verification(made.folder, root_), InputError);
}

}  // namespace
}  // namespace gibench
