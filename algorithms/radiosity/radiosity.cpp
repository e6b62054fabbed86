#include "algorithms/radiosity/radiosity.h"

#include "algorithms/radiosity/hierarchical_solver.h"
#include "algorithms/radiosity/progressive_solver.h"
#include "common/direct_light.h"
#include "common/tile_loop.h"

namespace gibench {

using radiosity::PatchHierarchy;
using radiosity::PatchHit;

namespace {
constexpr uint64_t kCameraStream = 0x4341;  // camera jitter and direct-light samples
}

AlgorithmInfo Radiosity::info() {
  AlgorithmInfo info;
  info.name = "radiosity";
  info.description =
      "Radiosity on diffuse patches: progressive refinement shooting (Cohen et al. 1988) or "
      "hierarchical radiosity (Hanrahan et al. 1991) with ray-cast form factors; biased by "
      "meshing, consistent as patches shrink.";
  info.supported = {Feature::DiffuseMaterial, Feature::AreaLight,      Feature::PointLight,
                    Feature::TriangleMesh,    Feature::AnalyticSphere, Feature::Instancing};
  info.settings = {
      SettingSpec::choice("solver", "progressive", {"progressive", "hierarchical"},
                          "progressive refinement shooting (Cohen, Chen, Wallace & Greenberg "
                          "1988) or hierarchical radiosity (Hanrahan, Salzman & Aupperle 1991)"),
      SettingSpec::integer("patches", 256, 1, 4000000,
                           "target patches per surface side: every surface is split (4 ways per "
                           "level, at most 9 levels) until its pieces are at most (total area of "
                           "one side) / patches"),
      SettingSpec::integer("samples_per_pair", 4, 1, 4096,
                           "progressive: rays per shooting step = this × the patch count, so an "
                           "average receiver gets about this many hits; hierarchical: point "
                           "pairs per link"),
      SettingSpec::integer("shots_per_pass", 64, 1, 100000000,
                           "progressive: shooting steps per pass"),
      SettingSpec::real("refinement_epsilon", 0.05, 0.0, 1e9,
                        "hierarchical: a link is refined while it carries more than ε × "
                        "(emitted power / patch count)"),
      SettingSpec::real("convergence_threshold", 1e-3, 0.0, 1.0,
                        "the solver stops once its residual is at most this fraction of the "
                        "initial one"),
      SettingSpec::boolean("ambient_correction", false,
                           "progressive: show B + ρ·ambient, Cohen et al.'s estimate of the "
                           "light not yet shot (eq. 7)"),
      SettingSpec::choice("display", "flat", {"flat", "interpolated"},
                          "flat: the patch's B; interpolated: barycentric (triangles) or "
                          "bilinear (sphere cells) between vertex values, each the area-weighted "
                          "mean of the patches around it"),
      SettingSpec::boolean("direct_lighting", false,
                           "per-pixel direct light (one light sample and shadow ray per pixel "
                           "sample, as the path tracer's next-event estimation) plus Le, and "
                           "only the patches' indirect part B − E − B_direct"),
      SettingSpec::integer("point_light_samples", 16, 1, 65536,
                           "shadow rays per patch and point light"),
  };
  info.pass_unit = "solver pass (a batch of shots or one iteration) and sample per pixel";
  info.stress_budget = {{{"patches", "64"}}, 16};
  return info;
}

void Radiosity::prepare(const SceneView& view, const Settings& settings, uint64_t seed) {
  view_ = &view;
  camera_.emplace(view.scene().camera);
  lights_ = std::make_unique<LightSampler>(view);
  seed_ = seed;
  solver_name_ = settings.choice("solver");
  display_ = settings.choice("display");
  interpolate_ = display_ == "interpolated";
  direct_lighting_ = settings.boolean("direct_lighting");
  convergence_threshold_ = settings.real("convergence_threshold");
  hierarchy_ = std::make_unique<PatchHierarchy>(view.scene(),
                                                static_cast<uint64_t>(settings.integer("patches")));
  locator_ = std::make_unique<radiosity::PatchLocator>(*hierarchy_);
  const uint64_t samples_per_pair = static_cast<uint64_t>(settings.integer("samples_per_pair"));
  const int point_light_samples = static_cast<int>(settings.integer("point_light_samples"));
  const double refinement_epsilon = settings.real("refinement_epsilon");
  const uint64_t shots_per_pass = static_cast<uint64_t>(settings.integer("shots_per_pass"));
  const bool ambient_correction = settings.boolean("ambient_correction");
  if (solver_name_ == "hierarchical") {
    radiosity::HierarchicalSolver::Options options;
    options.samples_per_link = static_cast<int>(samples_per_pair);
    options.refinement_epsilon = refinement_epsilon;
    options.point_light_samples = point_light_samples;
    options.seed = seed;
    solver_ = std::make_unique<radiosity::HierarchicalSolver>(view, *hierarchy_, options);
  } else {
    radiosity::ProgressiveSolver::Options options;
    options.rays_per_shot = samples_per_pair * hierarchy_->patch_count();
    options.shots_per_pass = shots_per_pass;
    options.point_light_samples = point_light_samples;
    options.ambient_correction = ambient_correction;
    options.convergence_threshold = convergence_threshold_;
    options.seed = seed;
    solver_ = std::make_unique<radiosity::ProgressiveSolver>(view, *hierarchy_, *locator_, options);
  }
  records_.clear();
  keeping_records_ = true;
  passes_done_ = 0;
  residual_history_.clear();
  camera_rays_ = 0;
  camera_counters_ = {};
  peak_record_bytes_ = 0;
  update_display_values();
}

bool Radiosity::solution_converged() const {
  const double initial = solver_->initial_residual();
  return initial <= 0.0 || solver_->residual() <= convergence_threshold_ * initial;
}

void Radiosity::update_display_values() {
  std::vector<Color> values = solver_->patch_radiosity();
  if (direct_lighting_) {
    // The pixel pass computes Le and direct light itself; the patches add the rest.
    const std::vector<Color> direct = solver_->patch_direct_radiosity();
    for (size_t p = 0; p < values.size(); ++p)
      // B ≥ E + B_direct holds exactly; max() only removes float rounding below 0.
      values[p] = glm::max(values[p] - hierarchy_->patch_emission(p) - direct[p], Color(0.0f));
  }
  if (!interpolate_) {
    display_values_ = std::move(values);
    return;
  }
  // Vertex radiosity: the area-weighted mean of the patches around it (Cohen & Wallace,
  // "Radiosity and Realistic Image Synthesis", §9.2.1, nodal averaging).
  std::vector<dvec3> sum(hierarchy_->vertex_count(), dvec3(0.0));
  std::vector<double> weight(hierarchy_->vertex_count(), 0.0);
  const auto& vertices = hierarchy_->patch_vertices();
  for (size_t p = 0; p < values.size(); ++p) {
    const double area = static_cast<double>(hierarchy_->patch_area(p));
    for (int k = 0; k < PatchHierarchy::kVerticesPerPatch; ++k) {
      const int32_t v = vertices[p * PatchHierarchy::kVerticesPerPatch + static_cast<size_t>(k)];
      if (v < 0) continue;
      sum[static_cast<size_t>(v)] += area * dvec3(values[p]);
      weight[static_cast<size_t>(v)] += area;
    }
  }
  display_values_.assign(sum.size(), Color(0.0f));
  for (size_t v = 0; v < sum.size(); ++v)
    if (weight[v] > 0.0) display_values_[v] = Color(sum[v] / weight[v]);
}

Radiosity::SampleRecord Radiosity::take_sample(const Ray& ray, Sampler& sampler,
                                               CameraCounters& counters) const {
  SampleRecord record;
  SurfaceHit hit;
  if (!view_->intersect(ray, hit, true)) {
    record.fixed = view_->scene().background;
    return record;
  }
  const PatchHit patch = locator_->locate(hit, ray.direction);
  if (patch.patch < 0) ++counters.unlocated_hits;
  record.patch = patch.patch;
  record.local = patch.local;
  if (!direct_lighting_) return record;
  const vec3 wo = -ray.direction;
  record.fixed = hit.emitted_radiance(wo, view_->emitters());
  record.fixed += sample_direct_light(*view_, *lights_, hit, wo, sampler, counters.shadow_rays);
  return record;
}

Color Radiosity::shade(const SampleRecord& record) const {
  if (record.patch < 0) return record.fixed;
  const size_t p = static_cast<size_t>(record.patch);
  Color radiosity_value(0.0f);
  if (!interpolate_) {
    radiosity_value = display_values_[p];
  } else {
    const int32_t* v = &hierarchy_->patch_vertices()[p * PatchHierarchy::kVerticesPerPatch];
    const auto value = [&](int k) { return display_values_[static_cast<size_t>(v[k])]; };
    const float a = record.local.x, b = record.local.y;
    if (v[3] < 0) {  // triangle piece: barycentric (1 − a − b, a, b)
      radiosity_value = (1.0f - a - b) * value(0) + a * value(1) + b * value(2);
    } else {  // sphere cell: bilinear in (z, φ); corners (z0,φ0) (z0,φ1) (z1,φ1) (z1,φ0)
      radiosity_value = (1.0f - a) * (1.0f - b) * value(0) + (1.0f - a) * b * value(1) +
                        a * b * value(2) + a * (1.0f - b) * value(3);
    }
  }
  // Exitant radiance of a Lambertian surface of radiosity B: L = B/π.
  return record.fixed + radiosity_value * kInvPi;
}

void Radiosity::advance(Film& film, int passes) {
  const size_t pixels = film.pixel_count();
  const int width = film.width();
  for (int pass = 0; pass < passes; ++pass) {
    const bool was_converged = !keeping_records_;
    if (!was_converged) {
      solver_->iterate();
      update_display_values();
    }
    const uint64_t sample = passes_done_++;
    const double initial = solver_->initial_residual();
    residual_history_.push_back(initial > 0.0 ? solver_->residual() / initial : 0.0);
    // One block of records per pass, so keeping another pass never copies the earlier ones
    // (growing one array did, serially: 4% of a two-thread render on cornell-box).
    if (keeping_records_) records_.push_back(std::make_unique<SampleRecord[]>(pixels));
    const size_t samples_kept = records_.size();
    SampleRecord* const newest = keeping_records_ ? records_.back().get() : nullptr;
    const bool converged_now = solution_converged();

    camera_counters_.add(for_each_camera_sample_counted<CameraCounters>(
        width, film.height(), *camera_, {seed_, kCameraStream, sample, 1},
        [&](int x, int y, uint64_t pixel, const Ray& ray, Sampler& sampler,
            CameraCounters& counters, NoScratch&) {
          const SampleRecord record = take_sample(ray, sampler, counters);
          if (!keeping_records_) {
            film.add_sample(x, y, shade(record));
            return;
          }
          newest[pixel] = record;
          // Re-shade every kept sample under the current solution (Film::mean = the image
          // of the current solution).
          PixelAccumulator& accumulator = film.pixel(x, y);
          accumulator = PixelAccumulator{};
          for (size_t s = 0; s < samples_kept; ++s)
            film.add_sample(x, y, shade(records_[s][pixel]));
        }));
    camera_rays_ += pixels;
    peak_record_bytes_ =
        std::max(peak_record_bytes_, records_.size() * pixels * sizeof(SampleRecord));
    if (keeping_records_ && converged_now) {
      keeping_records_ = false;
      records_.clear();
      records_.shrink_to_fit();
    }
  }
}

nlohmann::json Radiosity::stats() const {
  nlohmann::json out = nlohmann::json::object();
  if (!hierarchy_) return out;  // not prepared
  const PatchHierarchy& h = *hierarchy_;
  double min_area = kInfinity, max_area = 0.0;
  for (size_t p = 0; p < h.patch_count(); ++p) {
    min_area = std::min(min_area, static_cast<double>(h.patch_area(p)));
    max_area = std::max(max_area, static_cast<double>(h.patch_area(p)));
  }
  const double initial = solver_->initial_residual();
  out["solver"] = solver_name_;
  out["render_mode"] =
      std::string(direct_lighting_ ? "direct_lighting_plus_indirect_" : "") + display_;
  out["display"] = display_;
  out["direct_lighting"] = direct_lighting_;
  out["passes"] = passes_done_;
  out["samples_per_pixel"] = passes_done_;
  out["surfaces"] = h.surfaces().size();
  out["coincident_surfaces"] = h.coincident_surfaces();
  out["unmeshed_coincident_surfaces"] = h.unmeshed_surfaces();
  out["elements"] = h.elements().size();
  out["patches"] = h.patch_count();
  out["patch_area"] = {{"total", h.total_area()},
                       {"mean", h.patch_count() ? h.total_area() / double(h.patch_count()) : 0.0},
                       {"min", h.patch_count() ? min_area : 0.0},
                       {"max", max_area}};
  out["residual"] = solver_->residual();
  out["initial_residual"] = initial;
  out["relative_residual"] = initial > 0.0 ? solver_->residual() / initial : 0.0;
  out["residual_history"] = residual_history_;
  out["converged"] = solution_converged();
  out["camera_rays"] = camera_rays_;
  out["shadow_rays"] = camera_counters_.shadow_rays;
  out["unlocated_camera_hits"] = camera_counters_.unlocated_hits;
  const nlohmann::json solver_stats = solver_->stats();
  out["solver_stats"] = solver_stats;
  out["rays_cast"] = camera_rays_ + camera_counters_.shadow_rays +
                     solver_stats.value("form_factor_rays", 0ull) +
                     solver_stats.value("visibility_rays", 0ull);
  out["bytes"] = {{"mesh", h.bytes()},
                  {"locator", locator_->bytes()},
                  {"solver", solver_->bytes()},
                  {"peak_sample_records", peak_record_bytes_}};
  return out;
}

}  // namespace gibench
