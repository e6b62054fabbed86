// Writes a loaded gibench scene as a Mitsuba 3 XML scene that Mitsuba renders to the same
// image (docs/scene-format.md, "Exporting to Mitsuba 3"): the camera, every material, shape,
// emitter and light, with triangle meshes as binary PLY files beside the XML. Only what
// Mitsuba models exactly is written; anything else (an analytic torus, Schlick's Fresnel
// with F0 < 1, a two-sided emitter, ...) is an obstacle, and a scene with any obstacle is
// refused as a whole rather than written approximately.
//
// The file declares Mitsuba `<default>` parameters, so a driver can set them when loading:
//   spp        samples per pixel of the independent sampler (default 64)
//   max_depth  Mitsuba's path depth, gibench's max_bounces + 1; -1 unlimited (default 65,
//              the path tracer's default of 64 bounces)
//   rr_depth   the depth at which Mitsuba's Russian roulette starts (default 5)
// The film is an RGB hdrfilm with a box pixel filter (gibench's pixel estimate) at the
// camera's resolution.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "common/scene.h"

namespace gibench {

// What keeps `scene` from being written as Mitsuba 3 XML that renders the same image, one
// sentence each naming the shape, material or light (by its JSON path or name); empty when
// the scene can be exported.
std::vector<std::string> mitsuba_export_obstacles(const Scene& scene);

// Writes `xml_file` and the meshes it refers to (in `<stem>-meshes/` beside it), each file
// written to a temporary name and renamed, so that a failed export leaves nothing
// half-written. Throws InputError (naming scene.source_file) listing every obstacle, and
// std::runtime_error when a file cannot be written. Returns the files written.
std::vector<std::filesystem::path> export_mitsuba_xml(const Scene& scene,
                                                      const std::filesystem::path& xml_file);

}  // namespace gibench
