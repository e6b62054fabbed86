// A child process that cannot outlive its parent and talks to it a line at a time: the
// long-lived cell process behind the matrix watchdog (harness/cell_watchdog.h,
// docs/results-schema.md "The watchdog").
//
// The child gets a process group of its own, so that the watchdog's signals reach every
// process it may start and none of the parent's; stdin from /dev/null (a background process
// group that reads the terminal would stop); stdout and stderr appended to a log file; one end
// of a socket pair as its file descriptor 3 (kChildSocketFd), over which the parent sends
// requests and the child answers; and PR_SET_PDEATHSIG, so that it is killed when the parent
// dies by any means, SIGKILL included, instead of rendering on, unsupervised, into a folder
// that a resumed run may be writing. A socket rather than a pipe, so that a write to a child
// that has died is an error (MSG_NOSIGNAL) and not a SIGPIPE that would end the parent.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace gibench {

// The child's end of the socket: the first descriptor after stdin, stdout and stderr.
inline constexpr int kChildSocketFd = 3;

// How a child process ended.
struct ChildExit {
  bool signaled = false;  // killed by `signal`; otherwise exited with `exit_code`
  int exit_code = 0;
  int signal = 0;
};

class ChildProcess {
 public:
  // Starts `argv` (argv[0] is the program's path, not looked up in PATH), its output into
  // `log` (truncated first). Throws std::runtime_error when the process cannot be started; a
  // program that cannot be executed exits with code 127 and says why in the log.
  ChildProcess(const std::vector<std::string>& argv, const std::filesystem::path& log);
  // A child still running is killed with its group (SIGKILL) and reaped.
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }

  // Sends `line` and a newline. False when the child cannot take it (it has closed its end
  // or ended): next() then reports the end.
  bool send_line(const std::string& line);

  struct Event {
    enum class Kind {
      Line,      // a line the child sent, without its newline
      Ended,     // the child ended (reaped; how: exit_status())
      TimedOut,  // nothing within the time given
    } kind = Kind::Line;
    std::string line;
  };
  // The child's next line, or its end, waiting at most `seconds` (forever when nothing).
  // Lines it sent before it ended come first.
  Event next(std::optional<double> seconds);

  // Whether the child is still there (not ended, not exited unreaped).
  bool running();

  // SIGTERM to the child's process group, SIGKILL `grace_seconds` later if the child is still
  // there; then reaps it. Returns the last signal sent (0 if it had already ended).
  int kill_group(double grace_seconds);

  // Tells the child that no more requests come (it reads end-of-file) and waits for it to
  // exit, killing its group after `grace_seconds`; then reaps it.
  void finish(double grace_seconds);

  // How it ended; meaningful once next() reported Ended, or after kill_group or finish.
  const ChildExit& exit_status() const { return exit_; }

 private:
  bool has_exited() const;
  bool wait_for_exit(double seconds) const;
  void reap();
  std::optional<std::string> take_line();
  void read_available();

  pid_t pid_ = -1;
  int socket_ = -1;
  int pidfd_ = -1;
  bool at_end_of_file_ = false;
  bool ended_ = false;
  std::string received_;
  ChildExit exit_;
};

// "SIGSEGV (Segmentation fault)".
std::string describe_signal(int signal);

}  // namespace gibench
