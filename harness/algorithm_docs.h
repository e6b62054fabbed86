// The settings tables of docs/algorithms.md, generated from what each algorithm declares
// (AlgorithmInfo::settings, the one source of names, defaults, ranges and meanings):
// `gibench algorithms --markdown` prints them, scripts/update-algorithm-docs.sh writes them
// into the page, and test_algorithm_docs fails when the page holds anything else.
#pragma once

#include <string>

#include "common/algorithm.h"

namespace gibench {

// One algorithm's table, between marker comments that name it.
std::string settings_table_markdown(const AlgorithmInfo& info);

// Every registered algorithm's table, in registry order.
std::string all_settings_tables_markdown();

}  // namespace gibench
