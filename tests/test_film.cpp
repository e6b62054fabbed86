#include <gtest/gtest.h>

#include <random>

#include "common/film.h"
#include "common/image_io.h"

namespace gibench {
namespace {

TEST(Film, MeanAndUnbiasedVariance) {
  Film film(2, 1);
  for (float v : {1.0f, 2.0f, 3.0f, 4.0f}) film.add_sample(1, 0, Color(v, 2.0f * v, 0.0f));
  EXPECT_DOUBLE_EQ(film.mean(1, 0).x, 2.5);
  EXPECT_DOUBLE_EQ(film.mean(1, 0).y, 5.0);
  // s² of {1,2,3,4} = 5/3; of the mean: 5/12.
  EXPECT_DOUBLE_EQ(film.sample_variance(1, 0).x, 5.0 / 3.0);
  EXPECT_DOUBLE_EQ(film.variance_of_mean(1, 0).x, 5.0 / 12.0);
  EXPECT_DOUBLE_EQ(film.sample_variance(1, 0).y, 4.0 * 5.0 / 3.0);
  EXPECT_EQ(film.mean(0, 0), dvec3(0.0));
  EXPECT_EQ(film.total_samples(), 4u);
}

TEST(Film, NonFiniteSamplesAreCountedNotAveraged) {
  Film film(1, 1);
  film.add_sample(0, 0, Color(1.0f));
  film.add_sample(0, 0, Color(std::numeric_limits<float>::quiet_NaN(), 0.0f, 0.0f));
  film.add_sample(0, 0, Color(0.0f, kInfinity, 0.0f));
  film.add_sample(0, 0, Color(3.0f));
  EXPECT_EQ(film.total_nonfinite_samples(), 2u);
  EXPECT_EQ(film.total_samples(), 2u);
  EXPECT_DOUBLE_EQ(film.mean(0, 0).x, 2.0);
}

TEST(Film, DoubleAccumulationBeatsFloatSummation) {
  // docs/testing.md, "Accumulation in double": sum 16M values of exp(U(−5, 20)); the film's double
  // sum must be far more accurate than naive float summation. Reference: Kahan-compensated long
  // double.
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<float> u(-5.0f, 20.0f);
  Film film(1, 1);
  float naive = 0.0f;
  long double reference = 0.0L, compensation = 0.0L;
  const int n = 1 << 24;
  for (int i = 0; i < n; ++i) {
    const float v = std::exp(u(rng));
    film.add_sample(0, 0, Color(v, 0.0f, 0.0f));
    naive += v;
    const long double y = static_cast<long double>(v) - compensation;
    const long double t = reference + y;
    compensation = (t - reference) - y;
    reference = t;
  }
  const double film_error =
      std::fabs(static_cast<long double>(film.pixel(0, 0).sum[0]) - reference) / reference;
  const double naive_error = std::fabs(static_cast<long double>(naive) - reference) / reference;
  EXPECT_LT(film_error, 1e-9);
  EXPECT_GT(naive_error, 1000.0 * film_error);
}

TEST(ImageIo, ExrRoundTripWithVarianceAndPng) {
  Film film(3, 2);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 3; ++x) {
      film.add_sample(x, y, Color(0.1f * x, 0.2f * y, 3.0f));
      film.add_sample(x, y, Color(0.3f * x, 0.2f * y, 5.0f));
    }
  const auto folder = std::filesystem::temp_directory_path() / "gibench_test_image_io";
  std::filesystem::remove_all(folder);
  write_exr(folder / "image.exr", film, ExrOptions{true});
  write_png(folder / "image.png", film, 0.0f);
  const FloatImage exr = read_image(folder / "image.exr");
  ASSERT_EQ(exr.width, 3);
  ASSERT_EQ(exr.height, 2);
  ASSERT_EQ(exr.channel_names.size(), 6u);
  // Pixel (2, 1): mean (0.4, 0.2, 4), variance of the mean of blue: s² = 2, /2 = 1.
  const float* p = &exr.pixels[(1 * 3 + 2) * 6];
  EXPECT_FLOAT_EQ(p[0], 0.4f);
  EXPECT_FLOAT_EQ(p[1], 0.2f);
  EXPECT_FLOAT_EQ(p[2], 4.0f);
  size_t blue_variance = 0;
  for (size_t c = 0; c < exr.channel_names.size(); ++c)
    if (exr.channel_names[c] == "variance.B") blue_variance = c;
  EXPECT_FLOAT_EQ(p[blue_variance], 1.0f);
  const FloatImage png = read_image(folder / "image.png");
  EXPECT_EQ(png.width, 3);
  // Nothing but the two images is left behind (no temporary files).
  size_t files = 0;
  for (const auto& item : std::filesystem::directory_iterator(folder)) {
    (void)item;
    ++files;
  }
  EXPECT_EQ(files, 2u);
  std::filesystem::remove_all(folder);
}

TEST(ImageIo, SrgbTransferFunction) {
  EXPECT_FLOAT_EQ(linear_to_srgb(0.0f), 0.0f);
  EXPECT_FLOAT_EQ(linear_to_srgb(1.0f), 1.0f);
  EXPECT_NEAR(linear_to_srgb(0.18f), 0.4613f, 1e-3f);
  EXPECT_FLOAT_EQ(linear_to_srgb(0.002f), 12.92f * 0.002f);
  EXPECT_FLOAT_EQ(linear_to_srgb(std::numeric_limits<float>::quiet_NaN()), 0.0f);
}

}  // namespace
}  // namespace gibench
