// Importer for the subset of Mitsuba 3 XML scenes that gibench's features can model
// (docs/scene-format.md, "Mitsuba 3 XML scenes", lists every element, how it maps and what
// is refused).
//
// The XML is mapped, element by element, onto gibench's own scene format (a JSON document in
// memory: meshes inline, already in world space) and that document goes through the JSON
// loader's Scene construction (common/scene_loader.h), so both formats share one set of
// checks, one render-frame placement and one zero-area filter. Everything outside the subset
// is an InputError naming the element, its file and line:column and what is supported; a
// check the JSON loader makes is reported at the XML element it came from. What the importer
// accepts but gibench does not model (integrator, sampler, filter, clipping planes) is listed
// in Scene::load_report.warnings.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string_view>

#include "common/scene.h"

namespace gibench {

Scene load_mitsuba_xml_scene(const std::filesystem::path& file);
// Same, from text in memory; `file` names it in messages and anchors relative paths.
Scene parse_mitsuba_xml_scene(std::string_view xml_text, const std::filesystem::path& file);

}  // namespace gibench
