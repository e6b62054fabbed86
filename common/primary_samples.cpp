#include "common/primary_samples.h"

#include <cmath>

#include "common/standard_normal.h"

namespace gibench {

PrimarySamples::PrimarySamples(int streams, const Sampler& initial, const Sampler& mutations,
                               float sigma, float large_step_probability)
    : coordinates_(static_cast<size_t>(streams)),
      initial_(initial),
      mutations_(mutations),
      sigma_(sigma),
      large_step_probability_(large_step_probability) {}

void PrimarySamples::start_iteration() {
  ++iteration_;
  changed_.clear();
  large_step_ = mutations_.next_1d() < large_step_probability_;
}

void PrimarySamples::accept() {
  if (large_step_) last_large_step_ = iteration_;
}

void PrimarySamples::reject() {
  for (const auto& [stream, index] : changed_) {
    Coordinate& c = coordinates_[stream][index];
    c.value = c.backup_value;
    c.modified = c.backup_modified;
  }
  changed_.clear();
  --iteration_;
}

float PrimarySamples::value(int stream, size_t index) {
  std::vector<Coordinate>& coords = coordinates_[static_cast<size_t>(stream)];
  if (index >= coords.size()) {
    // A coordinate never requested before: the initial state's draw when the chain is at
    // iteration 0, otherwise a fresh number (it had no value to mutate from).
    coords.resize(index + 1);
    Coordinate& c = coords[index];
    c.value = iteration_ == 0 ? initial_.next_1d() : mutations_.next_1d();
    c.modified = iteration_;
    // Should this iteration be rejected, the coordinate counts as never updated, so the
    // next request mutates it again rather than reusing the rejected proposal's number.
    c.backup_value = c.value;
    c.backup_modified = 0;
    changed_.emplace_back(static_cast<uint32_t>(stream), static_cast<uint32_t>(index));
    return c.value;
  }
  Coordinate& c = coords[index];
  if (c.modified == iteration_) return c.value;
  c.backup_value = c.value;
  c.backup_modified = c.modified;
  if (c.modified < last_large_step_) {
    // A large step was accepted since this coordinate was last used: it is uniform now.
    c.value = mutations_.next_1d();
    c.modified = last_large_step_;
  }
  if (large_step_) {
    c.value = mutations_.next_1d();
  } else {
    // σ√n for the n iterations missed (σ itself for n = 1: √1 is exactly 1). The count is
    // far below 2⁶³, so the signed conversion (one instruction) is exact.
    const float steps = static_cast<float>(static_cast<int64_t>(iteration_ - c.modified));
    const float spread = sigma_ * std::sqrt(steps);
    const float v = c.value + spread * standard_normal(mutations_);
    if (v >= 0.0f && v < 1.0f) {
      // Nearly always (σ is small): no wrap. Its own branch because the caller waits for
      // this number, and floor's conversions are a long chain of latency.
      c.value = v;
    } else {
      const float wrapped = v - std::floor(v);
      // Rounding can leave exactly 1 after the wrap; the largest number below 1 that
      // Sampler returns is 1 − 2⁻²⁴.
      c.value = wrapped < 1.0f ? wrapped : 1.0f - 0x1p-24f;
    }
  }
  c.modified = iteration_;
  changed_.emplace_back(static_cast<uint32_t>(stream), static_cast<uint32_t>(index));
  return c.value;
}

size_t PrimarySamples::bytes() const {
  size_t n = coordinates_.capacity() * sizeof(coordinates_[0]);
  for (const auto& stream : coordinates_) n += stream.capacity() * sizeof(Coordinate);
  n += changed_.capacity() * sizeof(changed_[0]);
  return n;
}

}  // namespace gibench
