#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include <opencv2/imgproc.hpp>

#include "es/sim/scene.hpp"

namespace es::sim {
namespace {

// log2 with a piecewise-linear mantissa: continuous and monotone, which is all the mip level
// needs (a jump in the level would flicker into spurious events).
inline float smooth_log2(float x) {
  // x = (1 + f) 2^e read from the IEEE-754 bits; log2 ~ e + f.
  std::uint32_t bits = 0;
  std::memcpy(&bits, &x, sizeof bits);
  const int exponent = static_cast<int>((bits >> 23) & 0xffu) - 127;
  bits = (bits & 0x007fffffu) | 0x3f800000u;
  float mantissa = 0;
  std::memcpy(&mantissa, &bits, sizeof mantissa);
  return static_cast<float>(exponent) + mantissa - 1.0f;
}

inline float bilinear(const cv::Mat1f& image, float x, float y) {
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

}  // namespace

float Texture::sample(double u, double v, double footprint_m) const {
  const int top = static_cast<int>(levels.size()) - 1;
  float level = smooth_log2(static_cast<float>(std::max(footprint_m / texel_m, 1e-6)));
  level = std::clamp(level, 0.0f, static_cast<float>(top));
  const int k = std::min(static_cast<int>(level), std::max(top - 1, 0));
  const float blend = top == 0 ? 0.0f : level - static_cast<float>(k);
  const float scale0 = inverse_texel[static_cast<std::size_t>(k)];
  // cv::pyrDown centres texel i of level k on texel 2^k i of level 0 (integer-centred), so a
  // point at level-0 coordinate c = u / texel - 0.5 lies at c / 2^k on level k.
  // 0.5 / 2^k, built from its exponent bits (exact, without a division).
  const std::uint32_t half_bits = static_cast<std::uint32_t>(126 - k) << 23;
  float half = 0;
  std::memcpy(&half, &half_bits, sizeof half);
  const float x0 = static_cast<float>(u) * scale0 - half, y0 = static_cast<float>(v) * scale0 - half;
  const float a = bilinear(levels[static_cast<std::size_t>(k)], x0, y0);
  if (blend <= 0.0f) return a;
  const float x1 = (static_cast<float>(u) * scale0 - half) * 0.5f, y1 = (static_cast<float>(v) * scale0 - half) * 0.5f;
  const float b = bilinear(levels[static_cast<std::size_t>(k + 1)], x1, y1);
  return a + blend * (b - a);
}

Texture make_texture(cv::Mat1f level0, double texel_m) {
  Texture texture;
  texture.texel_m = texel_m;
  texture.levels.push_back(level0);
  while (texture.levels.back().cols >= 8 && texture.levels.back().rows >= 8) {
    cv::Mat1f next;
    cv::pyrDown(texture.levels.back(), next);
    texture.levels.push_back(next);
  }
  for (std::size_t k = 0; k < texture.levels.size(); ++k) {
    texture.inverse_texel.push_back(static_cast<float>(1.0 / (texel_m * std::ldexp(1.0, static_cast<int>(k)))));
  }
  return texture;
}

}  // namespace es::sim
