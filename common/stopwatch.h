// Wall time on the steady clock, the one clock gibench measures with: it never jumps with
// the system time and, unlike clock(), counts elapsed time rather than CPU time summed over
// threads (docs/design.md, "Measuring honestly").
#pragma once

#include <chrono>

namespace gibench {

class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  // Seconds since construction or the last restart.
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  void restart() { start_ = std::chrono::steady_clock::now(); }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace gibench
