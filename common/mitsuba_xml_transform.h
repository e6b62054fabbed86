// A Mitsuba 3 `<transform>` element as one affine object-to-world matrix, in double.
//
// Its children apply in document order, each after the ones before it: for
// `<scale value="2"/><translate x="1"/>` a point p maps to 2p + (1, 0, 0), so the matrix is
// op_n · … · op_1 (the same convention as the JSON format's `transform` list,
// docs/scene-format.md). Supported ops: `translate` (x/y/z or value), `scale` (x/y/z, or a
// value of one or three factors, each non-zero), `rotate` (axis as x/y/z or value, `angle` in
// degrees, right-handed), `matrix` (16 numbers row by row with last row 0 0 0 1, or 9 for
// the linear part) and `lookat` (`origin`, `target`, `up`: the camera frame whose +z looks
// from origin to target, +y is up and +x = up × z, the left of the image).
#pragma once

#include <glm/mat4x4.hpp>

#include "common/mitsuba_xml_document.h"

namespace gibench {

glm::dmat4 read_mitsuba_transform(const XmlElement& transform);

}  // namespace gibench
