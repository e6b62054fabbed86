// The benchmark matrix end to end on tiny configurations: results, not-applicable and failed
// cells, resuming, sharding and merging, configuration errors, derived statistics.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "common/input_error.h"
#include "harness/matrix_derived.h"
#include "harness/matrix_runner.h"

namespace gibench {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class MatrixTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("gibench_test_matrix_" + std::to_string(getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  json tiny_config() const {
    return {{"format", 1},
            {"name", "tiny"},
            {"scenes", {std::string(GIBENCH_SCENES_DIR) + "/furnace.json"}},
            {"resolution", {8, 8}},
            {"algorithms",
             {{{"name", "path"}},
              {{"name", "path"}, {"label", "path-direct"}, {"settings", {{"max_bounces", 1}}}}}},
            {"budgets", {{{"samples", 2}}, {{"samples", 4}}}},
            {"seeds", {1, 2}},
            {"reference", {{"samples", 64}}}};
  }

  MatrixOptions options(const std::string& out) const {
    MatrixOptions o;
    o.out = root_ / out;
    o.store = root_ / "store";
    return o;
  }

  static json results(const fs::path& out) {
    std::ifstream in(out / "results.json");
    return json::parse(in);
  }

  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(root_ / name) << text;
    return root_ / name;
  }

  fs::path root_;
};

TEST_F(MatrixTest, TinyMatrixEndToEnd) {
  const MatrixConfig config = parse_matrix_config(tiny_config(), "tiny.json", root_);
  const MatrixSummary summary = run_matrix(config, options("out"));
  EXPECT_EQ(summary.cells_in_run, 8u);
  EXPECT_EQ(summary.cells_computed, 8u);
  EXPECT_EQ(summary.cells_failed, 0u);
  const json r = results(root_ / "out");
  EXPECT_EQ(r["schema_version"], 1);
  EXPECT_TRUE(r["complete"].get<bool>());
  ASSERT_EQ(r["cells"].size(), 8u);
  for (const json& cell : r["cells"]) {
    EXPECT_EQ(cell["status"], "ok") << cell.dump();
    const size_t budget = cell["budget"]["samples"];
    // Geometric checkpoints: 1, 2 (, 4).
    ASSERT_EQ(cell["checkpoints"].size(), budget == 2 ? 2u : 3u);
    EXPECT_EQ(cell["checkpoints"].back()["passes"], budget);
    EXPECT_GT(cell["final_metrics"]["rel_mse"].get<double>(), 0.0);
    EXPECT_TRUE(cell["settings"].contains("max_bounces"));
    EXPECT_TRUE(fs::exists(root_ / "out" / cell["images"]["exr"].get<std::string>()));
    EXPECT_TRUE(fs::exists(root_ / "out" / cell["images"]["png"].get<std::string>()));
    EXPECT_GT(cell["stats"]["rays_cast"].get<uint64_t>(), 0u);
  }
  // The direct-light variant is biased on the furnace (L = 1.5 instead of 2): it ranks last
  // at equal samples, and its error does not fall with time.
  const json& ranking = r["derived"]["furnace"]["equal_samples"]["4spp"];
  ASSERT_EQ(ranking.size(), 2u);
  EXPECT_EQ(ranking[0]["label"], "path");
  EXPECT_EQ(ranking[1]["label"], "path-direct");
  EXPECT_TRUE(r["machine"].contains("cpu"));
  EXPECT_TRUE(r["machine"]["libraries"].contains("embree"));
}

TEST_F(MatrixTest, UnmodelableSceneGivesNotApplicableCells) {
  const fs::path caustic = write("caustic.json", R"({"format": 1,
    "camera": {"position": [0,1,-3], "look_at": [0,0,0], "fov_y": 40, "resolution": [8, 8]},
    "materials": {"white": {"type": "diffuse", "albedo": [0.5,0.5,0.5]},
                  "glass": {"type": "dielectric", "ior": 1.5}},
    "shapes": [{"type": "quad", "material": "white",
                "vertices": [[-2,0,-2], [-2,0,2], [2,0,2], [2,0,-2]]},
               {"type": "sphere", "material": "glass", "center": [0,0.5,0], "radius": 0.4}],
    "lights": [{"type": "point", "position": [0,3,0], "intensity": [10,10,10]}]})");
  json j = tiny_config();
  j["scenes"] = {caustic.string()};
  j["algorithms"] = {{{"name", "path"}}};
  const MatrixSummary summary = run_matrix(parse_matrix_config(j, "c.json", root_), options("out"));
  EXPECT_EQ(summary.cells_not_applicable, 4u);
  const json r = results(root_ / "out");  // the loop must not range over a temporary
  for (const json& cell : r["cells"]) {
    EXPECT_EQ(cell["status"], "not_applicable");
    EXPECT_EQ(cell["missing_features"], json::array({"delta_light_caustics"}));
  }
  EXPECT_FALSE(fs::exists(root_ / "store" / "references"));  // no reference was needed
}

