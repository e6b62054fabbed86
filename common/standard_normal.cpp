#include "common/standard_normal.h"

#include <cmath>

namespace gibench::ziggurat {

namespace {

// The base strip's right edge r and the common area v of the layers, for 128 layers
// (Marsaglia & Tsang 2000, §2: r = 3.442619855899, v = 9.91256303526217e-3) of the
// unnormalised density f(x) = exp(−x²/2).
constexpr double kR = 3.442619855899;
constexpr double kArea = 9.91256303526217e-3;
// Abscissas are x = m · x_i / 2²⁴ for a 24-bit magnitude m.
constexpr double kScale = 0x1p24;

Table build() {
  // Edges from r down: every layer has area v, so v = x_i (f(x_{i−1}) − f(x_i)), i.e.
  // f(x_{i−1}) = v / x_i + f(x_i).
  std::array<double, kLayers> x{};
  x[kLayers - 1] = kR;
  for (size_t i = kLayers - 1; i > 1; --i)
    x[i - 1] = std::sqrt(-2.0 * std::log(kArea / x[i] + std::exp(-0.5 * x[i] * x[i])));
  x[0] = kArea / std::exp(-0.5 * kR * kR);
  Table z;
  for (size_t i = 0; i < kLayers; ++i) {
    z.width[i] = static_cast<float>(x[i] / kScale);
    z.height[i] = static_cast<float>(i == 0 ? 1.0 : std::exp(-0.5 * x[i] * x[i]));
  }
  z.accept[0] = static_cast<uint32_t>(kR / x[0] * kScale);  // the base's rectangle part
  z.accept[1] = 0;  // the top layer has no core: its inner edge is x = 0
  for (size_t i = 2; i < kLayers; ++i)
    z.accept[i] = static_cast<uint32_t>(x[i - 1] / x[i] * kScale);
  return z;
}

}  // namespace

const Table kTable = build();

float beyond_the_core(Sampler& random, Draw d) {
  for (;;) {
    if (d.layer == 0) {
      // The tail beyond r (Marsaglia 1964): r + t with t = −ln(u₁)/r, accepted when
      // −2 ln(u₂) > t²; 1 − u keeps the logarithms finite.
      const float r = static_cast<float>(kR);
      float t, y;
      do {
        t = -std::log(1.0f - random.next_1d()) / r;
        y = -std::log(1.0f - random.next_1d());
      } while (y + y < t * t);
      return d.negative ? -(r + t) : r + t;
    }
    // A wedge beside the curve: a uniform height in the layer, kept when under f(x).
    const float f_outer = kTable.height[d.layer], f_inner = kTable.height[d.layer - 1];
    if (f_outer + random.next_1d() * (f_inner - f_outer) < std::exp(-0.5f * d.x * d.x))
      return d.value();
    d = draw(random);  // rejected: a new point
    if (d.in_core) return d.value();
  }
}

}  // namespace gibench::ziggurat
