#include <cstdio>

#include "common/counted.h"
#include "common/input_error.h"
#include "harness/check_runner.h"
#include "harness/check_suite.h"
#include "harness/commands.h"
#include "harness/interrupt.h"

namespace gibench {

int check_command(const std::filesystem::path& suite_file, const CheckOptions& options) {
  CheckSuite suite = load_check_suite(suite_file);
  if (!options.cases.empty()) {
    // The baseline file holds every case: written from a subset it would lose the others.
    if (options.update_baselines)
      throw InputError("--case", "",
                       "cannot be combined with --update-baselines (the baseline file holds "
                       "every case of the suite)");
    select_check_cases(suite, options.cases);
  }
  const CheckReport report = run_check(suite, options);
  if (report.interrupted_case) {
    std::fprintf(stderr,
                 "gibench: interrupted: %s of %zu finished; discarded the unfinished case %s; "
                 "nothing written (check.json and baselines come only from a whole run)\n",
                 counted(report.cases.size(), "case").c_str(), suite.cases.size(),
                 report.interrupted_case->c_str());
    for (const CaseReport& c : report.cases)
      if (c.artefacts)
        std::fprintf(stderr, "gibench: kept: the failure maps of %s in %s\n", c.name.c_str(),
                     c.artefacts->string().c_str());
    return kInterruptedExitCode;
  }
  std::fputs(format_check_table(report).c_str(), stdout);
  for (const CaseReport& c : report.cases)
    if (c.artefacts)
      std::printf("%s failed: image, reference, variance, error and p-value maps in %s\n",
                  c.name.c_str(), c.artefacts->string().c_str());
  if (options.update_baselines) {
    if (report.baselines_written) {
      std::printf("baselines written to %s; what moved:\n", suite.baselines.string().c_str());
      for (const std::string& line : report.baseline_changes) std::printf("  %s\n", line.c_str());
      std::fflush(stdout);
      return 0;
    }
    std::printf("baselines NOT written: %s\n", report.baselines_refused.c_str());
    return 1;
  }
  std::printf("%s -> %s\n", report.passed() ? "check passed" : "check FAILED",
              (options.out / "check.json").string().c_str());
  return report.passed() ? 0 : 1;
}

}  // namespace gibench
