// The reference store: reuse when nothing changed, rebuild when the scene, resolution or
// settings change, detect corrupt files, refuse references that cannot be right.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "common/image_io.h"
#include "common/input_error.h"
#include "harness/reference_store.h"

namespace gibench {
namespace {

namespace fs = std::filesystem;

class ReferenceStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("gibench_test_reference_store_" + std::to_string(getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
    store_ = root_ / "store";
  }
  void TearDown() override { fs::remove_all(root_); }

  // The furnace scene with a chosen albedo, as a file of its own.
  fs::path furnace(double albedo, const std::string& name = "furnace.json") {
    const fs::path file = root_ / name;
    std::ofstream(file) << R"({"format": 1, "camera": {"position": [0,0,0], "direction": [0,0,1],
      "fov_y": 60, "resolution": [8, 8]},
      "materials": {"grey": {"type": "diffuse", "albedo": [)"
                        << albedo << "," << albedo << "," << albedo << R"(]}},
      "shapes": [{"type": "sphere", "material": "grey", "center": [0,0,0], "radius": 1,
                  "emission": [1,1,1], "two_sided_emission": true}]})";
    return file;
  }

  ReferenceRequest request(const fs::path& scene, uint64_t spp = 16) {
    ReferenceRequest r;
    r.scene_file = scene;
    r.samples_per_pixel = spp;
    return r;
  }

