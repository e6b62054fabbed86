// `gibench stress`: every stress case against every algorithm that can model it; the results
// as DIR/stress.json and a table. Exit 0 when every case passes (or is a known limit), 1 when
// one fails; with --mutate (each case's broken input), 0 when every mutation is caught.
#include <fmt/format.h>

#include <cstdio>
#include <system_error>

#include "common/counted.h"
#include "common/image_io.h"
#include "common/input_error.h"
#include "common/output_folder.h"
#include "common/stopwatch.h"
#include "harness/commands.h"
#include "harness/interrupt.h"
#include "harness/render_job.h"
#include "harness/stress_runner.h"

namespace gibench {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json row_json(const StressRow& row) {
  const StressOutcome& o = row.outcome;
  json j = {{"case", row.case_name},
            {"family", row.family},
            {"criterion", row.criterion},
            {"algorithm", row.algorithm.empty() ? json(nullptr) : json(row.algorithm)},
            {"status", stress_status_name(o.status)},
            {"figure_name", o.figure_name},
            {"figure", std::isfinite(o.figure) ? json(o.figure) : json(nullptr)},
            {"threshold", o.threshold},
            {"detail", o.detail},
            {"seconds", row.seconds}};
  if (!o.parts.empty()) j["parts"] = o.parts;
  return j;
}

}  // namespace

int stress_command(const StressOptions& options) {
  // Bad names are refused before anything is created or run.
  check_stress_selection(options);
  require_writable_folder("--out", options.out);
  const Stopwatch stopwatch;
  std::optional<std::string> interrupted;
  const std::vector<StressRow> rows = run_stress_cases(options, &interrupted);
  const double total = stopwatch.seconds();
  if (interrupted) {
    size_t ran = 0;
    for (const StressRow& row : rows) ran += row.outcome.status != StressStatus::NotApplicable;
    std::fprintf(stderr,
                 "gibench: interrupted: %s finished; discarded the unfinished %s; nothing "
                 "written (stress.json comes only from a whole run)\n",
                 counted(ran, "case run").c_str(), interrupted->c_str());
    return kInterruptedExitCode;
  }

  json report;
  report["schema"] = "gibench-stress/1";
  report["provenance"] = provenance_context();
  report["mutate"] = options.mutate;
  report["seed"] = options.seed;
  report["total_seconds"] = total;
  json summary = {{"pass", 0}, {"fail", 0}, {"known_limit", 0}, {"not_applicable", 0}};
  report["cases"] = json::array();
  int failed = 0, missed = 0;
  std::printf("%-34s %-10s %-14s %12s  %s\n", "case", "algorithm", "status", "figure",
              options.mutate ? "mutation" : "threshold");
  for (const StressRow& row : rows) {
    const StressStatus status = row.outcome.status;
    summary[std::string(stress_status_name(status))] =
        summary[std::string(stress_status_name(status))].get<int>() + 1;
    report["cases"].push_back(row_json(row));
    if (status == StressStatus::Fail) ++failed;
    if (options.mutate && status == StressStatus::Pass) ++missed;
    std::string note = row.outcome.threshold;
    if (options.mutate)
      note = status == StressStatus::Pass            ? "MISSED (the broken input passed)"
             : status == StressStatus::NotApplicable ? ""
                                                     : "caught";
    if (status == StressStatus::NotApplicable) note = row.outcome.detail;
    std::printf("%-34s %-10s %-14s %12.4g  %s\n", row.case_name.c_str(),
                row.algorithm.empty() ? "-" : row.algorithm.c_str(),
                std::string(stress_status_name(status)).c_str(), row.outcome.figure, note.c_str());
  }
  report["summary"] = summary;
  write_text_file_atomically(options.out / "stress.json", report.dump(2) + "\n");
  std::printf("%d pass, %d fail, %d known limit, %d not applicable in %.1f s; wrote %s\n",
              summary["pass"].get<int>(), summary["fail"].get<int>(),
              summary["known_limit"].get<int>(), summary["not_applicable"].get<int>(), total,
              (options.out / "stress.json").string().c_str());
  if (options.mutate) return missed > 0 ? 1 : 0;
  return failed > 0 ? 1 : 0;
}

}  // namespace gibench
