// Unidirectional path tracing with next-event estimation and multiple importance sampling.
//
// | setting          | default | meaning                                                   |
// |------------------|---------|-----------------------------------------------------------|
// | max_bounces      | 64      | scattering events per path; -1 = unlimited (roulette     |
// |                  |         | alone ends paths). 0 shows emitters seen directly, 1 adds |
// |                  |         | direct illumination (docs/design.md, "Conventions").       |
// | russian_roulette | true    | unbiased path termination (survival q, weight 1/q)        |
// | rr_start_bounce  | 3       | first bounce at which roulette may end a path             |
//
// Estimator: Kajiya's rendering equation sampled by camera paths (Kajiya 1986). At every
// non-specular vertex one light sample (lights.h) and one BSDF sample are combined with
// Veach's power heuristic, β = 2 (Veach & Guibas 1995, "Optimally Combining Sampling
// Techniques for Monte Carlo Rendering", eq. 8). Delta lights (point, directional) are
// reachable only by the light sample; specular vertices only by the BSDF sample; the
// background only by escaping paths. No clamping: every sample goes to the film as computed.
//
// Schedule: a tile's paths for one sample index advance together, one vertex per step: one
// Embree stream call intersects every path still in flight (rtcIntersect1M; the first, the
// tile's camera rays, flagged coherent so that Embree traces them as packets), one loop
// shades them, and one stream call answers all their shadow rays (rtcOccluded1M) — the
// "wavefront" order of Laine, Karras & Aila 2013, "Megakernels Considered Harmful", on the
// CPU. On cornell-box the camera-ray packets run about 3× and the shadow-ray streams about
// 1.3–1.6× the single-ray rate (docs/performance.md). Within the shading loop, diffuse
// vertices whose light sample falls on an emitting triangle or on a sphere seen from outside
// (nearly all of them in the Cornell and sphere-lit scenes) wait in lanes and are shaded
// eight at a time in AVX registers where the CPU has AVX2, four at a time in SSE registers
// otherwise (diffuse_vertices_lanes.cpp), by the same template bodies as the scalar steps
// (common/lane_math.h); the rest take the scalar steps. A path's arithmetic
// is the same as tracing it alone (`radiance` runs the scalar steps with single-ray
// queries), and so is every sample on the film, bit for bit, except where a ray meets an edge
// shared by two triangles exactly: Embree's packet and single-ray kernels may then report different
// triangles.
#pragma once

#include <array>
#include <atomic>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "common/accel.h"
#include "common/algorithm.h"
#include "common/camera.h"
#include "common/lights.h"
#include "common/rng.h"

namespace gibench {

class PathTracer final : public Algorithm {
 public:
  static AlgorithmInfo info();

  void prepare(const SceneView& view, const Settings& settings, uint64_t seed) override;
  void advance(Film& film, int passes) override;
  nlohmann::json stats() const override;

  // The radiance estimate of one camera path (exposed for tests).
  struct PathCounters {
    uint64_t camera_rays = 0, extension_rays = 0, shadow_rays = 0;
    uint64_t ended_escaped = 0, ended_max_bounces = 0, ended_roulette = 0, ended_absorbed = 0;
    void add(const PathCounters& other);
  };
  Color radiance(Ray ray, Sampler& sampler, PathCounters& counters) const;

  PathTracer();
  // The number of diffuse vertices shaded together, 4 or 8 (exposed for tests: every width
  // this CPU runs must give the same images). 8 needs AVX2: refused where the CPU lacks it.
  static bool cpu_runs_eight_lanes();
  void set_lane_width(size_t width);
  size_t lane_width() const { return lane_width_; }

 private:
  // One camera path in flight: what it has gathered, and what the next vertex's MIS weight
  // needs to know about the previous one. Its next ray lives beside it (in `radiance`, a
  // local; in a batch, the step's ray array), so the steps write each new ray where the next
  // Embree call reads it.
  struct PathState {
    explicit PathState(const Sampler& s) : sampler(s) {}
    // A camera path's state with its sampler keyed as camera_sample's (camera_samples.h).
    PathState(uint64_t seed, uint64_t pixel, uint64_t sample) : sampler(seed, pixel, sample) {}
    Sampler sampler;
    Color radiance{0.0f};
    Color throughput{1.0f};
    vec3 previous_position{0.0f};
    float previous_bsdf_pdf = 0.0f;
    bool previous_specular = true;  // the camera "vertex" counts as specular: no MIS on hit
    int64_t bounces = 0;
    // The product of eta² over the path's refractions: throughput · eta_scale is the
    // throughput without radiance's 1/eta² scaling, which Russian roulette follows, so that
    // entering glass (throughput × 1/1.5²) does not end 56% of the paths inside it.
    float eta_scale = 1.0f;
    // The current vertex's light sample, waiting for its shadow ray: added to `radiance`
    // when the ray is not blocked.
    Color shadow_contribution{0.0f};
  };
  // A diffuse vertex whose light sample falls on an emitting triangle or on a sphere seen
  // from outside (LightSampler::lane_emitter), with its random numbers drawn, waiting to be
  // shaded with three or seven others by `shade_diffuse`.
  struct DiffuseLane {
    uint32_t path = 0;  // index into the batch's paths
    const SurfaceHit* hit = nullptr;
    vec3 wo{0.0f};
    const Emitter* light = nullptr;
    float light_probability = 0.0f;  // of choosing `light`
    vec2 u_light{0.0f}, u_direction{0.0f};
    bool roulette = false;  // Russian roulette applies at this vertex, with u_roulette
    float u_roulette = 0.0f;
    float eta_scale = 1.0f;  // the path's (PathState::eta_scale)
  };
  static constexpr size_t kMaxLanes = 8;

