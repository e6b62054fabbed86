// Stanford PLY meshes (ascii, binary_little_endian and binary_big_endian, format 1.0) for the
// Mitsuba importer's `ply` shape: the `vertex` element's float or integer x, y, z and, when
// all three are present, nx, ny, nz (normalised; a zero-length or non-finite one is an error);
// the `face` element's `vertex_indices` (or `vertex_index`) lists, polygons split into a fan
// of triangles. Other properties and elements are read past and ignored (colours, texture
// coordinates, edges).
//
// Written here rather than taken from Assimp (libassimp-dev 5.2.5, the one Debian 12 library
// that reads PLY): its PLY reader hangs on a truncated header, reads past the end of a
// truncated binary body and invents indices for a truncated ascii one, and never checks face
// indices. This reader checks every count, index and number and says where the file is
// wrong: the line for ascii data, the byte offset for binary data.
#pragma once

#include <string>
#include <string_view>

#include "common/scene.h"

namespace gibench {

// Errors are InputError(file, "line N" or "byte N", ...).
TriangleMesh parse_ply_mesh(std::string_view bytes, const std::string& file);

}  // namespace gibench
