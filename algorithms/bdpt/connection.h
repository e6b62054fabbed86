// The contribution of one bidirectional strategy (s, t) to the image (Veach 1997, §10.2):
// the unweighted estimate C*_{s,t} = α^L_s · c_{s,t} · α^E_t, where α are the subpaths'
// throughputs (PathVertex::beta) and c_{s,t} the connecting edge's factor:
//   s = 0: the camera subpath's last vertex is on a light: c = L_e towards the camera side;
//   t = 1: the light subpath's last vertex is joined to the pinhole and projected to a pixel
//          (light tracing): c = f · G · W_e cos θ_camera (camera.h), splatted;
//   s = 1: a fresh light sample from the camera subpath's last vertex (next-event
//          estimation), with LightSampler's own densities;
//   else:  f_light · G · f_camera, G = |cos θ_y| |cos θ_z| / d².
// Every factor but visibility is evaluated first, so a zero contribution costs no ray.
#pragma once

#include "algorithms/bdpt/path_vertex.h"
#include "algorithms/bdpt/subpath_sampler.h"

namespace gibench::bdpt {

struct Contribution {
  Color value{0.0f};    // C*_{s,t}, times the MIS weight unless unweighted
  vec2 raster{0.0f};    // t = 1: the pixel position it lands on
  float weight = 0.0f;  // the strategy's MIS weight (1 when unweighted)
  int s = 0, t = 0;     // the strategy, set by bidirectional_sample
};

// False when the strategy contributes nothing for these subpaths. `sampler` (Sampler or a
// PrimarySamples stream) supplies the s = 1 light sample. `weighted` = false returns C*_{s,t} alone
// (one strategy rendered by itself, an unbiased estimator of the paths it can sample).
template <class Random>
bool connect(const SubpathSampler& paths, const PathVertex* light, int s, const PathVertex* camera,
             int t, Random& sampler, bool weighted, Contribution& out, WalkCounters& counters);

}  // namespace gibench::bdpt
