#include "harness/stress_case.h"
#include "harness/stress_families.h"

namespace gibench {

std::string_view stress_status_name(StressStatus status) {
  switch (status) {
    case StressStatus::Pass:
      return "pass";
    case StressStatus::Fail:
      return "fail";
    case StressStatus::KnownLimit:
      return "known_limit";
    case StressStatus::NotApplicable:
      return "not_applicable";
  }
  return "fail";
}

const std::vector<StressCase>& stress_cases() {
  static const std::vector<StressCase> cases = [] {
    std::vector<StressCase> all;
    add_scale_cases(all);
    add_geometry_cases(all);
    add_transport_cases(all);
    return all;
  }();
  return cases;
}

}  // namespace gibench
