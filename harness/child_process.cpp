#include "harness/child_process.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <thread>

#include "common/stopwatch.h"

namespace gibench {

namespace {

// poll's timeout for `seconds` left (forever when nothing). Without a pidfd (Linux before
// 5.3) nothing wakes poll when the child exits, so it then looks every 10 ms, which is all
// the latency that adds.
int poll_timeout_ms(std::optional<double> seconds, bool have_pidfd) {
  int timeout = seconds ? static_cast<int>(std::ceil(std::max(0.0, *seconds) * 1000.0)) : -1;
  if (!have_pidfd) timeout = timeout < 0 ? 10 : std::min(timeout, 10);
  return timeout;
}

}  // namespace

std::string describe_signal(int signal) {
  const char* abbreviation = sigabbrev_np(signal);
  const char* description = sigdescr_np(signal);
  return fmt::format("SIG{} ({})", abbreviation ? abbreviation : std::to_string(signal).c_str(),
                     description ? description : "unknown signal");
}

ChildProcess::ChildProcess(const std::vector<std::string>& argv, const std::filesystem::path& log) {
  if (argv.empty()) throw std::logic_error("ChildProcess without a program");
  // Everything the child needs is made before fork: between fork and exec a multithreaded
  // process may only call async-signal-safe functions.
  std::vector<char*> args;
  for (const std::string& arg : argv) args.push_back(const_cast<char*>(arg.c_str()));
  args.push_back(nullptr);
  const int log_fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_APPEND | O_CLOEXEC, 0644);
  if (log_fd < 0)
    throw std::runtime_error(
        fmt::format("cannot write {}: {}", log.string(), std::strerror(errno)));
  const int null_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  int sockets[2] = {-1, -1};
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sockets) != 0) {
    const int error = errno;
    ::close(log_fd);
    if (null_fd >= 0) ::close(null_fd);
    throw std::runtime_error(
        fmt::format("cannot make a socket for a child process: {}", std::strerror(error)));
  }
  const pid_t parent = ::getpid();

  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the parent died before the line above
    if (null_fd >= 0) ::dup2(null_fd, STDIN_FILENO);
    ::dup2(log_fd, STDOUT_FILENO);
    ::dup2(log_fd, STDERR_FILENO);
    // dup2 clears close-on-exec on the copy, but does nothing when the two are the same.
    if (sockets[1] == kChildSocketFd)
      ::fcntl(kChildSocketFd, F_SETFD, 0);
    else
      ::dup2(sockets[1], kChildSocketFd);
    ::execv(args[0], args.data());
    static const char message[] = "gibench: cannot execute the cell's process\n";
    [[maybe_unused]] const ssize_t written = ::write(STDERR_FILENO, message, sizeof message - 1);
    ::_exit(127);
  }
  const int fork_error = errno;
  ::close(log_fd);
  if (null_fd >= 0) ::close(null_fd);
  ::close(sockets[1]);
  if (pid < 0) {
    ::close(sockets[0]);
    throw std::runtime_error(
        fmt::format("cannot start a child process: {}", std::strerror(fork_error)));
  }
  pid_ = pid;
  socket_ = sockets[0];
  // Also here, so that a kill of the group cannot come before the child's own setpgid.
  ::setpgid(pid, pid);
  pidfd_ = static_cast<int>(::syscall(SYS_pidfd_open, pid, 0));
}

ChildProcess::~ChildProcess() {
  if (!ended_) {
    ::kill(-pid_, SIGKILL);
    try {
      reap();
    } catch (const std::exception&) {
      // Nothing more can be done for it here; it was sent SIGKILL.
    }
  }
  if (socket_ >= 0) ::close(socket_);
  if (pidfd_ >= 0) ::close(pidfd_);
}

