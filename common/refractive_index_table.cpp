#include "common/refractive_index_table.h"

#include <utility>

namespace gibench {

namespace {

const std::pair<const char*, double> kRefractiveIndices[] = {
    {"vacuum", 1.0},   {"helium", 1.00004},        {"hydrogen", 1.00013},
    {"air", 1.000277}, {"water", 1.333},           {"water ice", 1.31},
    {"acetone", 1.36}, {"ethanol", 1.361},         {"fused quartz", 1.458},
    {"pyrex", 1.47},   {"acrylic glass", 1.49},    {"polypropylene", 1.49},
    {"bk7", 1.5046},   {"sodium chloride", 1.544}, {"amber", 1.55},
    {"pet", 1.575},    {"diamond", 2.419},
};

}  // namespace

std::optional<double> named_refractive_index(std::string_view name) {
  for (const auto& [n, ior] : kRefractiveIndices)
    if (name == n) return ior;
  return std::nullopt;
}

std::vector<std::string> refractive_index_names() {
  std::vector<std::string> names;
  for (const auto& entry : kRefractiveIndices) names.emplace_back(entry.first);
  return names;
}

}  // namespace gibench
