#include "common/primary_samples.h"

#include <cmath>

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

float PrimarySamples::normal() {
  // Box–Muller: √(−2 ln u₁) (cos 2π u₂, sin 2π u₂) are two independent N(0, 1), with
  // u₁ ∈ (0, 1] so the logarithm is finite; the sine's is kept for the next call.
  if (has_spare_normal_) {
    has_spare_normal_ = false;
    return spare_normal_;
  }
  const float u1 = 1.0f - mutations_.next_1d();
  const float u2 = mutations_.next_1d();
  const float radius = std::sqrt(-2.0f * std::log(u1));
  const float angle = 2.0f * kPi * u2;
  spare_normal_ = radius * std::sin(angle);
  has_spare_normal_ = true;
  return radius * std::cos(angle);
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
    const float steps = static_cast<float>(iteration_ - c.modified);
    const float spread = steps == 1.0f ? sigma_ : sigma_ * std::sqrt(steps);
    float v = c.value + spread * normal();
    v -= std::floor(v);
    // Rounding can leave exactly 1 after the wrap; the largest number below 1 that
    // Sampler returns is 1 − 2⁻²⁴.
    c.value = v < 1.0f ? v : 1.0f - 0x1p-24f;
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