TEST_F(MatrixTest, BrokenSceneIsRefusedBeforeAnythingIsWritten) {
  const fs::path broken = write("broken.json", "{\"format\": 1, \"camera\": }");
  json j = tiny_config();
  j["scenes"].push_back(broken.string());
  try {
    run_matrix(parse_matrix_config(j, "f.json", root_), options("out"));
    ADD_FAILURE() << "a broken scene was not refused";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("broken.json: 1:"), std::string::npos) << message;
    EXPECT_NE(message.find("f.json: scenes[1]"), std::string::npos) << message;
  }
  EXPECT_FALSE(fs::exists(root_ / "out"));  // nothing written, not even the configuration
  // A scene file that is not there at all, likewise.
  j["scenes"][1] = (root_ / "missing.json").string();
  EXPECT_THROW(run_matrix(parse_matrix_config(j, "f.json", root_), options("out")), InputError);
  EXPECT_FALSE(fs::exists(root_ / "out"));
}

TEST_F(MatrixTest, ResumeRetriesFailedCells) {
  const MatrixConfig config = parse_matrix_config(tiny_config(), "tiny.json", root_);
  run_matrix(config, options("out"));
  // As if this cell had failed (a crash in its algorithm, a reference that could not be had).
  const fs::path failed = root_ / "out" / "cells" / "furnace__path__4spp__seed1" / "cell.json";
  json record = json::parse(std::ifstream(failed));
  record["status"] = "failed";
  record["reason"] = "simulated";
  std::ofstream(failed) << record.dump();
  EXPECT_EQ(uncommitted_cells(config, root_ / "out").size(), 1u);
  MatrixOptions resume = options("out");
  resume.resume = true;
  const MatrixSummary summary = run_matrix(config, resume);
  EXPECT_EQ(summary.cells_computed, 1u);
  EXPECT_EQ(summary.cells_failed, 0u);
  EXPECT_EQ(json::parse(std::ifstream(failed))["status"], "ok");
  EXPECT_TRUE(uncommitted_cells(config, root_ / "out").empty());
}

TEST_F(MatrixTest, ResumeComputesOnlyMissingCells) {
  const MatrixConfig config = parse_matrix_config(tiny_config(), "tiny.json", root_);
  run_matrix(config, options("out"));
  const fs::path cells = root_ / "out" / "cells";
  const fs::path kept = cells / "furnace__path__2spp__seed1" / "cell.json";
  const auto kept_time = fs::last_write_time(kept);
  fs::remove(cells / "furnace__path-direct__4spp__seed2" / "cell.json");
  // Without --resume an existing run is not overwritten.
  EXPECT_THROW(run_matrix(config, options("out")), InputError);
  MatrixOptions resume = options("out");
  resume.resume = true;
  const MatrixSummary summary = run_matrix(config, resume);
  EXPECT_EQ(summary.cells_computed, 1u);
  EXPECT_EQ(fs::last_write_time(kept), kept_time);
  EXPECT_TRUE(results(root_ / "out")["complete"].get<bool>());
  // A different configuration cannot resume this folder.
  json other = tiny_config();
  other["seeds"] = {7};
  EXPECT_THROW(run_matrix(parse_matrix_config(other, "o.json", root_), resume), InputError);
}

