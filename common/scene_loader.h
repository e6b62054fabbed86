// Strict loader for gibench's JSON scene format (docs/scene-format.md).
//
// Every problem is an InputError that names the file and either the line:column (JSON syntax)
// or the JSON path of the offending value (for example `materials.white.albedo`), says what
// was expected, and suggests the nearest valid key for a misspelled one. Values are
// range-checked. Zero-area triangles are skipped, counted in Scene::load_report and warned
// about, never turned into NaN normals.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string_view>

#include "common/scene.h"

namespace gibench {

inline constexpr int kMaxResolution = 16384;

// Reads and validates a scene file; relative mesh paths resolve against its folder. The
// extension chooses the format: `.xml` is a Mitsuba 3 XML scene (common/mitsuba_xml_loader.h),
// other formats gibench knows by name (`.pbrt`, `.obj`, `.ply`, `.gltf`, ...) are refused
// with a message naming what is supported, anything else is read as gibench's JSON format.
Scene load_scene(const std::filesystem::path& file);

// Same, from text already in memory; `file` names it in messages and anchors relative paths.
Scene parse_scene(std::string_view json_text, const std::filesystem::path& file);

// The Scene construction of both formats: validates a document in gibench's JSON format
// (already parsed; for example mapped from Mitsuba XML) and builds the Scene, `file` naming it
// in messages and anchoring relative mesh paths.
Scene build_scene(const nlohmann::json& root, const std::filesystem::path& file);

}  // namespace gibench
