// The report's tables as HTML fragments: number formats, the rankings (their rules, the
// tie within reference noise, shared ranks, interpolated errors, the variants listed but not
// ranked), the summary (real wins only, mean ranks per budget) and the warning for
// equal-time rankings across CPU models (docs/report.md).
#include <gtest/gtest.h>

#include <cmath>

#include "reports/report_tables.h"
#include "tests/report_test_data.h"

namespace gibench {
namespace {

using nlohmann::json;
using namespace report_test;

TEST(ReportTables, NumberFormats) {
  EXPECT_EQ(format_number(0.012345), "0.0123");
  EXPECT_EQ(format_number(std::nan("")), "—");
  EXPECT_EQ(format_seconds(2.5e-6), "2.5 µs");
  EXPECT_EQ(format_seconds(0.0315), "31.5 ms");
  EXPECT_EQ(format_seconds(12.0), "12 s");
  EXPECT_EQ(format_bytes(512), "512 B");
  EXPECT_EQ(format_bytes(3.5 * 1024 * 1024), "3.5 MiB");
}

// Rankings follow `derived`, and an error below 10× the reference's noise floor is marked
// as such; a variant that never ran shows its reason in the cost table.
TEST(ReportTables, RankingsMarkTheNoiseFloorAndCostsNameReasons) {
  ReportData data;
  data.budgets = {{"1s", true, {{"seconds", 1}}}};
  data.variants = {"fast", "slow", "never"};
  ReportScene scene;
  scene.reference.noise_floor_rel_mse = 0.01;
  scene.derived = {{"equal_time",
                    {{"1s", conclusions("seconds", 1, 0.01,
                                        {ranked("fast", nullptr, 0.05, 0.04, 0.06),
                                         ranked("slow", 1, 0.2, 0.19, 0.21)})}}}};
  scene.cells = {0};
  data.scenes.push_back(scene);
  ReportCell never;
  never.label = "never";
  never.status = "not_applicable";
  never.reason = "'never' cannot model area_light";
  data.cells = {never};
  const std::string rankings = ranking_tables(data, 0);
  EXPECT_NE(rankings.find("Equal time: 1s"), std::string::npos);
  const size_t fast = rankings.find("fast"), slow = rankings.find("slow");
  ASSERT_NE(fast, std::string::npos);
  EXPECT_LT(fast, slow);
  // 0.05 is above the floor but below 10× it; 0.2 is measured.
  EXPECT_EQ(count_of(rankings, "&lt; 10× floor"), 1u);
  const std::string costs = cost_table(data, 0);
  EXPECT_NE(costs.find("not applicable: &#39;never&#39; cannot model area_light"),
            std::string::npos);
  EXPECT_NE(unfinished_cells_table(data, 0).find("cannot model area_light"), std::string::npos);
}

// Each ranking table states its rule; the tie within reference noise has no rank and is
// named; "=" marks a rank shared where seed ranges overlap; interpolated errors say so; the
// variants that cannot fit the budget or whose pass is not a sample per pixel are listed
// below with their numbers, escaped.
TEST(ReportTables, RankingsShowTiesSharedRanksAndTheVariantsNotRanked) {
  ReportData data;
  data.budgets = {{"0.5s", true, {{"seconds", 0.5}}}, {"4spp", false, {{"samples", 4}}}};
  ReportScene scene;
  json interpolated = ranked("b", 1, 0.1, 0.08, 0.12);
  interpolated["at_budget"] = {{"passes", {{"mean", 3.5}}}, {"interpolated_seeds", 2}};
  json over = ranked("slow", nullptr, 0.001, 0.001, 0.001);
  over["not_ranked_because"] = "over_budget";
  over["over_budget_seeds"] = 2;
  over["minimum_cost_seconds"] = {{"min", 0.91}, {"max", 0.91}};
  json photon = ranked("sppm", nullptr, 0.01, 0.01, 0.01);
  photon["not_ranked_because"] = "pass_is_not_sample_per_pixel";
  photon["pass_unit"] = kInjection;
  scene.derived = {
      {"equal_time",
       {{"0.5s", conclusions("seconds", 0.5, 0.001,
                             {ranked("a", nullptr, 0.005, 0.004, 0.006), interpolated,
                              ranked("c", 1, 0.11, 0.09, 0.13, "overlapping"),
                              ranked("d", 3, 0.5, 0.45, 0.55, "separated")},
                             {over})}}},
      {"equal_samples",
       {{"4spp", conclusions("samples", 4, 0.001, {ranked("a", 1, 0.2, 0.19, 0.21)}, {photon})}}}};
  data.scenes.push_back(scene);
  const std::string html = ranking_tables(data, 0);
  EXPECT_EQ(count_of(html, "<p class=\"rule\">"), 2u);
  EXPECT_NE(html.find("Equal time: the error at exactly the budget (prepare + render"),
            std::string::npos);
  EXPECT_NE(html.find("ranked only among variants whose pass is one sample per pixel"),
            std::string::npos);
  EXPECT_EQ(count_of(html, "tie within reference noise: mean relMSE below 10× the floor"), 1u);
  EXPECT_EQ(count_of(html, "<td class=\"num\">=1</td>"), 2u);  // b and c share rank 1
  EXPECT_EQ(count_of(html, "<td class=\"num\">3</td>"), 1u);
  EXPECT_NE(html.find("not separated from b: per-seed relMSE ranges overlap"), std::string::npos);
  EXPECT_NE(html.find("error interpolated at 0.5 s in 2 of 2 seeds; 3.5 passes at the budget (mean "
                      "over seeds)"),
            std::string::npos);
  EXPECT_NE(html.find("cannot fit 0.5 s: minimum cost 0.91 s"), std::string::npos);
  EXPECT_NE(html.find("not ranked: one pass is &lt;script&gt;"), std::string::npos);
  EXPECT_EQ(html.find(kInjection), std::string::npos);
  EXPECT_EQ(count_of(html, "Listed, not ranked"), 2u);
  EXPECT_NE(html.find("0.03 / 0.01 (75% bias)"), std::string::npos);
  EXPECT_NE(html.find("0.5 s (0.49 s – 0.51 s)"), std::string::npos);
  // Results derived before rankings were objects ask to be derived again.
  data.scenes[0].derived["equal_time"]["0.5s"] = json::array({{{"label", "a"}}});
  EXPECT_NE(ranking_tables(data, 0).find("re-derive them with <code>gibench merge"),
            std::string::npos);
}

// A rank that is not a whole number within int's range (2.5, 1e30, 2^40) is shown as 0 and
// shares nothing: converting a double beyond int's range to int is undefined behaviour,
// which the sanitizer suite would report (found by fuzzing results.json, docs/stress.md).
TEST(ReportTables, RanksThatAreNotIntsAreShownAsZero) {
  ReportData data;
  data.budgets = {{"4spp", false, {{"samples", 4}}}};
  ReportScene scene;
  scene.derived = {
      {"equal_samples",
       {{"4spp", conclusions("samples", 4, 0.001,
                             {ranked("a", 2.5, 0.2, 0.19, 0.21), ranked("b", 1e30, 0.3, 0.29, 0.31),
                              ranked("c", int64_t{1} << 40, 0.4, 0.39, 0.41),
                              ranked("d", 2, 0.5, 0.49, 0.51)})}}}};
  data.scenes.push_back(scene);
  const std::string html = ranking_tables(data, 0);
  EXPECT_EQ(count_of(html, "<td class=\"num\">0</td>"), 3u);
  EXPECT_EQ(count_of(html, "<td class=\"num\">2</td>"), 1u);
}

// The summary names the winner only for a real win, and the tie otherwise; mean ranks are
// per budget, with no column across budgets of different kinds.
TEST(ReportTables, SummaryWinsAreRealAndMeanRanksStayPerBudget) {
  ReportData data;
  data.summary = {{"ok", 12}, {"failed", 0}, {"not_applicable", 0}};
  data.budgets = {{"0.5s", true, {{"seconds", 0.5}}}, {"4spp", false, {{"samples", 4}}}};
  data.variants = {"a", "b"};
  for (const char* name : {"one", "two", "three"}) {
    ReportScene scene;
    scene.display_name = name;
    data.scenes.push_back(scene);
  }
  data.scenes[0].derived = {
      {"equal_time",
       {{"0.5s", conclusions("seconds", 0.5, 0.0,
                             {ranked("a", 1, 0.1, 0.09, 0.11), ranked("b", 2, 0.3, 0.29, 0.31)},
                             json::array(), {{"kind", "win"}, {"labels", {"a"}}})}}},
      {"equal_samples",
       {{"4spp",
         conclusions(
             "samples", 4, 0.01,
             {ranked("a", nullptr, 0.05, 0.04, 0.06), ranked("b", nullptr, 0.06, 0.05, 0.07)},
             json::array(), {{"kind", "tie_within_reference_noise"}, {"labels", {"a", "b"}}})}}}};
  data.scenes[1].derived = {
      {"equal_time",
       {{"0.5s",
         conclusions(
             "seconds", 0.5, 0.0,
             {ranked("b", 1, 0.1, 0.05, 0.2), ranked("a", 1, 0.12, 0.06, 0.2, "overlapping")},
             json::array(), {{"kind", "not_separated"}, {"labels", {"b", "a"}}})}}}};
  const std::string html = summary_tables(data);
  EXPECT_EQ(html.find("all budgets"), std::string::npos);
  EXPECT_NE(html.find("<td>a (0.1)</td>"), std::string::npos);
  EXPECT_NE(html.find("tie within reference noise (a, b)"), std::string::npos);
  EXPECT_NE(html.find("not separated: b = a"), std::string::npos);
  EXPECT_NE(html.find("1.00 (2 scenes)"), std::string::npos);           // a at 0.5s
  EXPECT_NE(html.find("1.50 (2 scenes)"), std::string::npos);           // b at 0.5s
  EXPECT_EQ(count_of(html, "—; tie within reference noise in 1"), 2u);  // a and b at 4spp
  EXPECT_EQ(count_of(html, "<p class=\"rule\">"), 2u);
  EXPECT_NE(html.find("never averaged across budgets"), std::string::npos);
}

// An equal-time ranking whose cells ran on different CPU models says that its times are not
// comparable, naming the models; one from a single model does not.
TEST(ReportTables, EqualTimeRankingFlagsMixedCpuModels) {
  ReportData data;
  data.budgets = {{"1s", true, {{"seconds", 1}}}, {"4spp", false, {{"samples", 4}}}};
  data.variants = {"a"};
  ReportScene scene;
  scene.derived = {
      {"equal_time", {{"1s", conclusions("seconds", 1, 0.0, {ranked("a", 1, 0.1, 0.1, 0.1)})}}},
      {"equal_samples",
       {{"4spp", conclusions("samples", 4, 0.0, {ranked("a", 1, 0.1, 0.1, 0.1)})}}},
      {"equal_time_machines",
       {{"1s", {{"cpus", {"Xeon <A>", "EPYC B"}}, {"mixed_cpus", true}, {"mixed_hosts", true}}}}}};
  data.scenes.push_back(scene);
  const std::string mixed = ranking_tables(data, 0);
  EXPECT_EQ(count_of(mixed, "Not comparable"), 1u);  // the time budget only
  EXPECT_NE(mixed.find("Xeon &lt;A&gt;; EPYC B"), std::string::npos);
  data.scenes[0].derived["equal_time_machines"]["1s"]["mixed_cpus"] = false;
  EXPECT_EQ(ranking_tables(data, 0).find("Not comparable"), std::string::npos);
}

}  // namespace
}  // namespace gibench
