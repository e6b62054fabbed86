// The report's tables, as HTML fragments: what a reader can check without running any
// script (rankings, time to target, costs, counters, the cells that did not run), and the
// summary across scenes. Every string from a results file goes through escape_html.
#pragma once

#include <string>

#include "reports/report_data.h"

namespace gibench {

// Numbers as the tables print them: 3 significant digits; "—" for a missing value.
std::string format_number(double value);
std::string format_seconds(double seconds);
std::string format_bytes(double bytes);

// Per scene: equal-time and equal-sample rankings (derived), with errors below the
// reference's noise floor marked.
std::string ranking_tables(const ReportData& data, size_t scene);
// Per scene: time to the target relMSE and the convergence slope (derived).
std::string time_to_target_table(const ReportData& data, size_t scene);
// Per scene: one row per variant and budget: status counts, passes, prepare and render
// time, rays, memory, NaN/Inf samples, final relMSE over seeds.
std::string cost_table(const ReportData& data, size_t scene);
// Per scene: the not-applicable and failed cells with their reasons ("" when none).
std::string unfinished_cells_table(const ReportData& data, size_t scene);
// Per scene: the reference's provenance and noise floor.
std::string reference_table(const ReportData& data, size_t scene);

// The whole matrix: status counts, the best variant per scene and budget, mean ranks.
std::string summary_tables(const ReportData& data);
// Machine context and code version.
std::string machine_table(const ReportData& data);

}  // namespace gibench
