#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include <opencv2/core.hpp>

#include "es/sim/scene.hpp"

namespace {

// A seeded random log-intensity image.
cv::Mat1f random_image(int cols, int rows, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  cv::Mat1f image(rows, cols);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) image(y, x) = normal(rng);
  return image;
}

// The mip level in double: log2 with its mantissa taken linearly (x = (1 + f) 2^e -> e + f).
double level_of(double x) {
  int e = 0;
  const double m = std::frexp(x, &e);  // x = m 2^e, m in [0.5, 1)
  return (e - 1) + (2 * m - 1);
}

// Bilinear in double on a cv::Mat, clamped at the borders.
double bilinear_double(const cv::Mat1f& image, double x, double y) {
  x = std::clamp(x, 0.0, image.cols - 1.0);
  y = std::clamp(y, 0.0, image.rows - 1.0);
  const int x0 = std::min(static_cast<int>(std::floor(x)), std::max(image.cols - 2, 0));
  const int y0 = std::min(static_cast<int>(std::floor(y)), std::max(image.rows - 2, 0));
  const int x1 = std::min(x0 + 1, image.cols - 1), y1 = std::min(y0 + 1, image.rows - 1);
  const double fx = x - x0, fy = y - y0;
  return (1 - fy) * ((1 - fx) * image(y0, x0) + fx * image(y0, x1)) + fy * ((1 - fx) * image(y1, x0) + fx * image(y1, x1));
}

// What Texture::sample computed before it read its precomputed Mips (the cv::Mat fields read per
// call): the bytes of every render are kept by keeping this, bit for bit.
float bilinear_mat(const cv::Mat1f& image, float x, float y) {
  const int w = image.cols, h = image.rows;
  x = std::clamp(x, 0.0f, static_cast<float>(w - 1));
  y = std::clamp(y, 0.0f, static_cast<float>(h - 1));
  const int x0 = std::min(static_cast<int>(x), w - 2 < 0 ? 0 : w - 2);
  const int y0 = std::min(static_cast<int>(y), h - 2 < 0 ? 0 : h - 2);
  const int x1 = std::min(x0 + 1, w - 1), y1 = std::min(y0 + 1, h - 1);
  const float fx = x - static_cast<float>(x0), fy = y - static_cast<float>(y0);
  const float* r0 = image.ptr<float>(y0);
  const float* r1 = image.ptr<float>(y1);
  const float top = r0[x0] + fx * (r0[x1] - r0[x0]);
  const float bottom = r1[x0] + fx * (r1[x1] - r1[x0]);
  return top + fy * (bottom - top);
}

float sample_mat(const es::sim::Texture& texture, double u, double v, double footprint_m) {
  const int top = static_cast<int>(texture.levels.size()) - 1;
  // The level: x = (1 + f) 2^e -> e + f in float (frexpf's m in [0.5, 1) is (1 + f) / 2).
  int e = 0;
  const float m = std::frexp(static_cast<float>(std::max(footprint_m / texture.texel_m, 1e-6)), &e);
  float level = static_cast<float>(e - 1) + 2.0f * m - 1.0f;
  level = std::clamp(level, 0.0f, static_cast<float>(top));
  const int k = std::min(static_cast<int>(level), std::max(top - 1, 0));
  const float blend = top == 0 ? 0.0f : level - static_cast<float>(k);
  const float scale0 = static_cast<float>(1.0 / (texture.texel_m * std::ldexp(1.0, k)));
  const float half = std::ldexp(0.5f, -k);
  const float x0 = static_cast<float>(u) * scale0 - half, y0 = static_cast<float>(v) * scale0 - half;
  const float a = bilinear_mat(texture.levels[static_cast<std::size_t>(k)], x0, y0);
  if (blend <= 0.0f) return a;
  const float x1 = (static_cast<float>(u) * scale0 - half) * 0.5f, y1 = (static_cast<float>(v) * scale0 - half) * 0.5f;
  const float b = bilinear_mat(texture.levels[static_cast<std::size_t>(k + 1)], x1, y1);
  return a + blend * (b - a);
}

}  // namespace

TEST(Texture, SamplingIsTrilinearOverThePyramid) {
  const double texel = 0.002;
  const es::sim::Texture texture = es::sim::make_texture(random_image(96, 61, 3), texel);
  ASSERT_GE(texture.levels.size(), 4u);
  const int top = static_cast<int>(texture.levels.size()) - 1;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u_of(-0.02, 96 * texel + 0.02), v_of(-0.02, 61 * texel + 0.02), log_footprint(-10, -2);
  for (int i = 0; i < 20000; ++i) {
    const double u = u_of(rng), v = v_of(rng), footprint = std::exp(log_footprint(rng));
    const double level = std::clamp(level_of(std::max(footprint / texel, 1e-6)), 0.0, static_cast<double>(top));
    const int k = std::min(static_cast<int>(level), top - 1);
    const double blend = level - k;
    // Level k's texel i sits at level-0 coordinate 2^k i (cv::pyrDown), level 0's at u / texel - 0.5.
    auto at = [&](int j) {
      const double scale = std::ldexp(1.0, -j);
      return bilinear_double(texture.levels[static_cast<std::size_t>(j)], (u / texel - 0.5) * scale, (v / texel - 0.5) * scale);
    };
    const double expected = (1 - blend) * at(k) + (blend > 0 ? blend * at(k + 1) : 0.0);
    ASSERT_NEAR(texture.sample(u, v, footprint), expected, 2e-4) << "u " << u << " v " << v << " footprint " << footprint;
  }
}

TEST(Texture, SamplingKeepsItsBitsOnEveryLevelAndBorder) {
  // Odd sizes, one two texels wide, and points outside the rectangle (clamped).
  for (const cv::Size size : {cv::Size(96, 61), cv::Size(2, 9), cv::Size(37, 23), cv::Size(64, 64), cv::Size(9, 2)}) {
    const double texel = 0.003;
    const es::sim::Texture texture = es::sim::make_texture(random_image(size.width, size.height, 11), texel);
    std::mt19937_64 rng(13);
    std::uniform_real_distribution<double> u_of(-0.05, size.width * texel + 0.05), v_of(-0.05, size.height * texel + 0.05),
        log_footprint(-14, 1);
    for (int i = 0; i < 20000; ++i) {
      const double u = u_of(rng), v = v_of(rng), footprint = std::exp(log_footprint(rng));
      const float got = texture.sample(u, v, footprint), expected = sample_mat(texture, u, v, footprint);
      ASSERT_EQ(std::memcmp(&got, &expected, sizeof got), 0) << size << " u " << u << " v " << v << " footprint " << footprint;
    }
    // Integer levels (no blend) and the clamped ends of the pyramid.
    for (int k = -2; k <= static_cast<int>(texture.levels.size()) + 1; ++k) {
      const double footprint = texel * std::ldexp(1.0, k);
      const float got = texture.sample(0.01, 0.004, footprint), expected = sample_mat(texture, 0.01, 0.004, footprint);
      ASSERT_EQ(std::memcmp(&got, &expected, sizeof got), 0) << size << " level " << k;
    }
  }
}
