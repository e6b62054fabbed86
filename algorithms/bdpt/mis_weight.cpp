#include "algorithms/bdpt/mis_weight.h"

namespace gibench::bdpt {

namespace {

// A zero density (Dirac after a specular bounce) passes through the ratios as 1.
float remap_zero(float pdf) {
  return pdf != 0.0f ? pdf : 1.0f;
}

// (p_reverse / p_forward)², the factor a vertex contributes to the densities' ratios.
float squared_ratio(float pdf_reverse, float pdf_forward) {
  const float r = remap_zero(pdf_reverse) / remap_zero(pdf_forward);
  return r * r;
}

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

void accumulate_mis_sums(std::vector<PathVertex>& path, SubpathKind kind) {
  for (size_t j = 0; j < path.size(); ++j) {
    PathVertex& v = path[j];
    if (j == 0 && kind == SubpathKind::Camera) {
      v.mis_sum = 0.0f;
      continue;
    }
    // A strategy whose connection would move to v needs v and the vertex before it (for a
    // light vertex: the light's position) sampled by a density, not a Dirac delta.
    const bool before_is_delta = j > 0 ? path[j - 1].delta : v.delta_light;
    const float reachable = !v.delta && !before_is_delta ? 1.0f : 0.0f;
    const float before = j > 0 ? path[j - 1].mis_sum : 0.0f;
    v.mis_sum = squared_ratio(v.pdf_reverse, v.pdf_forward) * (reachable + before);
  }
}

float mis_weight(const SubpathSampler& sampler, const PathVertex* light, int s,
                 const PathVertex* camera, int t, const PathVertex* sampled_light,
                 const ConnectionEdge* connection) {
  // The connected vertices (y on the light side, z on the camera side) and their
  // predecessors.
  const PathVertex* y = s > 0 ? (s == 1 && sampled_light ? sampled_light : &light[s - 1]) : nullptr;
  const PathVertex* y_before = s > 1 ? &light[s - 2] : nullptr;
  const PathVertex* z = t > 0 ? &camera[t - 1] : nullptr;
  const PathVertex* z_before = t > 1 ? &camera[t - 2] : nullptr;

  // The four reverse densities the connection defines: SubpathSampler::pdf's values, with
  // the directions along the subpaths' edges taken from the vertices' cached edges
  // (PathVertex::to_before) and those along the connecting edge from `connection`. A
  // surface vertex with a predecessor on its subpath scatters by its BSDF; the camera and
  // light vertices by their own rules (SubpathSampler::pdf): the camera by p(ω), a light
  // vertex (s = 1) by its emission.
  float z_reverse = 0.0f, z_before_reverse = 0.0f, y_reverse = 0.0f, y_before_reverse = 0.0f;
  if (y && z) {
    const ConnectionEdge& edge = *connection;
    const bool y_scatters = y->kind == PathVertex::Kind::Surface;
    const bool z_scatters = z->kind == PathVertex::Kind::Surface;
    if (y_scatters) {
      if (y_before) z_reverse = across(bsdf_pdf(y->hit, y->to_before, edge.unit), edge, *z);
    } else {
      z_reverse = across(sampler.emission_direction_pdf(*y, edge.unit), edge, *z);
    }
    if (z_scatters) {
      if (z_before) y_reverse = across(bsdf_pdf(z->hit, z->to_before, -edge.unit), edge, *y);
    } else {
      y_reverse = across(edge.camera_pdf, edge, *y);
    }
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

  // Fewer camera vertices: strategies (s + t − i, i) for i = t − 1 … 1. The connected
  // vertex counts as non-delta (it scatters by the connection, not by its BSDF sample).
  float camera_sum = 0.0f;
  if (t >= 2) {
    float farther = 0.0f;  // i ≤ t − 2
    if (t >= 3) {
      const PathVertex& zb = camera[t - 2];
      const float reachable = !zb.delta && !camera[t - 3].delta ? 1.0f : 0.0f;
      farther =
          squared_ratio(z_before_reverse, zb.pdf_forward) * (reachable + camera[t - 3].mis_sum);
    }
    const float reachable = !camera[t - 2].delta ? 1.0f : 0.0f;
    camera_sum = squared_ratio(z_reverse, z->pdf_forward) * (reachable + farther);
  }
  // Fewer light vertices: strategies (i, s + t − i) for i = s − 1 … 0.
  float light_sum = 0.0f;
  if (s >= 1) {
    float farther = 0.0f;  // i ≤ s − 2
    if (s >= 2) {
      const PathVertex& yb = light[s - 2];
      const bool before_is_delta = s >= 3 ? light[s - 3].delta : yb.delta_light;
      const float reachable = !yb.delta && !before_is_delta ? 1.0f : 0.0f;
      const float beyond = s >= 3 ? light[s - 3].mis_sum : 0.0f;
      farther = squared_ratio(y_before_reverse, yb.pdf_forward) * (reachable + beyond);
    }
    const bool before_is_delta = s >= 2 ? light[s - 2].delta : y->delta_light;
    const float reachable = !before_is_delta ? 1.0f : 0.0f;
    light_sum = squared_ratio(y_reverse, y->pdf_forward) * (reachable + farther);
  }
  return 1.0f / (1.0f + camera_sum + light_sum);
}

}  // namespace gibench::bdpt
