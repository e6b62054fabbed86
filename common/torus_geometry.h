// Analytic tori as Embree user geometry: the lecture's quartic ("Ray intersections with other
// primitives: higher order functions (e.g. tori) ... root-finding difficult, numerical
// methods"), solved numerically, not tessellated.
//
// Object space: the torus is centred at `center` with the y axis as its axis of symmetry,
// (|p|² + R² − r²)² − 4R²(p_x² + p_z²) = 0 with R the major and r the minor radius
// (0 < r < R: a ring torus). Other orientations come from instances.
//
// Roots: the ray origin is first moved to the point of the ray closest to the centre (in
// double), so the quartic's coefficients are of the torus's own size however far away the
// ray starts; the direction is normalised. The real roots in the chord through the bounding
// sphere are then isolated by the derivative recursion of Yuksel, "High-Performance
// Polynomial Root Finding for Graphics", Proc. ACM Comput. Graph. Interact. Tech. 5(3),
// 2022: the critical points of a degree-n polynomial (the roots of its derivative, found the
// same way) split the interval into monotone pieces, each of which holds at most one root,
// found by Newton's method safeguarded by bisection. Near-tangent rays, whose two roots are
// close, are found as long as the polynomial dips below zero between them: the minimum
// between them is a critical point, never stepped over as a fixed-step search would.
#pragma once

#include <embree3/rtcore.h>

#include <array>
#include <vector>

#include "common/scene.h"

namespace gibench {

// Creates (but does not commit or attach) a one-primitive user geometry for `torus`, which
// must outlive the geometry. The hit's (u, v) are the torus angles (φ around the axis, θ
// around the tube), from which the hit point is rebuilt to float precision.
RTCGeometry create_torus_geometry(RTCDevice device, const Torus* torus);

// The quartic along a ray: f(s) = Σ c[i] sᵢ for the point q + s·d (unit d) in coordinates
// centred on the torus, valid for s in [s_min, s_max] (the chord of the bounding sphere);
// the ray's parameter is t = (s_offset + s) / |direction|.
struct TorusQuartic {
  std::array<double, 5> c{};  // c[0] + c[1] s + ... + c[4] s⁴
  double s_min = 0.0, s_max = 0.0, s_offset = 0.0, direction_length = 1.0;
  bool crosses_bounds = false;
};
TorusQuartic torus_quartic(const Torus& torus, const vec3& origin, const vec3& direction);

// The real roots of the polynomial of degree ≤ 4 in [lo, hi], ascending (Yuksel 2022).
std::vector<double> polynomial_roots(const std::array<double, 5>& c, int degree, double lo,
                                     double hi);

// Every ray parameter t > 0 at which the ray meets the torus, ascending.
std::vector<double> intersect_torus(const Torus& torus, const vec3& origin, const vec3& direction);

// The torus point at angles (φ, θ) and its outward unit normal.
vec3 torus_point(const Torus& torus, float phi, float theta);
vec3 torus_normal(float phi, float theta);
// The angles (φ, θ) of the torus point nearest to p.
vec2 torus_angles(const Torus& torus, const glm::dvec3& p);

// Signed distance-like value: |p − nearest core-circle point| − r (exact distance to the
// surface, negative inside the solid torus).
double torus_surface_distance(const Torus& torus, const glm::dvec3& p);

// A tessellation with `rings` × `sides` vertices on the surface (quads split in two, front
// faces outward), to compare the analytic intersection with.
TriangleMesh tessellate_torus(const Torus& torus, int rings, int sides);

}  // namespace gibench
