#include "harness/budget.h"

#include <fmt/format.h>

namespace gibench {

std::string Budget::label() const {
  return kind == Kind::Samples ? fmt::format("{}spp", samples) : fmt::format("{:g}s", seconds);
}

nlohmann::json Budget::to_json() const {
  return kind == Kind::Samples ? nlohmann::json{{"samples", samples}}
                               : nlohmann::json{{"seconds", seconds}};
}

}  // namespace gibench
