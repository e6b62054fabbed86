#include "tests/faults/fault_algorithms.h"

#include <algorithm>
#include <functional>
#include <optional>
#include <stdexcept>

#include "algorithms/registry.h"
#include "common/accel.h"
#include "tests/faults/roulette_fault_path_tracer.h"

namespace gibench::faults {

namespace {

// Runs the inner algorithm on a transformed copy of the scene (its own SceneView, which
// lives as long as the wrapper, as the interface requires).
class SceneFault final : public Algorithm {
 public:
  SceneFault(std::unique_ptr<Algorithm> inner, std::function<void(Scene&)> transform)
      : inner_(std::move(inner)), transform_(std::move(transform)) {}

  void prepare(const SceneView& view, const Settings& settings, uint64_t seed) override {
    inner_view_.reset();
    scene_ = view.scene();
    transform_(*scene_);
    inner_view_ = std::make_unique<SceneView>(*scene_);
    inner_->prepare(*inner_view_, settings, seed);
  }
  void advance(Film& film, int passes) override { inner_->advance(film, passes); }
  nlohmann::json stats() const override { return inner_->stats(); }

 private:
  std::unique_ptr<Algorithm> inner_;
  std::function<void(Scene&)> transform_;
  std::optional<Scene> scene_;
  std::unique_ptr<SceneView> inner_view_;
};

// Half the samples counted twice: each odd pass adds the previous pass's samples again, so
// the film claims n samples per pixel but holds n/2 independent ones. Unbiased, but with
// twice the error for its sample count (and a variance estimate that is too small).
class SamplesCountedTwice final : public Algorithm {
 public:
  explicit SamplesCountedTwice(std::unique_ptr<Algorithm> inner) : inner_(std::move(inner)) {}

  void prepare(const SceneView& view, const Settings& settings, uint64_t seed) override {
    inner_->prepare(view, settings, seed);
    last_pass_.reset();
    repeat_next_ = false;
  }
  void advance(Film& film, int passes) override {
    for (int i = 0; i < passes; ++i) {
      if (!repeat_next_) {
        last_pass_.emplace(film.width(), film.height());
        inner_->advance(*last_pass_, 1);
      }
      for (int y = 0; y < film.height(); ++y) {
        for (int x = 0; x < film.width(); ++x) {
          const PixelAccumulator& from = last_pass_->pixel(x, y);
          PixelAccumulator& to = film.pixel(x, y);
          for (int c = 0; c < 3; ++c) {
            to.sum[c] += from.sum[c];
            to.sum_of_squares[c] += from.sum_of_squares[c];
          }
          to.samples += from.samples;
          to.nonfinite_samples += from.nonfinite_samples;
        }
      }
      repeat_next_ = !repeat_next_;
    }
  }
  nlohmann::json stats() const override { return inner_->stats(); }

 private:
  std::unique_ptr<Algorithm> inner_;
  std::optional<Film> last_pass_;
  bool repeat_next_ = false;
};

void scale_albedo(Scene& scene) {
  for (Material& m : scene.materials) m.albedo *= 0.97f;
}

void halve_lights(Scene& scene) {
  auto halve = [](std::vector<Shape>& shapes) {
    for (Shape& s : shapes) s.emission *= 0.5f;
  };
  halve(scene.shapes);
  for (Prototype& p : scene.prototypes) halve(p.shapes);
  for (PointLight& l : scene.point_lights) l.intensity *= 0.5f;
  for (DirectionalLight& l : scene.directional_lights) l.irradiance *= 0.5f;
}

}  // namespace

float roulette_weight_factor = kRouletteWeightFactor;

const char* fault_name(Fault fault) {
  switch (fault) {
    case Fault::AlbedoScaled:
      return "albedo x0.97";
    case Fault::LightPowerHalved:
      return "light power halved";
    case Fault::SamplesCountedTwice:
      return "half the samples counted twice";
    case Fault::RouletteWeight:
      return "Russian roulette weight x0.9";
  }
  return "?";
}

std::unique_ptr<Algorithm> make_faulty(Fault fault, std::unique_ptr<Algorithm> inner) {
  switch (fault) {
    case Fault::AlbedoScaled:
      return std::make_unique<SceneFault>(std::move(inner), scale_albedo);
    case Fault::LightPowerHalved:
      return std::make_unique<SceneFault>(std::move(inner), halve_lights);
    case Fault::SamplesCountedTwice:
      return std::make_unique<SamplesCountedTwice>(std::move(inner));
    case Fault::RouletteWeight:
      return std::make_unique<RouletteFaultPathTracer>();
  }
  throw std::logic_error("unknown fault");
}

AlgorithmFactory faulty_factory(Fault fault, const std::vector<std::string>& targets) {
  for (const std::string& target : targets)
    if (fault == Fault::RouletteWeight && target != "path")
      throw std::invalid_argument("the Russian-roulette fault exists only for 'path'");
  return [fault, targets](const std::string& name) {
    std::unique_ptr<Algorithm> algorithm = find_algorithm(name).create();
    const bool faulty = std::find(targets.begin(), targets.end(), name) != targets.end();
    return faulty ? make_faulty(fault, std::move(algorithm)) : std::move(algorithm);
  };
}

}  // namespace gibench::faults
