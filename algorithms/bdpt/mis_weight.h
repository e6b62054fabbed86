// The multiple-importance weight of one bidirectional strategy (Veach 1997, §10.2; the
// power heuristic with β = 2, Veach & Guibas 1995).
//
// A path of k + 1 vertices can be made by k + 1 strategies (s, t): s vertices from a light
// subpath and t from the camera subpath, joined by one connecting edge (for a pinhole camera
// t ≥ 1). With p_s the density of the strategy with s light vertices, the power heuristic's
// weight is w_s = p_s² / Σ_i p_i². The densities share every factor but those of the vertices
// where the strategies differ, so w_s is computed from ratios: moving the connection one
// vertex towards the camera multiplies p_i by (pdf_reverse / pdf_forward) of the vertex that
// changes subpath, and likewise towards the light (Veach 1997, eq. 10.9; pbrt-v4 §13.4.4's
// MISWeight). A strategy that would connect at a specular vertex, or sample a point light's
// position by hitting it, has density zero and is left out of the sum; a zero density
// elsewhere (after a specular bounce) counts as 1 in the ratios, which cancel in pairs.
//
// The connection changes four densities, which the subpaths could not know: the reverse
// densities of the two connected vertices and of their predecessors; for s = 1 the light
// vertex is the one the connection sampled (`sampled_light`), its forward density the light
// subpath's (the light's selection probability times its area density) whatever rule chose
// it, so that every strategy's weight of one path uses the same densities and the weights
// sum to 1.
//
// The ratios of the vertices farther from the connection than those four are the subpath's
// own, so their part of the sum is accumulated once per subpath (PathVertex::mis_sum, the
// recursive form of van Antwerpen 2011 and Georgiev et al. 2012's implementation notes):
// S_j = r_j² (m_j + S_{j−1}), with r_j the vertex's density ratio and m_j 1 when the
// strategy that moves the connection to it can make the path. A weight then costs the same
// for every path length.
#pragma once

#include <vector>

#include "algorithms/bdpt/path_vertex.h"
#include "algorithms/bdpt/subpath_sampler.h"

namespace gibench::bdpt {

// Fills the mis_sum of every vertex of a complete subpath from its densities: the camera's
// (whose first vertex, the pinhole, no strategy can reach) or a light's (whose first vertex a
// strategy reaches unless the light is a point).
enum class SubpathKind { Camera, Light };
void accumulate_mis_sums(std::vector<PathVertex>& path, SubpathKind kind);

// The edge a strategy adds from its last light-side vertex y to its last camera-side vertex
// z (s ≥ 1, t ≥ 1): computed once by connect, for the contribution and for the densities
// across it.
struct ConnectionEdge {
  vec3 d{0.0f};             // z − y
  vec3 unit{0.0f};          // d / |d|: towards z; its negation (exact) towards y
  float distance2 = 0.0f;   // |d|²
  float camera_pdf = 0.0f;  // t = 1: the camera's p(ω) towards y (Camera::direction_pdf)
};
// The edge's geometry, written into `edge` (camera_pdf left for the caller: connect has it
// from its projection). In place and inline: a struct returned or assigned from a temporary
// went through memory in scalar stores and came back in wider loads, which wait for the
// stores (a failed store-to-load forward).
inline void connection_edge(const PathVertex& y, const PathVertex& z, ConnectionEdge& edge) {
  edge.d = z.position() - y.position();
  edge.distance2 = glm::dot(edge.d, edge.d);
  edge.unit = edge.d / std::sqrt(edge.distance2);
}

// w_s for strategy (s, t): the first s vertices of `light` (light[0] the light vertex, or
// `sampled_light` when s = 1 and it is given) joined to the first t of `camera`, both with
// their edges cached (link_to_before) and their mis_sums accumulated; `connection` the
// edge between them (unused for s = 0).
float mis_weight(const SubpathSampler& sampler, const PathVertex* light, int s,
                 const PathVertex* camera, int t, const PathVertex* sampled_light,
                 const ConnectionEdge* connection);

}  // namespace gibench::bdpt