bool ChildProcess::send_line(const std::string& line) {
  const std::string text = line + "\n";
  size_t sent = 0;
  while (sent < text.size()) {
    const ssize_t n = ::send(socket_, text.data() + sent, text.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    sent += static_cast<size_t>(n);
  }
  return true;
}

bool ChildProcess::has_exited() const {
  siginfo_t info{};
  return ::waitid(P_PID, static_cast<id_t>(pid_), &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
         info.si_pid == pid_;
}

bool ChildProcess::running() {
  return !ended_ && !has_exited();
}

// Waits for the child to exit or `seconds` to pass, returning whether it exited; it is not
// reaped. A pidfd lets poll wait for exactly that.
bool ChildProcess::wait_for_exit(double seconds) const {
  const Stopwatch stopwatch;
  while (!has_exited()) {
    const double left = seconds - stopwatch.seconds();
    if (left <= 0.0) return false;
    if (pidfd_ >= 0) {
      pollfd fd = {pidfd_, POLLIN, 0};
      if (::poll(&fd, 1, poll_timeout_ms(left, true)) < 0 && errno != EINTR)
        throw std::runtime_error("poll on a child process failed");
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  return true;
}

void ChildProcess::reap() {
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error("waitpid on a child process failed");
  ended_ = true;
  exit_ = {};
  if (WIFSIGNALED(status)) {
    exit_.signaled = true;
    exit_.signal = WTERMSIG(status);
  } else {
    exit_.exit_code = WEXITSTATUS(status);
  }
}

std::optional<std::string> ChildProcess::take_line() {
  const size_t end = received_.find('\n');
  if (end == std::string::npos) return std::nullopt;
  std::string line = received_.substr(0, end);
  received_.erase(0, end + 1);
  return line;
}

// Whatever the child has sent so far, without waiting.
void ChildProcess::read_available() {
  char buffer[4096];
  while (!at_end_of_file_) {
    const ssize_t n = ::recv(socket_, buffer, sizeof buffer, MSG_DONTWAIT);
    if (n > 0) {
      received_.append(buffer, static_cast<size_t>(n));
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      return;
    } else {
      at_end_of_file_ = true;  // closed, or an error that means the same here
    }
  }
}

ChildProcess::Event ChildProcess::next(std::optional<double> seconds) {
  const Stopwatch stopwatch;
  while (true) {
    if (std::optional<std::string> line = take_line()) return {Event::Kind::Line, *line};
    if (ended_) return {Event::Kind::Ended, {}};
    if (has_exited()) {
      // Its last lines are in the socket before the exit can be seen: take them first.
      read_available();
      if (received_.find('\n') != std::string::npos) continue;
      reap();
      return {Event::Kind::Ended, {}};
    }
    std::optional<double> left;
    if (seconds) {
      left = *seconds - stopwatch.seconds();
      if (*left <= 0.0) return {Event::Kind::TimedOut, {}};
    }
    // After end-of-file only the exit is left to wait for (a closed socket is always ready).
    pollfd fds[2] = {{at_end_of_file_ ? -1 : socket_, POLLIN, 0}, {pidfd_, POLLIN, 0}};
    const int ready = ::poll(fds, 2, poll_timeout_ms(left, pidfd_ >= 0));
    if (ready < 0 && errno != EINTR) throw std::runtime_error("poll on a child process failed");
    if (ready > 0 && fds[0].revents != 0) read_available();
  }
}

int ChildProcess::kill_group(double grace_seconds) {
  if (ended_) return 0;
  int signal = SIGTERM;
  ::kill(-pid_, SIGTERM);
  if (!wait_for_exit(grace_seconds)) {
    signal = SIGKILL;
    ::kill(-pid_, SIGKILL);
  }
  reap();
  return signal;
}

void ChildProcess::finish(double grace_seconds) {
  if (ended_) return;
  ::shutdown(socket_, SHUT_WR);
  if (wait_for_exit(grace_seconds))
    reap();
  else
    kill_group(grace_seconds);
}

}  // namespace gibench
