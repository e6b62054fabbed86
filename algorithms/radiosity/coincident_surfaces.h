// Coincident triangles in the radiosity mesh: the same floor given twice (with either
// winding, or split along the other diagonal), or any two coplanar triangles that share
// part of their area.
//
// To the solver they must be one surface. Rays land on whichever copy Embree reports, so
// with a patch set per copy the received power would be split over the copies while the
// camera sees one of them (the floor at a third of its radiosity with three copies). Every
// point is therefore given to the lowest-numbered triangle that contains it
// (canonical_surface), and a copy that owns none of its area is not meshed at all: the
// element and patch numbering, and with it every random stream of the solvers, is then that
// of the scene with the floor given once.
#pragma once

#include <cstdint>
#include <vector>

#include "common/math.h"

namespace gibench::radiosity {

struct Surface;

// For every surface, the other triangles (ascending) that are coplanar with it and share
// interior area with it; empty for spheres and for almost every triangle. Touching edges and
// corners (the two halves of a quad, a mesh's neighbours) do not count.
std::vector<std::vector<uint32_t>> find_coincident_triangles(const std::vector<Surface>& surfaces);

// The lowest-numbered triangle among `surface` and its coincident ones that contains
// `position` (`surface` when none of the lower ones does), skipping those `unmeshed` marks
// (null: none). For an unmeshed `surface` a meshed one is always returned: rounding can put
// a point just outside every copy, and then the first meshed copy takes it.
uint32_t canonical_surface(const std::vector<Surface>& surfaces,
                           const std::vector<uint32_t>& coincident, uint32_t surface,
                           const vec3& position, const std::vector<uint8_t>* unmeshed = nullptr);

// The fraction of `surface`'s area that is its own (canonical_surface gives it), estimated on
// a 16 × 16 stratified grid of points: 0 for a copy of a lower-numbered triangle, 1 for a
// triangle with no coincident ones.
double own_area_fraction(const std::vector<Surface>& surfaces,
                         const std::vector<uint32_t>& coincident, uint32_t surface);

}  // namespace gibench::radiosity
