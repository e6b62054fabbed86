// Runs a command as a child process that cannot outlive its parent, with a deadline: the
// process behind the matrix watchdog (harness/cell_watchdog.h, docs/results-schema.md "The
// watchdog").
//
// The child gets a process group of its own, so that the watchdog's signals reach every
// process it may start and none of the parent's; stdin from /dev/null (a background process
// group that reads the terminal would stop); stdout and stderr into a log file; and
// PR_SET_PDEATHSIG, so that it is killed when the parent dies by any means, SIGKILL included,
// instead of rendering on, unsupervised, into a folder that a resumed run may be writing.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace gibench {

struct ChildOutcome {
  enum class Kind {
    Exited,    // on its own: exit_code
    Signaled,  // killed by a signal that the watchdog did not send: signal
    TimedOut,  // past the deadline, killed by the watchdog: signal is the last one it sent
  } kind = Kind::Exited;
  int exit_code = 0;
  int signal = 0;
  double seconds = 0.0;  // from the start to the end of the process (wall time)
};

// Runs `argv` (argv[0] is the program's path, not looked up in PATH) and waits for it. Past
// `deadline_seconds`, its process group gets SIGTERM and, `grace_seconds` later, SIGKILL.
// Throws std::runtime_error when the process cannot be started; a program that cannot be
// executed exits with code 127 and says why in the log.
ChildOutcome run_child_process(const std::vector<std::string>& argv,
                               const std::filesystem::path& log,
                               std::optional<double> deadline_seconds, double grace_seconds);

// "SIGSEGV (Segmentation fault)".
std::string describe_signal(int signal);

}  // namespace gibench
