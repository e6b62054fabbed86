// The report's robustness section (docs/report.md, docs/stress.md): `gibench stress` results read
// from the matrix folder's stress.json, grouped by case (its criterion once), one row per
// algorithm with its status, measured figure, threshold and detail; and the banner at the top of
// the page that says at once what its failures are. Every string goes through escape_html.
#pragma once

#include <string>

#include "reports/report_data.h"

namespace gibench {

// "" when the folder has no stress.json.
std::string robustness_section(const ReportData& data);

// The page's banner about the stress results: how many rows fail as known limits (documented,
// status known_limit) and how many fail without being one, and that both are findings of
// `gibench stress`, not a failure of the matrix run. `stress_docs_href` links docs/stress.md
// (empty: the path is named without a link). "" without stress.json or without failures.
std::string robustness_banner(const ReportData& data, const std::string& stress_docs_href);

}  // namespace gibench
