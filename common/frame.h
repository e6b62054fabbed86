// Orthonormal frame around a unit normal n (local z), for one lane (vec3) or four or eight
// (simd.h's Lanes3) from one body (lane_math.h). Duff et al., "Building an Orthonormal Basis,
// Revisited", JCGT 6(1), 2017, listing 3: branchless and continuous except at n.z = −0 / +0.
#pragma once

#include "common/lane_math.h"

namespace gibench {

template <class V>
struct BasicFrame {
  V s, t, n;

  explicit BasicFrame(const V& normal) : n(normal) {
    using namespace lane;
    using F = decltype(normal.x);
    const F one = splat<F>(1.0f);
    const F sign = copysign_one(normal.z);
    const F a = splat<F>(-1.0f) / (sign + normal.z);
    const F b = normal.x * normal.y * a;
    s = V{one + sign * normal.x * normal.x * a, sign * b, -sign * normal.x};
    t = V{b, sign + normal.y * normal.y * a, -normal.y};
  }

  V to_local(const V& v) const {
    using lane::dot;
    return V{dot(v, s), dot(v, t), dot(v, n)};
  }
  V to_world(const V& v) const { return s * v.x + t * v.y + n * v.z; }
};

using Frame = BasicFrame<vec3>;

}  // namespace gibench
