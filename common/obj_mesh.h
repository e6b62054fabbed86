// Wavefront OBJ meshes for the scene loader, read with tinyobjloader.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "common/scene.h"

namespace gibench {

struct ObjMesh {
  TriangleMesh mesh;
  std::vector<std::string> warnings;  // tinyobjloader's notes that did not stop loading
};

// Parses OBJ text into one triangle mesh: all objects and groups merged, polygons
// triangulated, materials (mtllib is not read) and texture coordinates ignored. Vertex
// normals are kept, normalised, only when every face corner has one; vertices are then split
// per (position, normal) pair, since TriangleMesh has one normal per position. Positions are
// compacted to those the faces use. Zero-area triangles are kept: the scene loader filters
// every mesh the same way.
//
// Errors are InputError(file, where, ...): a number in a v, vn or vt line that is not a
// finite number written out in full (where = "line N"; tinyobjloader would read it as 0),
// tinyobjloader's own parse errors, face indices out of range, zero-length normals, or no
// faces at all.
ObjMesh parse_obj_mesh(std::string_view text, const std::string& file);

}  // namespace gibench
