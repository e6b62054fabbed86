#include "harness/stress_measure.h"

#include <cmath>
#include <stdexcept>

#include "algorithms/registry.h"
#include "common/accel.h"
#include "common/film_z_test.h"
#include "common/json_reader.h"
#include "common/scene_loader.h"
#include "common/settings.h"
#include "common/statistics.h"
#include "harness/render_session.h"

namespace gibench {

namespace {

// The stress settings of `algorithm` with `overrides` replacing single ones, checked first:
// a bad value is an InputError before any Embree work.
Settings resolved_stress_settings(const AlgorithmInfo& info,
                                  const std::map<std::string, std::string>& overrides) {
  std::map<std::string, std::string> values = info.stress_budget.settings;
  for (const auto& [key, value] : overrides) values[key] = value;
  return Settings::resolve(info.settings, values, info.name, "stress");
}

}  // namespace

PreparedAlgorithm::PreparedAlgorithm(const Scene& scene, const std::string& algorithm,
                                     uint64_t seed,
                                     const std::map<std::string, std::string>& overrides) {
  const AlgorithmEntry& entry = find_algorithm(algorithm);
  const Settings settings = resolved_stress_settings(entry.info(), overrides);
  view_ = std::make_unique<SceneView>(scene);
  algorithm_ = entry.create();
  algorithm_->prepare(*view_, settings, seed);
}

PreparedAlgorithm::~PreparedAlgorithm() {
  algorithm_.reset();
  view_.reset();
}

void PreparedAlgorithm::advance(Film& film, int passes) {
  algorithm_->advance(film, passes);
}

nlohmann::json PreparedAlgorithm::stats() const {
  return algorithm_->stats();
}

const Film& scale_base_film(const StressContext& context, const std::string& algorithm) {
  auto& films = *context.shared_films;
  const std::string key = "scale-base/" + algorithm;
  auto found = films.find(key);
  if (found == films.end())
    found = films
                .emplace(key, stress_render(load_stress_scene(context, "scale-base.json"),
                                            algorithm, context.seed)
                                  .film)
                .first;
  return found->second;
}

StressRender stress_render(const Scene& scene, const std::string& algorithm, uint64_t seed,
                           const std::map<std::string, std::string>& overrides, int passes) {
  const AlgorithmEntry& entry = find_algorithm(algorithm);
  const Settings settings = resolved_stress_settings(entry.info(), overrides);
  const SceneView view(scene);
  RenderSession session(view, entry.create(), 0);
  session.prepare(settings, seed);
  session.run(Budget::of_samples(
                  static_cast<uint64_t>(passes > 0 ? passes : entry.info().stress_budget.passes)),
              CheckpointSchedule::final_only());
  StressRender out;
  out.seconds = session.progress().total_seconds();
  out.stats = session.stats();
  if (const uint64_t bad = session.nonfinite_samples(); bad > 0)
    throw std::runtime_error(std::to_string(bad) + " NaN/Inf samples");
  out.film = session.take_film();
  return out;
}

FilmComparison compare_films(const Film& a, const Film& b, double b_factor, double variance_floor) {
  // b's own sample variance, floored like a's, scaled by f² (docs/stress.md, "The Z-test").
  const double floor = variance_floor * b_factor * b_factor;
  const FilmZTest test = film_z_test(
      a,
      [&](int x, int y, dvec3& expected, dvec3& variance) {
        const double n_b = static_cast<double>(std::max<uint64_t>(b.pixel(x, y).samples, 1));
        const dvec3 var_b = b.sample_variance(x, y);
        expected = b_factor * b.mean(x, y);
        for (int c = 0; c < 3; ++c)
          variance[c] = std::max(b_factor * b_factor * var_b[c], floor) / n_b;
      },
      0.01, floor);
  FilmComparison out;
  out.pass_fraction = test.pass_fraction();
  out.worst_z = test.worst_z;
  return out;
}

double max_relative_difference(const Film& a, const Film& b, double b_factor) {
  double image_mean = 0.0;
  for (int y = 0; y < b.height(); ++y)
    for (int x = 0; x < b.width(); ++x) {
      const dvec3 m = b.mean(x, y);
      image_mean += std::fabs(b_factor) * (std::fabs(m.x) + std::fabs(m.y) + std::fabs(m.z));
    }
  image_mean /= 3.0 * static_cast<double>(b.pixel_count());
  const double floor = 1e-3 * image_mean;
  double worst = 0.0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      const dvec3 mean_a = a.mean(x, y), mean_b = b_factor * b.mean(x, y);
      for (int c = 0; c < 3; ++c) {
        const double d = std::fabs(mean_a[c] - mean_b[c]) / (std::fabs(mean_b[c]) + floor);
        worst = std::max(worst, std::isfinite(d) ? d : 1e300);
      }
    }
  return worst;
}

