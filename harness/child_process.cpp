#include "harness/child_process.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <thread>

#include "common/stopwatch.h"

namespace gibench {

namespace {

// Waits for `pid` to end or `seconds` to pass (forever when nothing), returning whether it
// ended; it is not reaped. A pidfd (Linux 5.3) lets poll wait for exactly that; where there is
// none, the process is polled every 10 ms, which is all the latency it adds to a cell.
bool wait_for_exit(pid_t pid, int pidfd, std::optional<double> seconds) {
  const Stopwatch stopwatch;
  while (true) {
    const double left = seconds ? *seconds - stopwatch.seconds() : 0.0;
    if (seconds && left <= 0.0) return false;
    if (pidfd >= 0) {
      pollfd fd = {pidfd, POLLIN, 0};
      const int timeout_ms = seconds ? static_cast<int>(std::ceil(left * 1000.0)) : -1;
      const int ready = ::poll(&fd, 1, timeout_ms);
      if (ready > 0) return true;
      if (ready < 0 && errno != EINTR) throw std::runtime_error("poll on a child process failed");
      continue;
    }
    siginfo_t info{};
    if (::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
        info.si_pid == pid)
      return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

int reap(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error("waitpid on a child process failed");
  return status;
}

}  // namespace

std::string describe_signal(int signal) {
  const char* abbreviation = sigabbrev_np(signal);
  const char* description = sigdescr_np(signal);
  return fmt::format("SIG{} ({})", abbreviation ? abbreviation : std::to_string(signal).c_str(),
                     description ? description : "unknown signal");
}

ChildOutcome run_child_process(const std::vector<std::string>& argv,
                               const std::filesystem::path& log,
                               std::optional<double> deadline_seconds, double grace_seconds) {
  if (argv.empty()) throw std::logic_error("run_child_process without a program");
  // Everything the child needs is made before fork: between fork and exec a multithreaded
  // process may only call async-signal-safe functions.
  std::vector<char*> args;
  for (const std::string& arg : argv) args.push_back(const_cast<char*>(arg.c_str()));
  args.push_back(nullptr);
  const int log_fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log_fd < 0)
    throw std::runtime_error(
        fmt::format("cannot write {}: {}", log.string(), std::strerror(errno)));
  const int null_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  const pid_t parent = ::getpid();

  const Stopwatch stopwatch;
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the parent died before the line above
    if (null_fd >= 0) ::dup2(null_fd, STDIN_FILENO);
    ::dup2(log_fd, STDOUT_FILENO);
    ::dup2(log_fd, STDERR_FILENO);
    ::execv(args[0], args.data());
    static const char message[] = "gibench: cannot execute the cell's process\n";
    [[maybe_unused]] const ssize_t written = ::write(STDERR_FILENO, message, sizeof message - 1);
    ::_exit(127);
  }
  const int fork_error = errno;
  ::close(log_fd);
  if (null_fd >= 0) ::close(null_fd);
  if (pid < 0)
    throw std::runtime_error(
        fmt::format("cannot start a child process: {}", std::strerror(fork_error)));
  // Also here, so that a kill of the group cannot come before the child's own setpgid.
  ::setpgid(pid, pid);
  const int pidfd = static_cast<int>(::syscall(SYS_pidfd_open, pid, 0));

  ChildOutcome outcome;
  if (!wait_for_exit(pid, pidfd, deadline_seconds)) {
    outcome.kind = ChildOutcome::Kind::TimedOut;
    outcome.signal = SIGTERM;
    ::kill(-pid, SIGTERM);
    if (!wait_for_exit(pid, pidfd, grace_seconds)) {
      outcome.signal = SIGKILL;
      ::kill(-pid, SIGKILL);
    }
  }
  const int status = reap(pid);
  outcome.seconds = stopwatch.seconds();
  if (pidfd >= 0) ::close(pidfd);
  if (outcome.kind == ChildOutcome::Kind::TimedOut) return outcome;
  if (WIFSIGNALED(status)) {
    outcome.kind = ChildOutcome::Kind::Signaled;
    outcome.signal = WTERMSIG(status);
  } else {
    outcome.exit_code = WEXITSTATUS(status);
  }
  return outcome;
}

}  // namespace gibench
