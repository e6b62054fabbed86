// The pieces of a distributed run that need no cluster: shell quoting, Slurm array ranges,
// the sbatch scripts' text, and the mixed-CPU flags of derived equal-time comparisons.
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "common/input_error.h"
#include "harness/matrix_config.h"
#include "harness/matrix_derived.h"
#include "harness/slurm_manifest.h"
#include "harness/slurm_script.h"

namespace gibench {
namespace {

using nlohmann::json;

// What sh makes of `word` as one argument.
std::string through_shell(const std::string& word) {
  const std::string command = "printf '%s' " + shell_quote(word);
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  char buffer[256];
  size_t n = 0;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) out.append(buffer, n);
  pclose(pipe);
  return out;
}

TEST(ShellQuote, SurvivesTheShellUnchanged) {
  for (const std::string word :
       {"plain", "with space", "it's", "$(touch /tmp/gibench-injected)", "`id`", "a\"b\\c",
        "semi;colon && or || pipe |", "*?[glob]", "tab\there", "new\nline", "100%", ""})
    EXPECT_EQ(through_shell(word), word) << word;
}

TEST(ArrayRanges, JoinsRunsOfIndices) {
  EXPECT_EQ(array_ranges({}), "");
  EXPECT_EQ(array_ranges({4}), "4");
  EXPECT_EQ(array_ranges({0, 1, 2, 3}), "0-3");
  EXPECT_EQ(array_ranges({0, 1, 2, 3, 5, 8, 9}), "0-3,5,8-9");
}

SbatchOptions options() {
  SbatchOptions o;
  o.job_name = "gibench-test";
  o.logs = "/shared/run 100%/slurm/logs";
  return o;
}

TEST(SbatchScripts, ArrayJobRunsItsManifestLine) {
  SbatchOptions o = options();
  o.max_parallel = 3;
  o.partition = "batch";
  o.constraint = "skylake&avx512";
  o.time_limit = "02:00:00";
  o.cpus_per_task = 4;
  const std::string script =
      array_job_script("cells", "test", "/shared/run 100%/slurm/manifest.txt", {0, 1, 2, 7}, o);
  EXPECT_EQ(script.rfind("#!/bin/bash\n", 0), 0u);
  for (const std::string line :
       {"#SBATCH --array=0-2,7%3\n", "#SBATCH --partition=batch\n",
        "#SBATCH --constraint=\"skylake&avx512\"\n", "#SBATCH --time=02:00:00\n",
        "#SBATCH --cpus-per-task=4\n", "#SBATCH --job-name=gibench-test-cells\n",
        "#SBATCH --output=\"/shared/run 100%%/slurm/logs/cells-%A_%a.out\"\n",
        "#SBATCH --requeue\n", "set -euo pipefail\n",
        "manifest='/shared/run 100%/slurm/manifest.txt'\n",
        "line=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" \"$manifest\")\n"})
    EXPECT_NE(script.find(line), std::string::npos) << line << "\nin\n" << script;
  // Every #SBATCH line comes before the first command: sbatch stops reading them there.
  EXPECT_LT(script.rfind("#SBATCH"), script.find("set -euo pipefail"));
}

TEST(SbatchScripts, MergeJobJoinsTheCellsInPlace) {
  SbatchOptions o = options();
  o.constraint = "skylake";  // the merge measures nothing: any node will do
  const std::string script = merge_job_script("/opt/gibench/gibench", "/shared/it's", o);
  EXPECT_NE(script.find("'/opt/gibench/gibench' merge '/shared/it'\\''s' --out '/shared/it'\\''s'"),
            std::string::npos)
      << script;
  EXPECT_EQ(script.find("--constraint"), std::string::npos);
  EXPECT_EQ(script.find("--array"), std::string::npos);
}

TEST(SbatchScripts, RefusesValuesAnSbatchLineCannotCarry) {
  for (const std::string bad : {"a\"b", "a\\b", "a\nb"}) {
    SbatchOptions o = options();
    o.partition = bad;
    EXPECT_THROW(check_sbatch_options(o), InputError) << bad;
  }
  SbatchOptions o = options();
  o.logs = "/shared/back\\slash";
  EXPECT_THROW(check_sbatch_options(o), InputError);
  EXPECT_NO_THROW(check_sbatch_options(options()));
}

TEST(SbatchScripts, DependenciesChainTheJobs) {
  const JobStep references{"references", "/r.sbatch", std::nullopt, false};
  const JobStep cells{"cells", "/c.sbatch", 0, true};
  const JobStep merge{"merge", "/m.sbatch", 1, false};
  EXPECT_EQ(sbatch_arguments(references, ""),
            (std::vector<std::string>{"--parsable", "/r.sbatch"}));
  EXPECT_EQ(sbatch_arguments(cells, "41"),
            (std::vector<std::string>{"--parsable", "--dependency=afterok:41",
                                      "--kill-on-invalid-dep=yes", "/c.sbatch"}));
  EXPECT_EQ(sbatch_arguments(merge, "42"),
            (std::vector<std::string>{"--parsable", "--dependency=afterany:42", "/m.sbatch"}));
  const std::string script = submit_script({references, cells, merge});
  EXPECT_NE(script.find("cells=$(submit --parsable --dependency=afterok:\"$references\" "
                        "--kill-on-invalid-dep=yes '/c.sbatch')"),
            std::string::npos)
      << script;
}

// Two equal-time cells of one scene and budget, on the given CPU models.
json two_cells(const std::string& cpu_a, const std::string& cpu_b) {
  json cells = json::array();
  int seed = 1;
  for (const std::string& cpu : {cpu_a, cpu_b})
    cells.push_back({{"scene_index", 0},
                     {"budget_index", 0},
                     {"label", "path"},
                     {"status", "ok"},
                     {"seed", seed++},
                     {"render_seconds", 0.5},
                     {"checkpoints", json::array()},
                     {"final_metrics", {{"rel_mse", 0.1}}},
                     {"host", "node-" + cpu},
                     {"cpu", cpu}});
  return cells;
}

TEST(DerivedMachines, FlagsEqualTimeComparisonsAcrossCpuModels) {
  const json config_json = {{"format", 1},
                            {"scenes", {"furnace.json"}},
                            {"algorithms", "all"},
                            {"budgets", {{{"seconds", 0.5}}}},
                            {"seeds", {1, 2}}};
  const MatrixConfig config = parse_matrix_config(config_json, "test", GIBENCH_SCENES_DIR);
  for (const auto& [cpu_b, mixed] : {std::pair{"Xeon Gold 6148", false}, {"EPYC 7742", true}}) {
    const json cells_json = two_cells("Xeon Gold 6148", cpu_b);
    const std::vector<json> cells(cells_json.begin(), cells_json.end());
    const json derived = derive_matrix_conclusions(config, cells)["furnace"];
    EXPECT_EQ(derived["equal_time_machines"]["0.5s"]["mixed_cpus"], mixed) << derived.dump();
    EXPECT_EQ(derived["equal_time_machines"]["0.5s"]["mixed_hosts"], mixed);
    EXPECT_EQ(derived["machines"]["mixed_cpus"], mixed);
    EXPECT_EQ(derived["equal_time_machines"]["0.5s"]["cpus"].size(), mixed ? 2u : 1u);
  }
}

}  // namespace
}  // namespace gibench