  // One tile's paths for one sample index, and the buffers of the stream calls that advance
  // them; kept per tile so that no step allocates once the first pass has sized them.
  struct PathBatch {
    std::vector<PathState> paths;
    std::vector<std::pair<int, int>> pixels;  // film pixel of paths[i]
    std::vector<uint32_t> active;             // indices into paths of those still in flight
    // Per active slot k (path active[k]) during one step: its ray, then its hit. The shading
    // loop compacts `active` and `rays` in place, writing each surviving path's next ray to
    // its slot in the next step.
    std::vector<Ray> rays;
    std::vector<SurfaceHit> hits;
    std::vector<uint8_t> found;  // hits[k] holds a hit
    std::vector<RTCRayHit> ray_scratch;
    std::vector<uint32_t> ended;  // paths that ended this step, added to the film after it
    // The step's shadow rays and the paths they belong to:
    std::vector<Ray> shadow_rays;
    std::vector<uint32_t> shadow_paths;
    std::vector<uint8_t> blocked;
    std::vector<RTCRay> shadow_scratch;
    // Diffuse vertices waiting for a full set of lanes.
    std::array<DiffuseLane, kMaxLanes> lanes;
    size_t waiting = 0;
  };
  // Where the shading loop writes what a vertex produced: the step's shadow rays and next
  // rays so far.
  struct StepOutput {
    size_t shadows = 0, still_active = 0;
  };

  // The steps of one path vertex, in order; `wo` is the unit direction back along the ray
  // that reached the vertex. `trace` casts the path's ray. `add_emission` takes its hit
  // (nullptr: the ray escaped), adds what the hit emits, MIS-weighted, and says whether the
  // path goes on. `sample_light` draws the light sample: when it returns true, it has
  // written the shadow ray and left the sample's contribution in the path, to be added if
  // the ray is not blocked. `scatter` draws the BSDF sample, applies Russian roulette,
  // writes the next ray and says whether the path goes on.
  bool trace(const PathState& path, const Ray& ray, SurfaceHit& hit, PathCounters& counters) const;
  bool add_emission(PathState& path, const vec3& wo, const SurfaceHit* hit,
                    PathCounters& counters) const;
  bool sample_light(PathState& path, const vec3& wo, const SurfaceHit& hit, Ray& shadow_ray,
                    PathCounters& counters) const;
  bool scatter(PathState& path, const vec3& wo, const SurfaceHit& hit, Ray& next_ray,
               PathCounters& counters) const;
  // When `path` is at a diffuse vertex whose light sample would pick a light the lanes
  // sample (LightSampler::lane_emitter), draws the vertex's random numbers (in the order
  // sample_light and scatter draw them) into `lane` and returns true; otherwise leaves the
  // path untouched for those two steps.
  bool take_diffuse_lane(PathState& path, const SurfaceHit& hit, const vec3& wo,
                         DiffuseLane& lane) const;
  // sample_light and scatter for batch.lanes[0, batch.waiting), lane_width_ lanes at a time,
  // with the same arithmetic lane by lane (diffuse_vertices_lanes.cpp); writes the shadow
  // rays and next rays at `out` and empties the lanes. `shade_diffuse_x8` is compiled for
  // AVX2 and may run only where the CPU has it.
  void shade_diffuse(PathBatch& batch, StepOutput& out, PathCounters& counters) const {
    if (lane_width_ == 8) {
      shade_diffuse_x8(batch, out, counters);
    } else {
      shade_diffuse_x4(batch, out, counters);
    }
  }
  template <size_t W>
  void shade_diffuse_lanes(PathBatch& batch, StepOutput& out, PathCounters& counters) const;
  void shade_diffuse_x4(PathBatch& batch, StepOutput& out, PathCounters& counters) const;
  void shade_diffuse_x8(PathBatch& batch, StepOutput& out, PathCounters& counters) const;
  // Runs every path of the batch to its end and adds each to its pixel.
  void trace_batch(PathBatch& batch, Film& film, PathCounters& counters) const;

  const SceneView* view_ = nullptr;
  std::optional<Camera> camera_;
  std::unique_ptr<LightSampler> lights_;
  uint64_t seed_ = 0;
  int64_t max_bounces_ = 64;
  bool russian_roulette_ = true;
  int64_t rr_start_bounce_ = 3;
  uint64_t passes_done_ = 0;
  PathCounters totals_;
  // Diffuse vertices shaded together: 8 where the CPU has AVX2, else 4 (the widest this CPU
  // runs, chosen in the constructor; set_lane_width overrides it).
  size_t lane_width_ = 4;
};

}  // namespace gibench
