// Smooth vertex normals for a mesh file that has none, as Mitsuba 3 computes them for OBJ
// and PLY files unless `face_normals` is set: each vertex normal is the mean of the normals of
// the triangles around it weighted by the triangle's angle at that vertex (Thürmer and
// Wüthrich, "Computing vertex normals from polygonal facets", JGT 3(1), 1998).
#pragma once

#include "common/scene.h"

namespace gibench {

// Fills mesh.normals, one per position. Returns false, leaving them empty, when some vertex
// used by a triangle gets no direction (all its triangles degenerate, or opposite normals
// cancelling). Vertices no triangle uses get +z (they are never shaded).
bool add_angle_weighted_normals(TriangleMesh& mesh);

}  // namespace gibench
