// The families of stress cases; stress_registry.cpp lists them in this order.
#pragma once

#include <vector>

#include "harness/stress_case.h"

namespace gibench {

void add_scale_cases(std::vector<StressCase>& cases);      // stress_scale_cases.cpp
void add_geometry_cases(std::vector<StressCase>& cases);   // stress_geometry_cases.cpp
void add_transport_cases(std::vector<StressCase>& cases);  // stress_transport_cases.cpp

}  // namespace gibench
