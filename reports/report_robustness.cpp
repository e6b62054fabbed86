#include "reports/report_robustness.h"

#include <fmt/format.h>

#include "reports/html_escape.h"
#include "reports/table_cells.h"

namespace gibench {

using nlohmann::json;

namespace {

std::string text_of(const json& object, const char* key) {
  if (!object.contains(key)) return "—";
  const json& v = object[key];
  if (v.is_string()) return v.get<std::string>();
  if (v.is_null()) return "—";
  if (v.is_number()) return fmt::format("{:.4g}", v.get<double>());
  return v.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string cell(const std::string& text) {
  return "<td>" + escape_html(text) + "</td>";
}

}  // namespace

std::string robustness_section(const ReportData& data) {
  if (data.stress.is_null()) return "";
  const json& stress = data.stress;
  std::string out = "<section id=\"robustness\"><h2>Robustness (gibench stress)</h2><p>";
  const json& summary = stress["summary"];
  std::string counts;
  for (const char* status : {"pass", "fail", "known_limit", "not_applicable"}) {
    if (!counts.empty()) counts += ", ";
    counts += text_of(summary, status) + " " + status;
  }
  out += escape_html(counts) + " (stress.json";
  if (stress.contains("provenance") && stress["provenance"].is_object())
    out += ": code version " + escape_html(text_of(stress["provenance"], "code_version")) + ", " +
           escape_html(text_of(stress["provenance"], "cpu"));
  out += ").</p>";
  out +=
      "<table class=\"stress\"><tr><th>case</th><th>algorithm</th><th>status</th>"
      "<th>criterion</th><th>figure</th><th>threshold</th><th>detail</th></tr>";
  for (const json& c : stress["cases"]) {
    const std::string status = c["status"].get<std::string>();
    out += "<tr class=\"stress-" + escape_html(status) + "\">" + cell(text_of(c, "case")) +
           cell(text_of(c, "algorithm")) + "<td><strong>" + escape_html(status) + "</strong></td>" +
           cell(text_of(c, "criterion")) + "<td>" + escape_html(text_of(c, "figure_name")) + ": " +
           escape_html(text_of(c, "figure")) + "</td>" + cell(text_of(c, "threshold")) +
           cell(text_of(c, "detail")) + "</tr>";
  }
  return out + "</table>" +
         rule_line(
             "A case passes when its figure meets its threshold under its criterion "
             "(docs/stress.md); a <em>known limit</em> fails for the documented reason "
             "in its detail.") +
         "</section>";
}

}  // namespace gibench
