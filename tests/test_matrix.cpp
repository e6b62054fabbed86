// The benchmark matrix end to end on tiny configurations: results, not-applicable and failed
// cells, resuming, sharding and merging, configuration errors, derived statistics.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>

#include "common/input_error.h"
#include "harness/matrix_bias_variance.h"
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
  const json& ranking = r["derived"]["furnace"]["equal_samples"]["4spp"]["ranking"];
  ASSERT_EQ(ranking.size(), 2u);
  EXPECT_EQ(ranking[0]["label"], "path");
  EXPECT_EQ(ranking[1]["label"], "path-direct");
  EXPECT_TRUE(r["machine"].contains("cpu"));
  EXPECT_TRUE(r["machine"]["libraries"].contains("embree"));

  // With the output folder's images, the bias/variance split shows path-direct's error as
  // bias (its images agree with each other, not with the reference) and path's as variance.
  const std::vector<json> cells(r["cells"].begin(), r["cells"].end());
  const json split = derive_matrix_conclusions(config, cells, exr_image_loader(root_ / "out"));
  for (const json& entry : split["furnace"]["equal_samples"]["4spp"]["ranking"]) {
    const json& bv = entry["bias_variance"];
    ASSERT_TRUE(bv["bias_squared"].is_number()) << bv.dump();
    EXPECT_EQ(bv["seeds"], 2);
    EXPECT_NEAR(bv["bias_squared"].get<double>() + bv["variance"].get<double>(),
                bv["mean_mse"].get<double>(), 1e-12);
    if (entry["label"] == "path-direct")
      EXPECT_GT(bv["bias_squared"].get<double>(), 10.0 * bv["variance"].get<double>()) << bv;
    else
      EXPECT_LT(std::abs(bv["bias_squared"].get<double>()), bv["variance"].get<double>()) << bv;
  }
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
  // Without the third shard its cells are missing, and the merge says which.
  const MergeSummary partial =
      merge_matrix_outputs({root_ / "shard0", root_ / "shard1"}, root_ / "partial");
  EXPECT_EQ(partial.cells_expected, whole["cells"].size());
  EXPECT_FALSE(partial.missing.empty());
  EXPECT_LT(partial.missing.size(), partial.cells_expected);
  EXPECT_EQ(results(root_ / "partial")["complete"], false);
  EXPECT_TRUE(
      merge_matrix_outputs({root_ / "shard0", root_ / "shard1", root_ / "shard2"}, root_ / "merged")
          .missing.empty());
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

// Synthetic cell records for the derived conclusions (docs/results-schema.md): scene 0 of a
// configuration with a sample budget (index 0, "4spp") and a time budget (index 1, "0.5s").
class DerivedTest : public ::testing::Test {
 protected:
  static MatrixConfig config(const std::vector<std::string>& labels) {
    json variants = json::array();
    for (const std::string& label : labels)
      variants.push_back({{"name", "path"}, {"label", label}});
    const json j = {{"format", 1},
                    {"scenes", {"furnace.json"}},
                    {"algorithms", variants},
                    {"budgets", {{{"samples", 4}}, {{"seconds", 0.5}}}},
                    {"seeds", {1, 2}},
                    {"target_rel_mse", 0.01}};
    return parse_matrix_config(j, "test", GIBENCH_SCENES_DIR);
  }

