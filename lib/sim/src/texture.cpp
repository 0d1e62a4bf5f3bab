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

// Bilinear at level coordinates (x, y), clamped at the borders.
inline float bilinear(const Texture::Mip& mip, float x, float y) {
  x = std::clamp(x, 0.0f, mip.max_x);
  y = std::clamp(y, 0.0f, mip.max_y);
  const int x0 = std::min(static_cast<int>(x), mip.last_x0);
  const int y0 = std::min(static_cast<int>(y), mip.last_y0);
  const float fx = x - static_cast<float>(x0), fy = y - static_cast<float>(y0);
  const float* r0 = mip.data + static_cast<std::ptrdiff_t>(y0) * mip.row + x0;
  const float* r1 = r0 + mip.next_y;
  const float top = r0[0] + fx * (r0[mip.next_x] - r0[0]);
  const float bottom = r1[0] + fx * (r1[mip.next_x] - r1[0]);
  return top + fy * (bottom - top);
}

}  // namespace

float Texture::sample(double u, double v, double footprint_m) const {
  const int top = static_cast<int>(mips.size()) - 1;
  float level = smooth_log2(static_cast<float>(std::max(footprint_m / texel_m, 1e-6)));
  level = std::clamp(level, 0.0f, static_cast<float>(top));
  const int k = std::min(static_cast<int>(level), std::max(top - 1, 0));
  const float blend = top == 0 ? 0.0f : level - static_cast<float>(k);
  const Mip& mip = mips[static_cast<std::size_t>(k)];
  // cv::pyrDown centres texel i of level k on texel 2^k i of level 0 (integer-centred), so a
  // point at level-0 coordinate c = u / texel - 0.5 lies at c / 2^k on level k.
  const float x0 = static_cast<float>(u) * mip.inverse_texel - mip.half, y0 = static_cast<float>(v) * mip.inverse_texel - mip.half;
  const float a = bilinear(mip, x0, y0);
  if (blend <= 0.0f) return a;
  const float b = bilinear(mips[static_cast<std::size_t>(k + 1)], x0 * 0.5f, y0 * 0.5f);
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
    const cv::Mat1f& level = texture.levels[k];
    Texture::Mip mip{};
    mip.data = level.ptr<float>(0);
    mip.row = static_cast<std::ptrdiff_t>(level.step1());
    mip.max_x = static_cast<float>(level.cols - 1);
    mip.max_y = static_cast<float>(level.rows - 1);
    mip.last_x0 = std::max(level.cols - 2, 0);
    mip.last_y0 = std::max(level.rows - 2, 0);
    mip.next_x = level.cols >= 2 ? 1 : 0;
    mip.next_y = level.rows >= 2 ? mip.row : 0;
    mip.inverse_texel = texture.inverse_texel.back();
    mip.half = std::ldexp(0.5f, -static_cast<int>(k));  // exact
    texture.mips.push_back(mip);
  }
  return texture;
}

}  // namespace es::sim
