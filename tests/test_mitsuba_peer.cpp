// gibench's path tracer against Mitsuba 3's, through the peer renderer the matrix runs
// (harness/peer_cell.h, docs/peers.md): the scene exported by `gibench export --format
// mitsuba`, Mitsuba 3 run by scripts/mitsuba_render.py in the virtual environment that
// `scripts/setup.sh --mitsuba` makes (scripts/test.sh runs it first). Mitsuba returns only
// mean images, so its per-pixel variance comes from independent renders.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "common/film_z_test.h"
#include "common/metrics.h"
#include "harness/peer_cell.h"
#include "harness/peer_renderer.h"
#include "harness/render_job.h"
#include "scene_builders.h"
#include "temp_dir.h"

namespace gibench {
namespace {

constexpr int kRenders = 12;           // independent Mitsuba renders
constexpr uint64_t kMitsubaSpp = 512;  // each
constexpr int kOurSpp = 6144;          // as many samples as all Mitsuba renders together

// Mitsuba's per-pixel mean over the renders and the variance of that mean (the renders'
// sample variance over their count), and the same for the image mean.
struct IndependentRenders {
  RgbImage mean, variance_of_mean;
  dvec3 image_mean{0.0}, image_mean_variance{0.0};
};

IndependentRenders mitsuba_renders(const Scene& scene, const testing::TempDir& dir) {
  const PeerRendererInfo& peer = find_peer_renderer("mitsuba:path");
  const Settings settings =
      Settings::resolve_json(peer.settings, nlohmann::json::object(), peer.name, "test", "");
  std::vector<RgbImage> images;
  for (int k = 0; k < kRenders; ++k) {
    const PeerCellRun run =
        run_peer_cell(peer, settings, scene, Budget::of_samples(kMitsubaSpp),
                      static_cast<uint64_t>(k + 1), 0, dir.path() / ("cell" + std::to_string(k)));
    EXPECT_EQ(run.checkpoints.back().nonfinite_values, 0u);
    EXPECT_EQ(run.checkpoints.back().samples_per_pixel, kMitsubaSpp);
    images.push_back(run.checkpoints.back().mean);
  }
  const int w = scene.camera.width, h = scene.camera.height;
  const double n = static_cast<double>(kRenders);
  IndependentRenders out{RgbImage(w, h), RgbImage(w, h)};
  std::vector<dvec3> image_means(kRenders, dvec3(0.0));
  for (size_t i = 0; i < out.mean.pixels.size(); ++i) {
    dvec3 sum(0.0), squares(0.0);
    for (int k = 0; k < kRenders; ++k) {
      const dvec3& v = images[static_cast<size_t>(k)].pixels[i];
      sum += v;
      squares += v * v;
      image_means[static_cast<size_t>(k)] += v / static_cast<double>(out.mean.pixels.size());
    }
    out.mean.pixels[i] = sum / n;
    out.variance_of_mean.pixels[i] = (squares - sum * sum / n) / (n - 1.0) / n;
  }
  dvec3 sum(0.0), squares(0.0);
  for (const dvec3& m : image_means) {
    sum += m;
    squares += m * m;
  }
  out.image_mean = sum / n;
  out.image_mean_variance = (squares - sum * sum / n) / (n - 1.0) / n;
  return out;
}

// The per-pixel Z-test (common/film_z_test.h) of our film against Mitsuba's renders.
FilmZTest per_pixel_z_test(const Film& film, const IndependentRenders& mitsuba) {
  return film_z_test(
      film,
      [&](int x, int y, dvec3& expected, dvec3& variance) {
        expected = mitsuba.mean.at(x, y);
        variance = mitsuba.variance_of_mean.at(x, y);
      },
      0.01, 1e-4);
}

// z of the difference of the image means, per channel: our film's image mean has the
// variance Σ var(pixel mean) / N² (pixels are independent).
dvec3 image_mean_z(const Film& film, const IndependentRenders& mitsuba) {
  dvec3 mean(0.0), variance(0.0);
  const double pixels = static_cast<double>(film.pixel_count());
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) {
      mean += film.mean(x, y) / pixels;
      variance += film.variance_of_mean(x, y) / (pixels * pixels);
    }
  return (mean - mitsuba.image_mean) / glm::sqrt(variance + mitsuba.image_mean_variance);
}

TEST(MitsubaPeer, PathTracerAgreesWithMitsubaOnTheCornellBox) {
  // Two tests. The per-pixel Z-test (family-wise α = 0.01 over 3072 pixel × channel tests,
  // Mitsuba's variance from its 12 renders) finds local disagreement: measured, all pass
  // (worst |z| 3.2); with our render at max_bounces 1 (no indirect light) 17% pass. The image
  // mean, whose standard error is about 0.15% here, finds a global disagreement: |z| < 4.5
  // per channel (measured 1.6-1.7). A light 2% brighter in our render than in Mitsuba's must
  // fail it, and does, with z = 10.5-12.6, while the per-pixel test, with per-pixel standard
  // errors of a few percent, would let it pass: that is why both are here.
  const testing::TempDir dir("test_mitsuba_peer");
  Scene scene = load_scene_for_render(std::string(GIBENCH_SCENES_DIR) + "/cornell-box.json",
                                      std::make_pair(32, 32));
  const IndependentRenders mitsuba = mitsuba_renders(scene, dir);

  const Film ours = testing::render(scene, "path", kOurSpp, 7);
  const FilmZTest z = per_pixel_z_test(ours, mitsuba);
  EXPECT_GT(z.pass_fraction(), 0.998) << "worst |z| " << z.worst_z;
  const dvec3 mean_z = image_mean_z(ours, mitsuba);
  for (int c = 0; c < 3; ++c) EXPECT_LT(std::fabs(mean_z[c]), 4.5) << "channel " << c;
  std::cout << "per-pixel pass fraction " << z.pass_fraction() << ", worst |z| " << z.worst_z
            << "; image mean z " << mean_z.r << " " << mean_z.g << " " << mean_z.b << "\n";

  // Without indirect light the pixels disagree: the per-pixel test must see that.
  const Film direct_only = testing::render(scene, "path", kOurSpp / 8, 7, {{"max_bounces", "1"}});
  const FilmZTest direct_z = per_pixel_z_test(direct_only, mitsuba);
  std::cout << "direct light only: per-pixel pass fraction " << direct_z.pass_fraction() << "\n";
  EXPECT_LT(direct_z.pass_fraction(), 0.5) << "missing indirect light went unnoticed";

  for (Shape& shape : scene.shapes) shape.emission *= 1.02f;
  const dvec3 brighter_z = image_mean_z(testing::render(scene, "path", kOurSpp, 7), mitsuba);
  std::cout << "2% brighter: image mean z " << brighter_z.r << " " << brighter_z.g << " "
            << brighter_z.b << "\n";
  for (int c = 0; c < 3; ++c)
    EXPECT_GT(std::fabs(brighter_z[c]), 4.5) << "a 2% brighter light went unnoticed, channel " << c;
}

}  // namespace
}  // namespace gibench
