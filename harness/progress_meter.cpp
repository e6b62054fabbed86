#include "harness/progress_meter.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>

#include "common/counted.h"
#include "common/stopwatch.h"

namespace gibench {

namespace {

std::atomic<bool> g_enabled{true};

// Plain lines come at every tenth of the work.
constexpr int kPlainSteps = 10;
// A terminal bar is redrawn at most this often.
constexpr double kRedrawSeconds = 0.1;
constexpr int kBarWidth = 20;

double seconds_now() {
  static const Stopwatch clock;
  return clock.seconds();
}

std::string format_rate(double units, double seconds, const std::string& unit) {
  if (!(seconds > 0.0) || !(units > 0.0)) return "";
  const double rate = units / seconds;
  if (rate >= 1e6) return fmt::format("{:.3g} M {}/s", rate / 1e6, unit);
  if (rate >= 1e3) return fmt::format("{:.3g} k {}/s", rate / 1e3, unit);
  return fmt::format("{:.3g} {}/s", rate, unit);
}

}  // namespace

void set_progress_enabled(bool enabled) {
  g_enabled = enabled;
}

bool progress_enabled() {
  return g_enabled;
}

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0) return "?";
  const long s = static_cast<long>(seconds + 0.5);
  if (s >= 3600) return fmt::format("{}h{:02d}m", s / 3600, (s / 60) % 60);
  return s >= 60 ? fmt::format("{}m{:02d}s", s / 60, s % 60) : fmt::format("{}s", s);
}

ProgressMeter::ProgressMeter(std::string label, std::string unit, std::string units)
    : ProgressMeter(std::move(label), std::move(unit), std::move(units), stderr,
                    isatty(fileno(stderr)) != 0, progress_enabled()) {}

ProgressMeter::ProgressMeter(std::string label, std::string unit, std::string units,
                             std::FILE* stream, bool terminal, bool enabled)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      units_(std::move(units)),
      stream_(stream),
      terminal_(terminal),
      enabled_(enabled) {}

ProgressMeter::~ProgressMeter() {
  end_line();
}

void ProgressMeter::end_line() {
  if (!line_open_) return;
  std::fputc('\n', stream_);
  std::fflush(stream_);
  line_open_ = false;
}

void ProgressMeter::begin_phase(const std::string& what) {
  phase_ = what;
  if (!enabled_) return;
  if (terminal_) {
    std::fprintf(stream_, "\r\033[K%s: %s ...", label_.c_str(), what.c_str());
    line_open_ = true;
  } else {
    std::fprintf(stream_, "%s: %s ...\n", label_.c_str(), what.c_str());
  }
  std::fflush(stream_);
}

void ProgressMeter::end_phase(double seconds) {
  if (!enabled_) return;
  // On a terminal the bar that follows replaces the phase's line; a log keeps its duration.
  if (!terminal_) {
    std::fprintf(stream_, "%s: %s took %s\n", label_.c_str(), phase_.c_str(),
                 format_duration(seconds).c_str());
    std::fflush(stream_);
  }
}

void ProgressMeter::update(double fraction, uint64_t done, double rate_seconds,
                           double elapsed_seconds, const std::string& detail) {
  if (!enabled_ || finished_) return;
  fraction = std::clamp(fraction, 0.0, 1.0);
  const double eta = fraction > 0.0 ? elapsed_seconds * (1.0 - fraction) / fraction : std::nan("");
  const std::string rate = format_rate(static_cast<double>(done), rate_seconds, units_);
  const std::string tail =
      fmt::format("{}{}{}, ETA {}{}{}", counted(done, unit_, units_), rate.empty() ? "" : ", ",
                  rate, format_duration(eta), detail.empty() ? "" : "; ", detail);
  if (terminal_) {
    const double now = seconds_now();
    if (last_draw_ >= 0.0 && now - last_draw_ < kRedrawSeconds) return;
    last_draw_ = now;
    const int filled = static_cast<int>(fraction * kBarWidth);
    std::fprintf(stream_, "\r\033[K%s [%s%s] %3.0f%%  %s", label_.c_str(),
                 std::string(static_cast<size_t>(filled), '#').c_str(),
                 std::string(static_cast<size_t>(kBarWidth - filled), '.').c_str(),
                 100.0 * fraction, tail.c_str());
    line_open_ = true;
  } else {
    const int step = static_cast<int>(fraction * kPlainSteps);
    if (step <= last_step_ || step >= kPlainSteps) return;  // 100 % is finish()'s line
    last_step_ = step;
    std::fprintf(stream_, "%s: %d%% (%s)\n", label_.c_str(), step * 100 / kPlainSteps,
                 tail.c_str());
  }
  std::fflush(stream_);
}

void ProgressMeter::finish(uint64_t done, double rate_seconds, double elapsed_seconds) {
  if (!enabled_ || finished_) return;
  finished_ = true;
  const std::string rate = format_rate(static_cast<double>(done), rate_seconds, units_);
  std::fprintf(stream_, "%s%s: done, %s in %s%s%s\n", terminal_ ? "\r\033[K" : "", label_.c_str(),
               counted(done, unit_, units_).c_str(), format_duration(elapsed_seconds).c_str(),
               rate.empty() ? "" : ", ", rate.c_str());
  std::fflush(stream_);
  line_open_ = false;
}

}  // namespace gibench