FilmMean film_mean(const Film& film, int channel) {
  double sum = 0.0, sum_sq = 0.0;
  uint64_t n = 0;
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) {
      const PixelAccumulator& p = film.pixel(x, y);
      sum += p.sum[channel];
      sum_sq += p.sum_of_squares[channel];
      n += p.samples;
    }
  FilmMean out;
  if (n == 0) return out;
  const double count = static_cast<double>(n);
  out.mean = sum / count;
  const double variance = n > 1 ? (sum_sq - sum * sum / count) / (count - 1.0) : 0.0;
  out.standard_error = std::sqrt(std::max(variance, 0.0) / count);
  return out;
}

namespace {

vec3 affine(const vec3& p, double scale, const dvec3& translation) {
  return vec3(scale * dvec3(p) + translation);
}

void transform_shape(Shape& shape, double scale, const dvec3& translation) {
  if (shape.kind == ShapeKind::Sphere) {
    shape.sphere.center = affine(shape.sphere.center, scale, translation);
    shape.sphere.radius = static_cast<float>(scale * shape.sphere.radius);
  } else {
    for (vec3& p : shape.mesh.positions) p = affine(p, scale, translation);
  }
}

}  // namespace

Scene transformed_scene(const Scene& scene, double scale, const dvec3& translation) {
  Scene out = scene;
  out.camera.position = affine(scene.camera.position, scale, translation);
  for (Shape& shape : out.shapes) transform_shape(shape, scale, translation);
  // Instances: world = S·M·object, composed in double.
  for (Instance& instance : out.instances) {
    glm::dmat4 m(instance.object_to_world);
    glm::dmat4 s(scale);
    s[3] = glm::dvec4(translation, 1.0);
    instance.object_to_world = mat4(s * m);
  }
  for (PointLight& light : out.point_lights) {
    light.position = affine(light.position, scale, translation);
    light.intensity = Color(scale * scale * dvec3(light.intensity));
  }
  return out;
}

Scene scaled_emitters(const Scene& scene, double factor) {
  Scene out = scene;
  const auto scale = [factor](Color& c) { c = Color(factor * dvec3(c)); };
  for (Shape& shape : out.shapes) scale(shape.emission);
  for (Prototype& prototype : out.prototypes)
    for (Shape& shape : prototype.shapes) scale(shape.emission);
  for (PointLight& light : out.point_lights) scale(light.intensity);
  for (DirectionalLight& light : out.directional_lights) scale(light.irradiance);
  scale(out.background);
  return out;
}

namespace {

void translate_point(nlohmann::json& point, const dvec3& d) {
  for (int i = 0; i < 3; ++i)
    point[static_cast<size_t>(i)] = point[static_cast<size_t>(i)].get<double>() + d[i];
}

}  // namespace

Scene translated_stress_scene(const StressContext& context, const std::string& file_name,
                              const dvec3& translation, bool camera_too) {
  const std::filesystem::path file = context.scenes_folder / "stress" / file_name;
  nlohmann::json scene = load_json_file(file);
  if (camera_too) {
    nlohmann::json& camera = scene.at("camera");
    translate_point(camera.at("position"), translation);
    if (camera.contains("look_at")) translate_point(camera.at("look_at"), translation);
  }
  for (nlohmann::json& shape : scene.at("shapes")) {
    const std::string type = shape.at("type").get<std::string>();
    if (type == "quad") {
      for (nlohmann::json& p : shape.at("vertices")) translate_point(p, translation);
    } else if (type == "mesh" && shape.contains("positions")) {
      for (nlohmann::json& p : shape.at("positions")) translate_point(p, translation);
    } else if (type == "sphere" || type == "torus") {
      if (!shape.contains("center")) shape["center"] = {0.0, 0.0, 0.0};
      translate_point(shape.at("center"), translation);
    } else if (type == "instance") {
      // Transform ops apply in the order listed: the translation goes last.
      shape["transform"].push_back({{"translate", {translation.x, translation.y, translation.z}}});
    } else {
      throw std::runtime_error(file.string() + ": cannot translate a shape of type " + type +
                               " in its file (an OBJ mesh outside an instance)");
    }
  }
  if (scene.contains("lights"))
    for (nlohmann::json& light : scene.at("lights"))
      if (light.at("type") == "point") translate_point(light.at("position"), translation);
  // nlohmann writes doubles with 17 significant digits: the text parses back to the same
  // doubles, so the loader sees exactly the translated coordinates.
  return parse_scene(scene.dump(), file);
}

Scene load_stress_scene(const StressContext& context, const std::string& file_name) {
  return load_scene(context.scenes_folder / "stress" / file_name);
}

}  // namespace gibench
