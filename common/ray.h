// A ray R(t) = origin + t·direction, valid for t in [t_min, t_max].
#pragma once

#include "common/math.h"

namespace gibench {

struct Ray {
  vec3 origin{0.0f};
  vec3 direction{0.0f, 0.0f, 1.0f};
  float t_min = 0.0f;
  float t_max = kInfinity;
};

}  // namespace gibench
