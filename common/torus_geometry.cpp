#include "common/torus_geometry.h"

#include <algorithm>
#include <cmath>

#include "common/user_geometry.h"

namespace gibench {

namespace {

double evaluate(const std::array<double, 5>& c, int degree, double x) {
  double value = c[static_cast<size_t>(degree)];
  for (int i = degree - 1; i >= 0; --i) value = value * x + c[static_cast<size_t>(i)];
  return value;
}

// The one root of f in [a, b], where f(a) and f(b) differ in sign and f is monotone: Newton
// steps, falling back to bisection whenever a step leaves the bracket (Yuksel 2022, §3).
double bracketed_root(const std::array<double, 5>& c, int degree, double a, double b) {
  std::array<double, 5> derivative{};
  for (int i = 1; i <= degree; ++i)
    derivative[static_cast<size_t>(i - 1)] = i * c[static_cast<size_t>(i)];
  double fa = evaluate(c, degree, a);
  double x = 0.5 * (a + b);
  for (int iteration = 0; iteration < 100; ++iteration) {
    const double fx = evaluate(c, degree, x);
    if (fx == 0.0) return x;
    // Keep [a, b] bracketing the sign change.
    if ((fx < 0.0) == (fa < 0.0)) {
      a = x;
      fa = fx;
    } else {
      b = x;
    }
    const double slope = evaluate(derivative, degree - 1, x);
    double next = slope != 0.0 ? x - fx / slope : 0.5 * (a + b);
    if (!(next > a && next < b)) next = 0.5 * (a + b);
    if (std::fabs(next - x) <= 1e-15 * std::max(1.0, std::fabs(x)) || b - a <= 1e-300) return next;
    x = next;
  }
  return x;
}

}  // namespace

std::vector<double> polynomial_roots(const std::array<double, 5>& c, int degree, double lo,
                                     double hi) {
  std::vector<double> roots;
  while (degree > 0 && c[static_cast<size_t>(degree)] == 0.0) --degree;
  if (degree == 0) return roots;
  if (degree == 1) {
    const double x = -c[0] / c[1];
    if (x >= lo && x <= hi) roots.push_back(x);
    return roots;
  }
  // The critical points split [lo, hi] into pieces where f is monotone.
  std::array<double, 5> derivative{};
  for (int i = 1; i <= degree; ++i)
    derivative[static_cast<size_t>(i - 1)] = i * c[static_cast<size_t>(i)];
  std::vector<double> ends = polynomial_roots(derivative, degree - 1, lo, hi);
  ends.insert(ends.begin(), lo);
  ends.push_back(hi);
  for (size_t i = 0; i + 1 < ends.size(); ++i) {
    const double a = ends[i], b = ends[i + 1];
    const double fa = evaluate(c, degree, a), fb = evaluate(c, degree, b);
    if (fa == 0.0) {
      if (roots.empty() || roots.back() != a) roots.push_back(a);
      continue;
    }
    if ((fa < 0.0) != (fb < 0.0) && fb != 0.0) roots.push_back(bracketed_root(c, degree, a, b));
    if (fb == 0.0 && i + 2 == ends.size()) roots.push_back(b);
  }
  return roots;
}

TorusQuartic torus_quartic(const Torus& torus, const vec3& origin, const vec3& direction) {
  TorusQuartic out;
  const glm::dvec3 d_raw(direction);
  out.direction_length = glm::length(d_raw);
  const glm::dvec3 d = d_raw / out.direction_length;
  const glm::dvec3 o = glm::dvec3(origin) - glm::dvec3(torus.center);
  const double R = torus.major_radius, r = torus.minor_radius;
  const double bound = R + r;
  // Closest point to the centre: q = o + s_offset·d with s_offset = −o·d.
  out.s_offset = -glm::dot(o, d);
  const glm::dvec3 q = o + out.s_offset * d;
  const double q2 = glm::dot(q, q);
  if (q2 > bound * bound) return out;
  const double half_chord = std::sqrt(bound * bound - q2);
  out.s_min = -half_chord;
  out.s_max = half_chord;
  out.crosses_bounds = true;
  // f(s) = (|q + s d|² + R² − r²)² − 4R² ((q_x + s d_x)² + (q_z + s d_z)²), expanded.
  const double beta = glm::dot(q, d);  // ~0 by construction; kept for exactness
  const double gamma = q2 + R * R - r * r;
  const double a2 = d.x * d.x + d.z * d.z, a1 = 2.0 * (q.x * d.x + q.z * d.z),
               a0 = q.x * q.x + q.z * q.z;
  const double four_r2 = 4.0 * R * R;
  out.c = {gamma * gamma - four_r2 * a0, 4.0 * beta * gamma - four_r2 * a1,
           4.0 * beta * beta + 2.0 * gamma - four_r2 * a2, 4.0 * beta, 1.0};
  return out;
}

std::vector<double> intersect_torus(const Torus& torus, const vec3& origin, const vec3& direction) {
  const TorusQuartic quartic = torus_quartic(torus, origin, direction);
  std::vector<double> ts;
  if (!quartic.crosses_bounds) return ts;
  for (const double s : polynomial_roots(quartic.c, 4, quartic.s_min, quartic.s_max)) {
    const double t = (quartic.s_offset + s) / quartic.direction_length;
    if (t > 0.0) ts.push_back(t);
  }
  return ts;
}

vec3 torus_point(const Torus& torus, float phi, float theta) {
  const double ring = torus.major_radius + torus.minor_radius * std::cos(double(theta));
  return vec3(glm::dvec3(torus.center) + glm::dvec3(ring * std::cos(double(phi)),
                                                    torus.minor_radius * std::sin(double(theta)),
                                                    ring * std::sin(double(phi))));
}

vec3 torus_normal(float phi, float theta) {
  const double ct = std::cos(double(theta));
  return vec3(glm::normalize(
      glm::dvec3(ct * std::cos(double(phi)), std::sin(double(theta)), ct * std::sin(double(phi)))));
}

vec2 torus_angles(const Torus& torus, const glm::dvec3& p) {
  const glm::dvec3 q = p - glm::dvec3(torus.center);
  const double phi = std::atan2(q.z, q.x);
  const double radial = std::sqrt(q.x * q.x + q.z * q.z) - torus.major_radius;
  const double theta = std::atan2(q.y, radial);
  return vec2(static_cast<float>(phi), static_cast<float>(theta));
}

double torus_surface_distance(const Torus& torus, const glm::dvec3& p) {
  const glm::dvec3 q = p - glm::dvec3(torus.center);
  const double radial = std::sqrt(q.x * q.x + q.z * q.z) - torus.major_radius;
  return std::sqrt(radial * radial + q.y * q.y) - torus.minor_radius;
}

TriangleMesh tessellate_torus(const Torus& torus, int rings, int sides) {
  TriangleMesh mesh;
  const double two_pi = 2.0 * 3.14159265358979323846;
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < sides; ++j)
      mesh.positions.push_back(torus_point(torus, static_cast<float>(two_pi * i / rings),
                                           static_cast<float>(two_pi * j / sides)));
  const auto index = [&](int i, int j) {
    return static_cast<uint32_t>((i % rings) * sides + (j % sides));
  };
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < sides; ++j) {
      // φ grows towards +z from +x and θ towards +y from outward: (dφ × dθ) points inward,
      // so the corners go (i, j), (i, j+1), (i+1, j+1) for an outward front face.
      mesh.triangles.push_back({index(i, j), index(i, j + 1), index(i + 1, j + 1)});
      mesh.triangles.push_back({index(i, j), index(i + 1, j + 1), index(i + 1, j)});
    }
  return mesh;
}