  // An ok cell whose error at its budget is `rel_mse`, measured exactly (sample budget) or
  // within the 5% tolerance (time budget); one sample per pixel per pass.
  static json cell(const std::string& label, size_t budget, uint64_t seed, double rel_mse) {
    const json metrics = {{"rel_mse", rel_mse},
                          {"rel_mse_trimmed", 0.5 * rel_mse},
                          {"mape", 2.0 * rel_mse},
                          {"ssim", 0.9}};
    const bool samples = budget == 0;
    const double cost = samples ? 0.2 : 0.51;
    const std::string id =
        "furnace__" + label + "__" + std::to_string(budget) + "__seed" + std::to_string(seed);
    return {{"id", id},
            {"scene_index", 0},
            {"budget_index", budget},
            {"label", label},
            {"seed", seed},
            {"status", "ok"},
            {"prepare_seconds", 0.01},
            {"render_seconds", cost - 0.01},
            {"cost_seconds", cost},
            {"passes", 4},
            {"pass_unit", "sample per pixel"},
            {"pass_is_sample_per_pixel", true},
            {"checkpoints",
             {{{"passes", 4},
               {"render_seconds", cost - 0.01},
               {"total_seconds", cost},
               {"metrics", metrics}}}},
            {"final_metrics", metrics},
            {"budget_outcome",
             samples ? json{{"kind", "samples"}, {"status", "exact"}, {"cost_seconds", cost}}
                     : json{{"kind", "seconds"},
                            {"status", "within_tolerance"},
                            {"tolerance", 0.05},
                            {"budget_seconds", 0.5},
                            {"cost_seconds", cost},
                            {"ratio", cost / 0.5},
                            {"minimum_cost_seconds", 0.05}}},
            {"at_budget",
             {{"method", "final"}, {"seconds", cost}, {"passes", 4}, {"metrics", metrics}}},
            {"reference", {{"folder", "/references/furnace"}, {"noise_floor_rel_mse", 0.0}}},
            {"images", {{"exr", "cells/" + id + "/image.exr"}}}};
  }

  // Two seeds of `label` at `budget` with the given errors.
  void add(const std::string& label, size_t budget, double seed1, double seed2) {
    cells_.push_back(cell(label, budget, 1, seed1));
    cells_.push_back(cell(label, budget, 2, seed2));
  }
  void set_noise_floor(double floor) {
    for (json& c : cells_) c["reference"]["noise_floor_rel_mse"] = floor;
  }
  json derive(const std::vector<std::string>& labels, const MatrixImageLoader& load = {}) const {
    return derive_matrix_conclusions(config(labels), cells_, load)["furnace"];
  }
  static std::vector<std::string> labels_of(const json& entries) {
    std::vector<std::string> out;
    for (const json& e : entries) out.push_back(e["label"]);
    return out;
  }

  std::vector<json> cells_;
};

