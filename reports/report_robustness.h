// The report's robustness section (docs/report.md, docs/stress.md): `gibench stress` results read
// from the matrix folder's stress.json, one row per case and algorithm with its criterion, measured
// figure and threshold. Every string goes through escape_html.
#pragma once

#include <string>

#include "reports/report_data.h"

namespace gibench {

// "" when the folder has no stress.json.
std::string robustness_section(const ReportData& data);

}  // namespace gibench
