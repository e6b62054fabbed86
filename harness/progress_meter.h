// Progress of one long operation on standard error (never stdout, which carries the
// machine-readable output of some commands): a render, a reference, the cases of `gibench
// check` or `gibench stress`. On a terminal it is one bar line, rewritten in place (at most
// ten times a second) with the percentage, the rate and the time left; anywhere else (a log
// file, a batch job) it is one plain line at the first update and then one per tenth of the
// work, and a last line when it is done, so that a log holds about a dozen lines per
// operation. `--no-progress` turns every meter of the process off
// (set_progress_enabled). README.md, "Progress and Ctrl-C".
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

namespace gibench {

// Process-wide: whether meters print at all (default yes; --no-progress clears it).
void set_progress_enabled(bool enabled);
bool progress_enabled();

// "4s", "2m05s", "1h07m"; "?" when not finite.
std::string format_duration(double seconds);

class ProgressMeter {
 public:
  // Every line starts with `label`; `unit` and `units` name what is counted ("pass" and
  // "passes", "case" and "cases"). Writes to stderr, as a terminal when stderr is one, when
  // progress_enabled().
  ProgressMeter(std::string label, std::string unit, std::string units);
  // Writes to `stream`, `terminal` choosing the form, `enabled` whether at all.
  ProgressMeter(std::string label, std::string unit, std::string units, std::FILE* stream,
                bool terminal, bool enabled);
  ~ProgressMeter();  // ends a bar line left open on a terminal
  ProgressMeter(const ProgressMeter&) = delete;
  ProgressMeter& operator=(const ProgressMeter&) = delete;

  bool enabled() const { return enabled_; }

  // A phase that has no measure of its own (an algorithm's prepare: photon tracing, the
  // radiosity solve): a line when it starts and one with its duration when it ends.
  void begin_phase(const std::string& what);
  void end_phase(double seconds);

  // `fraction` (0 to 1) of the work done: `done` units in `rate_seconds` (the rate), and
  // `elapsed_seconds` in all (the ETA). `detail` (what runs now) ends the line.
  void update(double fraction, uint64_t done, double rate_seconds, double elapsed_seconds,
              const std::string& detail = "");

  // The last line: what was done and in how long.
  void finish(uint64_t done, double rate_seconds, double elapsed_seconds);

 private:
  void end_line();

  std::string label_, unit_, units_, phase_;
  std::FILE* stream_;
  bool terminal_, enabled_;
  bool line_open_ = false;  // a terminal bar line without its newline
  int last_step_ = -1;      // the last tenth printed (plain lines; the first update prints)
  double last_draw_ = -1.0;
  bool finished_ = false;
};

}  // namespace gibench