  fs::path root_, store_;
};

TEST_F(ReferenceStoreTest, BuiltOnceThenReused) {
  const Reference first = obtain_reference(request(furnace(0.5)), store_);
  EXPECT_EQ(first.origin, Reference::Origin::Built);
  EXPECT_EQ(first.mean.width, 8);
  const auto written = fs::last_write_time(first.exr);
  const Reference second = obtain_reference(request(furnace(0.5)), store_);
  EXPECT_EQ(second.origin, Reference::Origin::Reused);
  EXPECT_EQ(second.folder, first.folder);
  EXPECT_EQ(fs::last_write_time(second.exr), written);
  EXPECT_EQ(second.mean.pixels, first.mean.pixels);
  EXPECT_EQ(second.variance_of_mean.pixels, first.variance_of_mean.pixels);
  // Provenance: algorithm, settings, samples, seed, time, version, noise.
  const auto& p = second.provenance;
  EXPECT_EQ(p["algorithm"]["name"], "path");
  EXPECT_TRUE(p["algorithm"]["settings"].contains("max_bounces"));
  EXPECT_EQ(p["passes"], 16);
  EXPECT_EQ(p["seed"], 0);
  EXPECT_TRUE(p["time_seconds"].contains("render"));
  EXPECT_TRUE(p["provenance"].contains("code_version"));
  EXPECT_GT(p["noise_mean_relative_standard_error"].get<double>(), 0.0);
  EXPECT_EQ(p["identity"]["scene_content_hash"].get<std::string>().size(), 16u);
}

TEST_F(ReferenceStoreTest, AnythingThatChangesTheImageChangesTheKey) {
  const fs::path base = obtain_reference(request(furnace(0.5)), store_).folder;
  ReferenceRequest resized = request(furnace(0.5));
  resized.resolution = std::make_pair(4, 4);
  ReferenceRequest more_samples = request(furnace(0.5), 32);
  ReferenceRequest other_settings = request(furnace(0.5));
  other_settings.settings["max_bounces"] = "2";
  ReferenceRequest other_seed = request(furnace(0.5));
  other_seed.seed = 1;
  for (const ReferenceRequest& changed :
       {resized, request(furnace(0.6)), more_samples, other_settings, other_seed}) {
    const Reference ref = obtain_reference(changed, store_);
    EXPECT_EQ(ref.origin, Reference::Origin::Built);
    EXPECT_NE(ref.folder, base);
  }
  // The same content under another file name is the same reference.
  EXPECT_EQ(obtain_reference(request(furnace(0.5, "copy.json")), store_).origin,
            Reference::Origin::Reused);
}

TEST_F(ReferenceStoreTest, TruncatedOrCorruptFilesAreRebuiltNeverRead) {
  const Reference built = obtain_reference(request(furnace(0.5)), store_);
  fs::resize_file(built.exr, fs::file_size(built.exr) / 2);
  const Reference after_truncation = obtain_reference(request(furnace(0.5)), store_);
  EXPECT_EQ(after_truncation.origin, Reference::Origin::Built);
  EXPECT_NE(after_truncation.rebuild_reason.find("truncated or corrupt"), std::string::npos);
  EXPECT_EQ(after_truncation.mean.pixels, built.mean.pixels);  // same seed, same image

  std::ofstream(built.provenance_file) << "{\"key\": ";
  const Reference after_bad_json = obtain_reference(request(furnace(0.5)), store_);
  EXPECT_EQ(after_bad_json.origin, Reference::Origin::Built);
  EXPECT_NE(after_bad_json.rebuild_reason.find("corrupt"), std::string::npos);

  fs::remove(built.provenance_file);
  const Reference after_lost_provenance = obtain_reference(request(furnace(0.5)), store_);
  EXPECT_EQ(after_lost_provenance.origin, Reference::Origin::Built);
  EXPECT_EQ(obtain_reference(request(furnace(0.5)), store_).origin, Reference::Origin::Reused);
}

TEST_F(ReferenceStoreTest, ReferenceAlgorithmThatCannotSampleTheSceneIsRefused) {
  const fs::path scene = root_ / "caustic.json";
  std::ofstream(scene) << R"({"format": 1, "camera": {"position": [0,1,-3], "look_at": [0,0,0],
    "fov_y": 40, "resolution": [8, 8]},
    "materials": {"white": {"type": "diffuse", "albedo": [0.5,0.5,0.5]},
                  "glass": {"type": "dielectric", "ior": 1.5}},
    "shapes": [{"type": "quad", "material": "white",
                "vertices": [[-2,0,-2], [-2,0,2], [2,0,2], [2,0,-2]]},
               {"type": "sphere", "material": "glass", "center": [0,0.5,0], "radius": 0.4}],
    "lights": [{"type": "point", "position": [0,3,0], "intensity": [10,10,10]}]})";
  try {
    obtain_reference(request(scene), store_);
    FAIL() << "expected a refusal";
  } catch (const InputError& e) {
    EXPECT_NE(e.detail().find("cannot sample"), std::string::npos) << e.what();
    EXPECT_NE(e.detail().find("delta_light_caustics"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(store_ / "references"));
}

TEST_F(ReferenceStoreTest, NoiseFallsAsOneOverRootSamples) {
  const double coarse = obtain_reference(request(furnace(0.5), 16), store_)
                            .provenance["noise_mean_relative_standard_error"];
  const double fine = obtain_reference(request(furnace(0.5), 256), store_)
                          .provenance["noise_mean_relative_standard_error"];
  EXPECT_GT(coarse / fine, 3.0);  // √16 = 4
  EXPECT_LT(coarse / fine, 5.3);
}

TEST_F(ReferenceStoreTest, ExternalReferenceResolutionIsChecked) {
  Film film(8, 8);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) film.add_sample(x, y, Color(2.0f));
  write_exr(root_ / "external.exr", film);
  const Reference imported =
      import_external_reference(furnace(0.5), std::nullopt, root_ / "external.exr", store_);
  EXPECT_EQ(imported.origin, Reference::Origin::Imported);
  EXPECT_EQ(imported.mean.at(3, 3), dvec3(2.0));
  EXPECT_TRUE(imported.provenance["noise_mean_relative_standard_error"].is_null());

  Film wrong(16, 8);
  write_exr(root_ / "wrong.exr", wrong);
  try {
    import_external_reference(furnace(0.5), std::nullopt, root_ / "wrong.exr", store_);
    FAIL() << "expected a resolution error";
  } catch (const InputError& e) {
    EXPECT_NE(e.detail().find("16x8"), std::string::npos) << e.what();
    EXPECT_NE(e.detail().find("8x8"), std::string::npos) << e.what();
  }
  std::ofstream(root_ / "garbage.exr") << "not an image";
  EXPECT_THROW(import_external_reference(furnace(0.5), std::nullopt, root_ / "garbage.exr", store_),
               InputError);
}

TEST_F(ReferenceStoreTest, StoreFolderPrecedence) {
  EXPECT_EQ(reference_store_folder(fs::path("/explicit")), fs::path("/explicit"));
  setenv("GIBENCH_STORE", "/from-env", 1);
  EXPECT_EQ(reference_store_folder(std::nullopt), fs::path("/from-env"));
  unsetenv("GIBENCH_STORE");
  setenv("XDG_CACHE_HOME", "/xdg", 1);
  EXPECT_EQ(reference_store_folder(std::nullopt), fs::path("/xdg/gibench"));
  unsetenv("XDG_CACHE_HOME");
  setenv("HOME", "/home/someone", 1);
  EXPECT_EQ(reference_store_folder(std::nullopt), fs::path("/home/someone/.cache/gibench"));
}

}  // namespace
}  // namespace gibench
