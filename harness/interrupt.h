// Ctrl-C (SIGINT) during a long command: the handler only sets a flag; the render loop
// (harness/render_session.h) looks at it between `advance` calls and throws Interrupted,
// which each command catches to say what it kept and what it discarded before it exits with
// kInterruptedExitCode. A second Ctrl-C ends the process at once, as if no handler were
// installed. README.md, "Progress and Ctrl-C".
#pragma once

namespace gibench {

inline constexpr int kInterruptedExitCode = 130;  // 128 + SIGINT, as shells report it

// Installs the SIGINT handler (async-signal-safe: it sets a sig_atomic_t and, the second
// time, restores the default action and raises the signal again), unless SIGINT is ignored.
void install_interrupt_handler();

// Whether SIGINT arrived since the handler was installed.
bool interrupt_requested();

// For tests: as if SIGINT had arrived (or, false, as if it had not).
void set_interrupt_requested(bool requested);

// Thrown by the render loop when interrupt_requested(). Deliberately not a std::exception,
// so that the handlers that turn a std::exception into a failed cell, case or run let it
// pass to the command.
struct Interrupted {};

// Throws Interrupted when interrupt_requested().
void throw_if_interrupted();

}  // namespace gibench