namespace {

struct TorusTraits {
  using Primitive = Torus;
  static void bounds(const Torus& torus, vec3& lower, vec3& upper) {
    const vec3 half(torus.major_radius + torus.minor_radius, torus.minor_radius,
                    torus.major_radius + torus.minor_radius);
    lower = torus.center - half;
    upper = torus.center + half;
  }
  // intersect_torus lists the roots in ascending order.
  static std::optional<double> nearest_root(const Torus& torus, const UserRayLane& ray) {
    for (const double t : intersect_torus(torus, ray.origin, ray.direction)) {
      if (t <= ray.t_near) continue;
      if (t >= ray.t_far) break;
      return t;
    }
    return std::nullopt;
  }
  // The angles (φ, θ) of the hit point and the unit normal rebuilt from them.
  static UserSurfacePoint surface_point(const Torus& torus, const UserRayLane& ray, double t) {
    const glm::dvec3 p = glm::dvec3(ray.origin) + t * glm::dvec3(ray.direction);
    const vec2 angles = torus_angles(torus, p);
    return {torus_normal(angles.x, angles.y), angles.x, angles.y};
  }
};

}  // namespace

RTCGeometry create_torus_geometry(RTCDevice device, const Torus* torus) {
  return create_user_geometry<TorusTraits>(device, torus);
}

}  // namespace gibench
