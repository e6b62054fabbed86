// The pinned references committed in scenes/references (docs/references.md): each still
// matches its scene's content hash and its EXR hash, lives in the folder the lookup looks
// for, stays small, and holds the samples docs/references.md promises. Fast: nothing renders
// (the `committed_pins_verify` test renders them afresh).
#include <gtest/gtest.h>

#include <map>

#include "harness/pin_verification.h"
#include "harness/pinned_reference.h"

namespace gibench {
namespace {

namespace fs = std::filesystem;

const fs::path kPinned = fs::path(GIBENCH_SCENES_DIR) / "references";

TEST(CommittedPins, EveryPinMatchesItsSceneAndItsExrHash) {
  const std::vector<fs::path> folders = list_pin_folders(kPinned);
  ASSERT_FALSE(folders.empty()) << "no pins in " << kPinned;
  for (const fs::path& folder : folders) {
    SCOPED_TRACE(folder.string());
    ResolvedPin resolved;
    // Content hash of the scene at the pin's resolution, EXR hash, EXR size.
    ASSERT_NO_THROW(resolved = resolve_pin_for_verification(folder, GIBENCH_SOURCE_DIR));
    const int width = resolved.pin.mean.width, height = resolved.pin.mean.height;
    EXPECT_EQ(folder.filename().string(), pin_folder_name(resolved.scene_file, width, height));
    EXPECT_EQ(
        load_pinned_reference(resolved.scene_file, std::make_pair(width, height), kPinned).folder,
        folder);
    // Recorded relative to the repository, so the pin works in any clone.
    EXPECT_TRUE(fs::path(resolved.pin.provenance["scene_file"].get<std::string>()).is_relative());
    EXPECT_LE(fs::file_size(folder / "reference.exr"), 4u << 20);
    size_t files = 0;
    for ([[maybe_unused]] const auto& item : fs::directory_iterator(folder)) ++files;
    EXPECT_EQ(files, 2u) << "a pin folder holds reference.exr and provenance.json only";
    for (const char* key : {"wall_seconds", "noise_mean_relative_standard_error",
                            "noise_floor_rel_mse", "provenance", "algorithm", "exr_bytes"})
      EXPECT_TRUE(resolved.pin.provenance.contains(key)) << key;
  }
}

// The pins the check suite and the default matrix are measured against, with the least
// samples (path) or photons (sppm) each must hold (docs/references.md, "The shipped pins"):
// 64 times the largest run measured against it, and for the matrix's 3-second cells twice
// what this machine reaches (a faster machine): path 346 spp at 128x128, sppm 2.82 M photons
// at 20,000 per pass (glass-table, a closed room: 2.04 M); bdpt on door-ajar reaches 40 spp,
// and its pin holds 64 x that, not twice (docs/references.md says so); the path tracer reaches
// 466 spp on glossy-plates; for the check suite 64 x its
// pooled 1,024 spp, and 64 x a 64-pass sppm run at 20,000 photons per pass.
TEST(CommittedPins, TheShippedPinsHoldWhatTheDocumentationPromises) {
  struct Expected {
    const char* algorithm;
    uint64_t at_least;  // samples per pixel, or photons for sppm; 0 for a closed form
  };
  const std::map<std::string, Expected> shipped = {
      {"cornell-box-32x32", {"path", 64 * 1024}},
      {"cornell-spheres-32x32", {"path", 64 * 1024}},
      {"furnace-32x32", {"closed_form", 0}},
      {"furnace-rho09-16x16", {"closed_form", 0}},
      {"caustic-point-32x32", {"sppm", 64ull * 64 * 20000}},
      {"cornell-box-128x128", {"path", 64 * 2 * 346}},
      {"cornell-spheres-128x128", {"path", 64 * 2 * 346}},
      {"furnace-128x128", {"closed_form", 0}},
      {"caustic-point-128x128", {"sppm", 64ull * 2 * 2820000}},
      {"door-ajar-128x128", {"bdpt", 64 * 40}},
      {"glass-table-128x128", {"sppm", 64ull * 2 * 2040000}},
      {"glossy-plates-128x128", {"path", 64 * 2 * 466}},
  };
  for (const auto& [name, expected] : shipped) {
    SCOPED_TRACE(name);
    const Reference pin = read_pin_folder(kPinned / name);
    const nlohmann::json& p = pin.provenance;
    EXPECT_EQ(p["algorithm"]["name"], expected.algorithm);
    if (std::string(expected.algorithm) == "closed_form") {
      EXPECT_EQ(p["noise_floor_rel_mse"], 0.0);
    } else if (std::string(expected.algorithm) == "sppm") {
      EXPECT_GE(p["stats"]["photons_emitted"].get<uint64_t>(), expected.at_least);
    } else {
      EXPECT_GE(p["passes"].get<uint64_t>(), expected.at_least);
    }
  }
}

}  // namespace
}  // namespace gibench