TEST_F(MatrixTest, MergedShardsEqualTheUnshardedRun) {
  const MatrixConfig config = parse_matrix_config(tiny_config(), "tiny.json", root_);
  run_matrix(config, options("whole"));
  for (size_t i = 0; i < 3; ++i) {
    MatrixOptions shard = options("shard" + std::to_string(i));
    shard.shard_index = i;
    shard.shard_count = 3;
    run_matrix(config, shard);
  }
  merge_matrix_outputs({root_ / "shard0", root_ / "shard1", root_ / "shard2"}, root_ / "merged");
  const json whole = results(root_ / "whole"), merged = results(root_ / "merged");
  EXPECT_EQ(merged["complete"], true);
  EXPECT_EQ(merged["shard"], whole["shard"]);
  ASSERT_EQ(merged["cells"].size(), whole["cells"].size());
  for (size_t i = 0; i < whole["cells"].size(); ++i) {
    const json& a = whole["cells"][i];
    const json& b = merged["cells"][i];
    EXPECT_EQ(a["id"], b["id"]);
    EXPECT_EQ(a["final_metrics"], b["final_metrics"]);  // deterministic for sample budgets
    EXPECT_EQ(a["passes"], b["passes"]);
  }
  EXPECT_EQ(whole["derived"]["furnace"]["equal_samples"],
            merged["derived"]["furnace"]["equal_samples"]);
  EXPECT_THROW(parse_shard("3/3"), InputError);
  EXPECT_EQ(parse_shard("1/4"), std::make_pair(size_t{1}, size_t{4}));
}

TEST_F(MatrixTest, ConfigurationErrorsNameTheJsonPath) {
  auto error_of = [&](const json& j) -> std::string {
    try {
      parse_matrix_config(j, "m.json", root_);
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  };
  json j = tiny_config();
  j["algorithms"][0]["name"] = "pth";
  EXPECT_NE(error_of(j).find("algorithms[0].name"), std::string::npos) << error_of(j);
  EXPECT_NE(error_of(j).find("did you mean 'path'"), std::string::npos);
  j = tiny_config();
  j["algorithms"][1]["settings"] = {{"max_bounce", 1}};
  EXPECT_NE(error_of(j).find("algorithms[1].settings.max_bounce"), std::string::npos)
      << error_of(j);
  j = tiny_config();
  j["algorithms"][1]["label"] = "path";
  EXPECT_NE(error_of(j).find("used twice"), std::string::npos);
  j = tiny_config();
  j["budgets"] = {{{"samples", 4}, {"seconds", 1}}};
  EXPECT_NE(error_of(j).find("budgets[0]"), std::string::npos) << error_of(j);
  j = tiny_config();
  j["seedz"] = {1};
  EXPECT_NE(error_of(j).find("did you mean 'seeds'"), std::string::npos) << error_of(j);
  // Duplicates would be counted as independent results or collide in the cell ids.
  j = tiny_config();
  j["seeds"] = {1, 2, 1};
  EXPECT_NE(error_of(j).find("seeds[2]: seed 1 is given twice"), std::string::npos) << error_of(j);
  j = tiny_config();
  j["scenes"].push_back(j["scenes"][0]);
  EXPECT_NE(error_of(j).find("scenes[1]: a second scene named 'furnace'"), std::string::npos)
      << error_of(j);
  j = tiny_config();
  j["budgets"] = {{{"samples", 4}}, {{"seconds", 1}}, {{"samples", 4}}};
  EXPECT_NE(error_of(j).find("budgets[2]: budget 4spp is given twice"), std::string::npos)
      << error_of(j);
}

TEST(MatrixDerived, SlopeAndStudentT) {
  EXPECT_DOUBLE_EQ(least_squares_slope({0, 1, 2, 3}, {1, -1, -3, -5}), -2.0);
  EXPECT_TRUE(std::isnan(least_squares_slope({1}, {1})));
  EXPECT_NEAR(student_t_critical(0.05, 10.0), 2.228, 1e-3);
  EXPECT_NEAR(student_t_critical(0.05, 1.0), 12.706, 1e-2);
}

TEST(MatrixDefault, EmbeddedDefaultIsValid) {
  const MatrixConfig config = default_matrix_config(GIBENCH_SCENES_DIR);
  EXPECT_GE(config.budgets.size(), 4u);
  EXPECT_GE(config.seeds.size(), 2u);
  EXPECT_GE(config.scenes.size(), 3u);
  for (const auto& scene : config.scenes) EXPECT_TRUE(fs::exists(scene)) << scene;
}

}  // namespace
}  // namespace gibench
