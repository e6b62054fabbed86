#include "harness/interrupt.h"

#include <csignal>

namespace gibench {

namespace {

volatile std::sig_atomic_t g_interrupted = 0;

extern "C" void on_interrupt(int signal) {
  if (g_interrupted) {
    // The second Ctrl-C: no more waiting for the loop to notice.
    std::signal(signal, SIG_DFL);
    std::raise(signal);
    return;
  }
  g_interrupted = 1;
}

}  // namespace

void install_interrupt_handler() {
  // A process started with SIGINT ignored (nohup, a background job of a script) keeps
  // ignoring it, as the shell meant.
  struct sigaction current {};
  if (sigaction(SIGINT, nullptr, &current) == 0 && current.sa_handler == SIG_IGN) return;
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  // No SA_RESTART: a blocking wait (a poll on the cell process) returns early to look.
  action.sa_flags = 0;
  sigaction(SIGINT, &action, nullptr);
}

bool interrupt_requested() {
  return g_interrupted != 0;
}

void set_interrupt_requested(bool requested) {
  g_interrupted = requested ? 1 : 0;
}

void throw_if_interrupted() {
  if (interrupt_requested()) throw Interrupted{};
}

}  // namespace gibench
