// Warps from the unit square to the domains light transport integrates over, each with its
// density. Directions are in a local frame with z as the normal (see Frame in math.h).
// Every routine accepts u in [0, 1)² including the edges u = 0 and u = 1 - 2^-24, and
// never returns NaN. Checked by χ² tests in tests/test_sampling.cpp.
#pragma once

#include "common/math.h"

namespace gibench::sampling {

// Shirley & Chiu's concentric map, "A Low Distortion Map Between Disk and Square" (1997):
// uniform on the unit disk, area density 1/π.
vec2 uniform_disk_concentric(vec2 u);

// Malley's method: project the concentric disk sample up to the hemisphere, density
// cosθ/π in solid angle (pbrt-v4 §A.5.3). cosθ ≥ 1e-4, so the pdf of a returned direction is
// never 0 (u = 0 would otherwise land exactly on the horizon).
vec3 cosine_hemisphere(vec2 u);
float cosine_hemisphere_pdf(float cos_theta);

// Uniform over the unit sphere, density 1/(4π).
vec3 uniform_sphere(vec2 u);
float uniform_sphere_pdf();

// Uniform over the spherical cap {cosθ ≥ cos_theta_max} around +z, density
// 1/(2π(1 - cos_theta_max)). Used for sampling the solid angle of a sphere light. Accurate
// for caps down to cos_theta_max = 1 - 2^-24; at cos_theta_max = 1 the cap is a delta along
// +z and the pdf is +infinity.
vec3 uniform_cone(vec2 u, float cos_theta_max);
float uniform_cone_pdf(float cos_theta_max);

// Uniform over a triangle's area, as barycentric weights (b0, b1, b2) summing to 1.
// Uses the square-root parameterisation (Osada et al. 2002, "Shape distributions", eq. 1).
vec3 uniform_triangle_barycentrics(vec2 u);

}  // namespace gibench::sampling
