// The report's tables, as HTML fragments: what a reader can check without running any
// script (rankings, time to target, costs, counters, the cells that did not run), and the
// summary across scenes. Every string from a results file goes through escape_html.
#pragma once

#include <string>

#include "reports/report_data.h"
#include "reports/table_cells.h"

namespace gibench {

// Every table is followed by a one-line statement of its rule (<p class="rule">).

// Per scene: one equal-time and one equal-sample ranking per budget (derived, the rules of
// harness/matrix_ranking.h), with the variants listed but not ranked below each
// (report_rankings.cpp).
std::string ranking_tables(const ReportData& data, size_t scene);
// Per scene: time to the target relMSE and the convergence slope (derived), in prepare +
// render seconds.
std::string time_to_target_table(const ReportData& data, size_t scene);
// Per scene: one row per variant and budget: status counts, passes, prepare and render
// time, rays, memory, NaN/Inf samples, final relMSE over seeds.
std::string cost_table(const ReportData& data, size_t scene);
// Per scene: the not-applicable and failed cells with their reasons ("" when none).
std::string unfinished_cells_table(const ReportData& data, size_t scene);
// Per scene: the reference's provenance and noise floor.
std::string reference_table(const ReportData& data, size_t scene);

// The whole matrix: status counts, the winner per scene and budget (a real win or the tie),
// each variant's mean rank per budget (report_summary.cpp).
std::string summary_tables(const ReportData& data);
// Machine context and code version.
std::string machine_table(const ReportData& data);
// The peer renderers among the variants (docs/peers.md): who they are and what their times
// hold and leave out; empty when the matrix has none.
std::string peer_table(const ReportData& data);

}  // namespace gibench
