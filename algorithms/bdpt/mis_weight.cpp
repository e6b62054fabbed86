#include "algorithms/bdpt/mis_weight.h"

namespace gibench::bdpt {

namespace {

// A zero density (Dirac after a specular bounce) passes through the ratios as 1.
float remap_zero(float pdf) {
  return pdf != 0.0f ? pdf : 1.0f;
}

// The connecting edge from y to z, shared by the two densities across it.
struct ConnectionEdge {
  vec3 d;           // z − y
  vec3 unit;        // glm::normalize(d): towards z; its negation (exact) towards y
  float distance2;  // |d|²
};

// solid_angle_to_area across the connection to `to` (either end: the cosine's sign does
// not matter), the same arithmetic bit for bit.
float across(float pdf_solid_angle, const ConnectionEdge& edge, const PathVertex& to) {
  if (!(edge.distance2 > 0.0f)) return 0.0f;
  float pdf = pdf_solid_angle / edge.distance2;
  if (to.on_surface())
    pdf *= std::fabs(glm::dot(to.hit.geometric_normal, edge.d)) / std::sqrt(edge.distance2);
  return pdf;
}

}  // namespace

float mis_weight(const SubpathSampler& sampler, const PathVertex* light, int s,
                 const PathVertex* camera, int t, const PathVertex* sampled_light) {
  // The connected vertices (y on the light side, z on the camera side) and their
  // predecessors.
  const PathVertex* y = s > 0 ? (s == 1 && sampled_light ? sampled_light : &light[s - 1]) : nullptr;
  const PathVertex* y_before = s > 1 ? &light[s - 2] : nullptr;
  const PathVertex* z = t > 0 ? &camera[t - 1] : nullptr;
  const PathVertex* z_before = t > 1 ? &camera[t - 2] : nullptr;

  // The four reverse densities the connection defines: SubpathSampler::pdf's values, with
  // the directions along the subpaths' edges taken from the vertices' cached edges
  // (PathVertex::to_before) and the connecting edge computed once. A surface vertex with a
  // predecessor on its subpath scatters by its BSDF; the camera and light vertices by their
  // own rules (SubpathSampler::pdf).
  float z_reverse = 0.0f, z_before_reverse = 0.0f, y_reverse = 0.0f, y_before_reverse = 0.0f;
  if (y && z) {
    ConnectionEdge edge;
    edge.d = z->position() - y->position();
    edge.unit = glm::normalize(edge.d);
    edge.distance2 = glm::dot(edge.d, edge.d);
    const bool y_scatters = y->kind == PathVertex::Kind::Surface;
    const bool z_scatters = z->kind == PathVertex::Kind::Surface;
    z_reverse =
        y_scatters ? (y_before ? across(bsdf_pdf(y->hit, y->to_before, edge.unit), edge, *z) : 0.0f)
                   : sampler.pdf(*y, y_before, *z);
    y_reverse =
        z_scatters
            ? (z_before ? across(bsdf_pdf(z->hit, z->to_before, -edge.unit), edge, *y) : 0.0f)
            : sampler.pdf(*z, z_before, *y);
    if (z_before)
      z_before_reverse =
          z_scatters ? solid_angle_to_area_before(bsdf_pdf(z->hit, -edge.unit, z->to_before), *z)
                     : sampler.pdf(*z, y, *z_before);
    if (y_before)
      y_before_reverse =
          y_scatters ? solid_angle_to_area_before(bsdf_pdf(y->hit, edge.unit, y->to_before), *y)
                     : sampler.pdf(*y, z, *y_before);
  } else if (z) {
    // s = 0: the camera subpath's last vertex is on a light, its predecessor lit by it.
    z_reverse = sampler.light_origin_pdf(*z);
    if (z_before) z_before_reverse = sampler.emission_pdf(*z, *z_before);
  }

  auto camera_reverse = [&](int i) {
    if (i == t - 1) return z_reverse;
    if (i == t - 2) return z_before_reverse;
    return camera[i].pdf_reverse;
  };
  // The connected vertices scatter by the connection, not by their (possibly specular) BSDF
  // samples: they count as non-delta.
  auto camera_delta = [&](int i) { return i != t - 1 && camera[i].delta; };
  auto light_vertex = [&](int i) -> const PathVertex& { return i == s - 1 ? *y : light[i]; };
  auto light_reverse = [&](int i) {
    if (i == s - 1) return y_reverse;
    if (i == s - 2) return y_before_reverse;
    return light[i].pdf_reverse;
  };
  auto light_delta = [&](int i) { return i != s - 1 && light[i].delta; };

  float sum = 0.0f;
  float ratio = 1.0f;
  // Fewer camera vertices: strategies (s + t − i, i) for i = t − 1 … 1.
  for (int i = t - 1; i > 0; --i) {
    ratio *= remap_zero(camera_reverse(i)) / remap_zero(camera[i].pdf_forward);
    if (!camera_delta(i) && !camera_delta(i - 1)) sum += ratio * ratio;
  }
  // Fewer light vertices: strategies (i, s + t − i) for i = s − 1 … 0.
  ratio = 1.0f;
  for (int i = s - 1; i >= 0; --i) {
    ratio *= remap_zero(light_reverse(i)) / remap_zero(light_vertex(i).pdf_forward);
    const bool before_is_delta = i > 0 ? light_delta(i - 1) : light_vertex(0).delta_light;
    if (!light_delta(i) && !before_is_delta) sum += ratio * ratio;
  }
  return 1.0f / (1.0f + sum);
}

}  // namespace gibench::bdpt