// An error below 10× the reference's noise floor is not a win: it joins the tie within
// reference noise (unranked, listed first); the same error against a floor of 0 (a closed
// form) wins, and one at 10× the floor is a measured win too.
TEST_F(DerivedTest, ErrorWithinTenTimesTheNoiseFloorTiesInsteadOfWinning) {
  add("a", 0, 0.005, 0.006);
  add("b", 0, 0.05, 0.06);
  add("c", 0, 0.2, 0.21);
  set_noise_floor(0.001);  // a is above the floor itself, but below 10× it
  json ranking = derive({"a", "b", "c"})["equal_samples"]["4spp"];
  EXPECT_DOUBLE_EQ(ranking["tie_below_rel_mse"].get<double>(), 0.01);
  EXPECT_EQ(labels_of(ranking["ranking"]), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(ranking["ranking"][0]["standing"], "tie_within_reference_noise");
  EXPECT_TRUE(ranking["ranking"][0]["rank"].is_null());
  EXPECT_EQ(ranking["ranking"][1]["rank"], 1);
  EXPECT_EQ(ranking["winner"], json({{"kind", "tie_within_reference_noise"}, {"labels", {"a"}}}));

  set_noise_floor(0.0);
  ranking = derive({"a", "b", "c"})["equal_samples"]["4spp"];
  EXPECT_EQ(ranking["ranking"][0]["rank"], 1);
  EXPECT_EQ(ranking["winner"], json({{"kind", "win"}, {"labels", {"a"}}}));
  set_noise_floor(0.0005);  // 10× = 0.005: a's mean 0.0055 is measured
  EXPECT_EQ(derive({"a", "b", "c"})["equal_samples"]["4spp"]["winner"]["kind"], "win");
}

// At a sample budget a variant whose pass is not one sample per pixel (SPPM's photon pass)
// is listed with its numbers but not ranked, though its error is the lowest; at a time
// budget it is ranked. Old records without the flag fall back on their pass unit.
TEST_F(DerivedTest, OnlySamplePerPixelPassesAreRankedAtEqualSamples) {
  add("path", 0, 0.1, 0.11);
  add("sppm", 0, 0.01, 0.011);
  add("path", 1, 0.1, 0.11);
  add("sppm", 1, 0.01, 0.011);
  for (json& c : cells_)
    if (c["label"] == "sppm") {
      c["pass_unit"] = "photon pass";
      c["pass_is_sample_per_pixel"] = false;
    }
  json derived = derive({"path", "sppm"});
  const json& samples = derived["equal_samples"]["4spp"];
  EXPECT_EQ(labels_of(samples["ranking"]), std::vector<std::string>{"path"});
  EXPECT_EQ(samples["winner"], json({{"kind", "only_variant_ranked"}, {"labels", {"path"}}}));
  ASSERT_EQ(samples["not_ranked"].size(), 1u);
  EXPECT_EQ(samples["not_ranked"][0]["label"], "sppm");
  EXPECT_EQ(samples["not_ranked"][0]["not_ranked_because"], "pass_is_not_sample_per_pixel");
  EXPECT_EQ(samples["not_ranked"][0]["pass_unit"], "photon pass");
  EXPECT_DOUBLE_EQ(samples["not_ranked"][0]["mean_rel_mse"].get<double>(), 0.0105);
  const json& time = derived["equal_time"]["0.5s"];
  EXPECT_EQ(labels_of(time["ranking"]), (std::vector<std::string>{"sppm", "path"}));
  EXPECT_TRUE(time["not_ranked"].empty());

  for (json& c : cells_) c.erase("pass_is_sample_per_pixel");
  EXPECT_EQ(labels_of(derive({"path", "sppm"})["equal_samples"]["4spp"]["not_ranked"]),
            std::vector<std::string>{"sppm"});
}

// Adjacent variants whose per-seed relMSE ranges overlap share a rank ("overlapping"); once
// the ranges are apart the second takes its own rank; with one seed nothing is separated.
TEST_F(DerivedTest, OverlappingSeedRangesShareARank) {
  add("a", 0, 0.10, 0.30);
  add("b", 0, 0.20, 0.40);
  add("c", 0, 0.50, 0.60);
  json ranking = derive({"a", "b", "c"})["equal_samples"]["4spp"];
  EXPECT_EQ(ranking["ranking"][1]["rank"], 1);
  EXPECT_EQ(ranking["ranking"][1]["separation_from_previous"], "overlapping");
  EXPECT_EQ(ranking["ranking"][2]["rank"], 3);
  EXPECT_EQ(ranking["ranking"][2]["separation_from_previous"], "separated");
  EXPECT_EQ(ranking["winner"], json({{"kind", "not_separated"}, {"labels", {"a", "b"}}}));

  cells_[2]["final_metrics"]["rel_mse"] = cells_[2]["at_budget"]["metrics"]["rel_mse"] = 0.31;
  ranking = derive({"a", "b", "c"})["equal_samples"]["4spp"];
  EXPECT_EQ(ranking["ranking"][1]["rank"], 2);
  EXPECT_EQ(ranking["ranking"][1]["separation_from_previous"], "separated");
  EXPECT_EQ(ranking["winner"], json({{"kind", "win"}, {"labels", {"a"}}}));

  std::vector<json> first_seeds;
  for (const json& c : cells_)
    if (c["seed"] == 1) first_seeds.push_back(c);
  cells_ = first_seeds;
  ranking = derive({"a", "b", "c"})["equal_samples"]["4spp"];
  EXPECT_EQ(ranking["ranking"][1]["separation_from_previous"], "one_seed");
  EXPECT_EQ(ranking["ranking"][2]["rank"], 1);
  EXPECT_EQ(ranking["ranking"][2]["bias_variance"]["problem"],
            "one seed: bias and variance cannot be told apart");
}

// A cell that cannot fit the time budget (at_budget null) is listed with its minimum cost
// and never ranked, even with the lowest final error, also when only one seed overshoots.
TEST_F(DerivedTest, CellsThatCannotFitTheTimeBudgetAreListedNotRanked) {
  add("fast", 1, 0.1, 0.11);
  add("slow", 1, 0.001, 0.001);
  for (json& c : cells_)
    if (c["label"] == "slow") {
      c["at_budget"] = nullptr;
      c["budget_outcome"]["status"] = "over_budget";
      c["budget_outcome"]["minimum_cost_seconds"] = c["seed"] == 1 ? 0.91 : 0.95;
      c["cost_seconds"] = 1.2;
    }
  json time = derive({"fast", "slow"})["equal_time"]["0.5s"];
  EXPECT_EQ(labels_of(time["ranking"]), std::vector<std::string>{"fast"});
  ASSERT_EQ(time["not_ranked"].size(), 1u);
  const json& slow = time["not_ranked"][0];
  EXPECT_EQ(slow["not_ranked_because"], "over_budget");
  EXPECT_EQ(slow["over_budget_seeds"], 2);
  EXPECT_EQ(slow["minimum_cost_seconds"], json({{"min", 0.91}, {"max", 0.95}}));
  EXPECT_EQ(slow["errors_at"], "final");
  EXPECT_DOUBLE_EQ(slow["cost_seconds"]["mean"].get<double>(), 1.2);

  cells_[3] = cell("slow", 1, 2, 0.001);  // seed 2 fits: seed 1 still keeps it out
  time = derive({"fast", "slow"})["equal_time"]["0.5s"];
  EXPECT_EQ(labels_of(time["ranking"]), std::vector<std::string>{"fast"});
  EXPECT_EQ(time["not_ranked"][0]["over_budget_seeds"], 1);
  EXPECT_EQ(time["not_ranked"][0]["seeds"], 2);
}

// Equal time compares at_budget.metrics, the error at exactly the budget: a run that
// overshot the budget and reached a lower final error is ranked by its interpolated error.
// Trimmed relMSE and MAPE sit beside relMSE; cost and passes are the run's own.
TEST_F(DerivedTest, EqualTimeComparesTheErrorAtTheBudgetNotTheFinalOne) {
  add("overshoot", 1, 0.02, 0.02);
  add("steady", 1, 0.1, 0.12);
  for (json& c : cells_)
    if (c["label"] == "overshoot") {
      c["budget_outcome"]["status"] = "interpolated";
      c["cost_seconds"] = c["seed"] == 1 ? 0.8 : 0.9;
      c["passes"] = 8;
      c["at_budget"] = {{"method", "interpolated"},
                        {"seconds", 0.5},
                        {"passes", 5.5},
                        {"metrics", {{"rel_mse", 0.3}, {"rel_mse_trimmed", 0.2}, {"mape", 0.4}}}};
    }
  const json time = derive({"overshoot", "steady"})["equal_time"]["0.5s"];
  EXPECT_EQ(labels_of(time["ranking"]), (std::vector<std::string>{"steady", "overshoot"}));
  const json& overshoot = time["ranking"][1];
  EXPECT_DOUBLE_EQ(overshoot["mean_rel_mse"].get<double>(), 0.3);
  EXPECT_DOUBLE_EQ(overshoot["mean_rel_mse_trimmed"].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(overshoot["mean_mape"].get<double>(), 0.4);
  EXPECT_EQ(overshoot["at_budget"]["interpolated_seeds"], 2);
  EXPECT_DOUBLE_EQ(overshoot["at_budget"]["passes"]["mean"].get<double>(), 5.5);
  EXPECT_DOUBLE_EQ(overshoot["at_budget"]["mean_seconds"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(overshoot["cost_seconds"]["mean"].get<double>(), 0.85);
  EXPECT_EQ(overshoot["cost_seconds"]["min"], 0.8);
  EXPECT_EQ(overshoot["cost_seconds"]["max"], 0.9);
  EXPECT_EQ(overshoot["passes"]["mean"], 8.0);
  const json& steady = time["ranking"][0];
  EXPECT_EQ(steady["at_budget"]["within_tolerance_seeds"], 2);
  EXPECT_DOUBLE_EQ(steady["mean_rel_mse_trimmed"].get<double>(), 0.055);
  EXPECT_DOUBLE_EQ(steady["mean_mape"].get<double>(), 0.22);
}

// Records written before budget outcomes existed (no cost_seconds, at_budget,
// budget_outcome, pass_is_sample_per_pixel) still rank: final errors, cost = prepare +
// render, and at a time budget the outcome is counted as not recorded.
TEST_F(DerivedTest, OlderRecordsWithoutBudgetOutcomesStillRank) {
  add("a", 0, 0.1, 0.11);
  add("a", 1, 0.2, 0.21);
  add("b", 1, 0.3, 0.31);
  for (json& c : cells_)
    for (const char* key :
         {"cost_seconds", "at_budget", "budget_outcome", "pass_is_sample_per_pixel"})
      c.erase(key);
  const json derived = derive({"a", "b"});
  EXPECT_EQ(labels_of(derived["equal_samples"]["4spp"]["ranking"]), std::vector<std::string>{"a"});
  EXPECT_EQ(derived["equal_samples"]["4spp"]["ranking"][0]["at_budget"]["exact_seeds"], 2);
  const json& time = derived["equal_time"]["0.5s"];
  EXPECT_EQ(labels_of(time["ranking"]), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(time["ranking"][0]["at_budget"]["not_recorded_seeds"], 2);
  EXPECT_DOUBLE_EQ(time["ranking"][0]["cost_seconds"]["mean"].get<double>(), 0.51);
}

// The bias/variance split over the seeds' final images: a smooth but biased variant (both
// seeds 20% too bright) has all of its MSE as bias² though it ranks first; a noisy unbiased
// one has it as variance. Unreadable images and a missing loader say why there is no split.
TEST_F(DerivedTest, BiasVarianceSplitShowsABiasedButSmoothImageAsBiased) {
  add("biased", 0, 0.04, 0.04);
  add("noisy", 0, 0.09, 0.09);
  RgbImage reference(4, 4), bright(4, 4), high(4, 4), low(4, 4);
  for (size_t i = 0; i < reference.pixels.size(); ++i) {
    reference.pixels[i] = dvec3(1.0);
    bright.pixels[i] = dvec3(1.2);
    high.pixels[i] = dvec3(i % 2 ? 1.3 : 0.7);
    low.pixels[i] = dvec3(i % 2 ? 0.7 : 1.3);
  }
  std::map<std::string, RgbImage> files = {{"/references/furnace/reference.exr", reference},
                                           {"cells/furnace__biased__0__seed1/image.exr", bright},
                                           {"cells/furnace__biased__0__seed2/image.exr", bright},
                                           {"cells/furnace__noisy__0__seed1/image.exr", high},
                                           {"cells/furnace__noisy__0__seed2/image.exr", low}};
  const MatrixImageLoader load = [&](const fs::path& file) {
    const auto it = files.find(file.string());
    if (it == files.end()) throw std::runtime_error("no such file");
    return it->second;
  };
  json ranking = derive({"biased", "noisy"}, load)["equal_samples"]["4spp"]["ranking"];
  ASSERT_EQ(labels_of(ranking), (std::vector<std::string>{"biased", "noisy"}));
  const json& biased = ranking[0]["bias_variance"];
  EXPECT_NEAR(biased["bias_squared"].get<double>(), 0.04, 1e-12);
  EXPECT_NEAR(biased["variance"].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(biased["mean_mse"].get<double>(), 0.04, 1e-12);
  const json& noisy = ranking[1]["bias_variance"];
  EXPECT_NEAR(noisy["variance"].get<double>(), 0.18, 1e-12);       // (0.3² + 0.3²) / (2 − 1)
  EXPECT_NEAR(noisy["bias_squared"].get<double>(), -0.09, 1e-12);  // 0 − variance / 2
  EXPECT_NEAR(noisy["mean_mse"].get<double>(), 0.09, 1e-12);

  files.erase("cells/furnace__noisy__0__seed2/image.exr");
  ranking = derive({"biased", "noisy"}, load)["equal_samples"]["4spp"]["ranking"];
  EXPECT_TRUE(ranking[1]["bias_variance"]["bias_squared"].is_null());
  EXPECT_EQ(ranking[1]["bias_variance"]["problem"],
            "cannot read cells/furnace__noisy__0__seed2/image.exr: no such file");
  EXPECT_TRUE(ranking[0]["bias_variance"]["bias_squared"].is_number());
  EXPECT_EQ(derive({"biased",
                    "noisy"})["equal_samples"]["4spp"]["ranking"][0]["bias_variance"]["problem"],
            "the derive step was given no images");
}

// Time to target and the convergence slope are in prepare + render seconds (checkpoint
// total_seconds), not render seconds alone.
TEST_F(DerivedTest, TimeToTargetAndSlopeCountPrepareAndRender) {
  json c = cell("a", 1, 1, 0.005);
  c["prepare_seconds"] = 1.0;
  c["cost_seconds"] = 1.4;
  c["checkpoints"] = json::array();
  const double render[] = {0.1, 0.2, 0.4}, error[] = {0.04, 0.02, 0.005};
  std::vector<double> log_total, log_error;
  for (int i = 0; i < 3; ++i) {
    c["checkpoints"].push_back({{"passes", 1 << i},
                                {"render_seconds", render[i]},
                                {"total_seconds", 1.0 + render[i]},
                                {"metrics", {{"rel_mse", error[i]}}}});
    log_total.push_back(std::log(1.0 + render[i]));
    log_error.push_back(std::log(error[i]));
  }
  cells_ = {c};
  const json derived = derive({"a"});
  // 0.01 lies halfway (in log error) between 0.02 at 1.2 s and 0.005 at 1.4 s.
  EXPECT_NEAR(derived["time_to_target"]["a"]["mean_seconds"].get<double>(), std::sqrt(1.2 * 1.4),
              1e-12);
  EXPECT_NEAR(derived["convergence_slope"]["a"]["mean"].get<double>(),
              least_squares_slope(log_total, log_error), 1e-12);
  // Against render seconds alone the slope would be −1.5.
  EXPECT_LT(derived["convergence_slope"]["a"]["mean"].get<double>(), -5.0);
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
  // Every scene has its pin at the matrix's resolution, so a run renders no reference.
  ASSERT_TRUE(config.reference_pinned_folder);
  for (const auto& scene : config.scenes) {
    EXPECT_TRUE(fs::exists(scene)) << scene;
    const fs::path pin =
        *config.reference_pinned_folder / (scene.stem().string() + "-128x128") / "reference.exr";
    EXPECT_TRUE(fs::exists(pin)) << pin;
  }
}

// The shipped matrix of the hard light-transport scenes: it parses, and every scene has its
// pin at the matrix's resolution, so a run renders no reference.
TEST(MatrixDefault, ShippedLightTransportMatrixHasItsPins) {
  const MatrixConfig config =
      load_matrix_config(fs::path(GIBENCH_SCENES_DIR) / "matrices" / "light-transport.json");
  ASSERT_TRUE(config.reference_pinned_folder);
  EXPECT_EQ(config.scenes.size(), 3u);
  for (const auto& scene : config.scenes) {
    ASSERT_TRUE(fs::exists(scene)) << scene;
    const fs::path pin =
        *config.reference_pinned_folder / (scene.stem().string() + "-128x128") / "reference.exr";
    EXPECT_TRUE(fs::exists(pin)) << pin;
  }
}

}  // namespace
}  // namespace gibench
