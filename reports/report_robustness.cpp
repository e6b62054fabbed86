#include "reports/report_robustness.h"

#include <fmt/format.h>

#include <algorithm>
#include <vector>

#include "common/counted.h"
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

size_t count_status(const json& stress, const char* status) {
  size_t n = 0;
  for (const json& c : stress["cases"]) n += c["status"].get<std::string>() == status;
  return n;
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
  // Grouped by case, in the order the cases first appear: the criterion is stated once per
  // case rather than once per algorithm, so rows stay one or two lines tall.
  std::vector<std::string> order;
  for (const json& c : stress["cases"]) {
    const std::string name = text_of(c, "case");
    if (std::find(order.begin(), order.end(), name) == order.end()) order.push_back(name);
  }
  out +=
      "<table class=\"stress\"><colgroup><col class=\"algorithm\"><col class=\"status\">"
      "<col class=\"figure\"><col class=\"threshold\"><col class=\"detail\"></colgroup>"
      "<tr><th>algorithm</th><th>status</th><th>figure</th><th>threshold</th><th>detail</th></tr>";
  for (const std::string& name : order) {
    bool first = true;
    for (const json& c : stress["cases"]) {
      if (text_of(c, "case") != name) continue;
      if (first) {
        out += "<tr class=\"stress-case\"><th colspan=\"5\"><code>" + escape_html(name) +
               "</code> <span class=\"criterion\">" + escape_html(text_of(c, "criterion")) +
               "</span></th></tr>";
        first = false;
      }
      const std::string status = c["status"].get<std::string>();
      out += "<tr class=\"stress-" + escape_html(status) + "\">" + cell(text_of(c, "algorithm")) +
             "<td><strong>" + escape_html(status) + "</strong></td><td>" +
             escape_html(text_of(c, "figure_name")) + ": " + escape_html(text_of(c, "figure")) +
             "</td>" + cell(text_of(c, "threshold")) + cell(text_of(c, "detail")) + "</tr>";
    }
  }
  return out + "</table>" +
         rule_line(
             "A case passes when its figure meets its threshold under its criterion "
             "(docs/stress.md); a <em>known limit</em> fails for the documented reason "
             "in its detail.") +
         "</section>";
}

std::string robustness_banner(const ReportData& data, const std::string& stress_docs_href) {
  if (data.stress.is_null()) return "";
  const size_t rows = data.stress["cases"].size();
  const size_t failed = count_status(data.stress, "fail");
  const size_t known = count_status(data.stress, "known_limit");
  if (failed + known == 0) return "";
  const std::string docs = stress_docs_href.empty() ? std::string("<code>docs/stress.md</code>")
                                                    : "<a href=\"" + stress_docs_href +
                                                          "\"><code>docs/stress.md</code></a>";
  std::string out = "<div class=\"banner" + std::string(failed > 0 ? " new-failures" : "") +
                    "\" id=\"stress-banner\"><p><strong>Robustness:</strong> " +
                    fmt::format("{} of {} stress rows {}. ", failed + known, rows,
                                failed + known == 1 ? "fails" : "fail") +
                    counted(known, "is a known limit", "are known limits") +
                    ": documented findings that fail for the reason in their detail (status "
                    "<code>known_limit</code>, listed in " +
                    docs + "). " + counted(failed, "is not a known limit", "are not known limits") +
                    (failed > 0 ? ": new findings to look into" : "") + ".</p><p>";
  out +=
      "These rows are <code>gibench stress</code> runs of numerical extremes (stress.json), not "
      "cells of "
      "this matrix: the matrix results below stand on their own. Each case, its criterion and "
      "its known limits are described in " +
      docs + "; the rows are in <a href=\"#robustness\">Robustness</a>.</p></div>";
  return out;
}

}  // namespace gibench
