// Refusing scenes that Embree 3 cannot trace correctly: beyond about 1e11 from the origin of the
// render frame (common/render_frame.h: the world origin, or a far camera)
// its single-precision traversal reports false hits (docs/testing.md, "Far geometry"). gibench
// refuses geometry, cameras and lights farther than kMaxSceneCoordinate — a factor of ten inside
// that limit — with a message naming the offending element, instead of rendering wrong.
#pragma once

#include <string>

#include "common/scene.h"

namespace gibench {

inline constexpr float kMaxSceneCoordinate = 1e10f;

// Throws InputError(file, json path of the first offender, what is too far and the limit).
void check_scene_extent(const Scene& scene, const std::string& file);

}  // namespace gibench
