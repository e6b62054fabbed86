// Escaping for the two contexts in which the report places text that came from results
// files (scene names, labels, settings, reasons, machine strings): HTML text and attribute
// values, and JSON inside a <script> element. Nothing from a results file reaches the page
// any other way.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace gibench {

// & < > " ' as character references: safe in element content and in quoted attributes.
std::string escape_html(std::string_view text);

// The JSON text of `value` for a <script type="application/json"> element: '<', '>' and '&'
// become \u003c, \u003e, \u0026 (so no "</script>" or "<!--" can appear), and U+2028/U+2029
// become \u2028/\u2029. JSON.parse yields the same value.
std::string json_for_script(const nlohmann::json& value);

}  // namespace gibench

namespace gibench {

// A relative file path for an href: every byte but unreserved characters (RFC 3986) and '/'
// percent-encoded, so a file name with '#', '?', '%' or spaces still links to itself.
std::string escape_url_path(std::string_view path);

}  // namespace gibench
