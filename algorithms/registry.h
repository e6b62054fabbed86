// The one explicit table of algorithms (docs/adding-an-algorithm.md, "The registry table"):
// no static-initialiser self-registration, which linkers drop from static libraries. Add a new
// algorithm here and in algorithms/CMakeLists.txt.
#pragma once

#include <memory>
#include <string_view>
#include <vector>

#include "common/algorithm.h"

namespace gibench {

struct AlgorithmEntry {
  AlgorithmInfo (*info)();
  std::unique_ptr<Algorithm> (*create)();
};

const std::vector<AlgorithmEntry>& algorithm_table();

// The entry named `name`; an InputError listing the valid names (and the nearest) otherwise.
const AlgorithmEntry& find_algorithm(std::string_view name);

}  // namespace gibench
