// Named indices of refraction for the Mitsuba importer's `dielectric` (`int_ior="bk7"`,
// `ext_ior="air"`): the names Mitsuba 3 scenes use, with the index of refraction (real
// part, near the sodium D line) of each substance; the values are those Mitsuba's
// documentation tabulates, so that an imported scene bends light as in Mitsuba.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gibench {

std::optional<double> named_refractive_index(std::string_view name);
// Every name, in table order, for messages.
std::vector<std::string> refractive_index_names();

}  // namespace gibench
