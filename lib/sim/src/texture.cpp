#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstddef>
#include <cstring>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include <opencv2/imgproc.hpp>

#include "es/sim/scene.hpp"

namespace es::sim {
namespace {

static_assert(offsetof(Texture::Mip, max_y) == offsetof(Texture::Mip, max_x) + sizeof(float) &&
                  offsetof(Texture::Mip, last_y0) == offsetof(Texture::Mip, last_x0) + sizeof(int),
              "sample() reads (max_x, max_y) and (last_x0, last_y0) in pairs");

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
  float level = smooth_log2(static_cast<float>(std::max(footprint_m / texel_m, 1e-6)));
  level = std::clamp(level, 0.0f, top_f);
  const int k = std::min(static_cast<int>(level), last_k);
  const float blend = top == 0 ? 0.0f : level - static_cast<float>(k);
  const Mip& mip = mips[static_cast<std::size_t>(k)];
  // cv::pyrDown centres texel i of level k on texel 2^k i of level 0 (integer-centred), so a
  // point at level-0 coordinate c = u / texel - 0.5 lies at c / 2^k on level k.
  const float x0 = static_cast<float>(u) * mip.inverse_texel - mip.half, y0 = static_cast<float>(v) * mip.inverse_texel - mip.half;
  if (blend <= 0.0f) return bilinear(mip, x0, y0);
  const Mip& next = mips[static_cast<std::size_t>(k + 1)];
#ifdef __SSE2__
  // Both levels' bilinear at once, lanes (x_k, y_k, x_k+1, y_k+1): the same float operations as
  // bilinear() lane by lane, so the same bits. Levels on either side of a blend are >= 4 texels
  // wide and high (make_texture), so a texel's right neighbour is the next float.
  // (__m64 and __m128i may alias floats and ints: a Mip's (max_x, max_y) and (last_x0, last_y0)
  // are read in pairs.)
  const __m128 xy = _mm_unpacklo_ps(_mm_set_ss(x0), _mm_set_ss(y0));
  __m128 at = _mm_mul_ps(_mm_movelh_ps(xy, xy), _mm_set_ps(0.5f, 0.5f, 1.0f, 1.0f));  // x * 1 is x
  at = _mm_max_ps(_mm_setzero_ps(), at);  // 0 > x ? 0 : x
  const __m128 max = _mm_loadh_pi(_mm_loadl_pi(_mm_setzero_ps(), reinterpret_cast<const __m64*>(&mip.max_x)),
                                  reinterpret_cast<const __m64*>(&next.max_x));
  at = _mm_min_ps(max, at);  // max < x ? max : x
  __m128i cell = _mm_cvttps_epi32(at);
  const __m128i last = _mm_unpacklo_epi64(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(&mip.last_x0)),
                                          _mm_loadl_epi64(reinterpret_cast<const __m128i*>(&next.last_x0)));
  const __m128i over = _mm_cmpgt_epi32(cell, last);
  cell = _mm_or_si128(_mm_and_si128(over, last), _mm_andnot_si128(over, cell));  // min(cell, last)
  const __m128 f = _mm_sub_ps(at, _mm_cvtepi32_ps(cell));                         // (fx, fy) per level
  const int cx0 = _mm_cvtsi128_si32(cell), cy0 = _mm_cvtsi128_si32(_mm_shuffle_epi32(cell, 1));
  const int cx1 = _mm_cvtsi128_si32(_mm_shuffle_epi32(cell, 2)), cy1 = _mm_cvtsi128_si32(_mm_shuffle_epi32(cell, 3));
  const float* r0 = mip.data + static_cast<std::ptrdiff_t>(cy0) * mip.row + cx0;
  const float* s0 = next.data + static_cast<std::ptrdiff_t>(cy1) * next.row + cx1;
  // (r0[0], r0[1], r1[0], r1[1]) per level, r1 the row below.
  auto quad = [](const float* r, std::ptrdiff_t row) {
    return _mm_loadh_pi(_mm_loadl_pi(_mm_setzero_ps(), reinterpret_cast<const __m64*>(r)), reinterpret_cast<const __m64*>(r + row));
  };
  const __m128 quad0 = quad(r0, mip.row), quad1 = quad(s0, next.row);
  const __m128 left = _mm_shuffle_ps(quad0, quad1, _MM_SHUFFLE(2, 0, 2, 0));   // r0[0], r1[0] per level
  const __m128 right = _mm_shuffle_ps(quad0, quad1, _MM_SHUFFLE(3, 1, 3, 1));  // r0[1], r1[1]
  const __m128 fx = _mm_shuffle_ps(f, f, _MM_SHUFFLE(2, 2, 0, 0));
  const __m128 rows = _mm_add_ps(left, _mm_mul_ps(fx, _mm_sub_ps(right, left)));  // top, bottom per level
  const __m128 upper = _mm_shuffle_ps(rows, rows, _MM_SHUFFLE(2, 0, 2, 0));
  const __m128 lower = _mm_shuffle_ps(rows, rows, _MM_SHUFFLE(3, 1, 3, 1));
  const __m128 fy = _mm_shuffle_ps(f, f, _MM_SHUFFLE(3, 1, 3, 1));
  const __m128 ab = _mm_add_ps(upper, _mm_mul_ps(fy, _mm_sub_ps(lower, upper)));
  const float a = _mm_cvtss_f32(ab), b = _mm_cvtss_f32(_mm_shuffle_ps(ab, ab, _MM_SHUFFLE(1, 1, 1, 1)));
#else
  const float a = bilinear(mip, x0, y0), b = bilinear(next, x0 * 0.5f, y0 * 0.5f);
#endif
  return a + blend * (b - a);
}

Texture make_texture(cv::Mat1f level0, double texel_m) {
  Texture texture;
  texture.texel_m = texel_m;
  texture.levels.push_back(level0);
  // Every level but a lone level 0 is >= 4 texels wide and high (halving levels of >= 8), which
  // sample() relies on where it blends two levels.
  while (texture.levels.back().cols >= 8 && texture.levels.back().rows >= 8) {
    cv::Mat1f next;
    cv::pyrDown(texture.levels.back(), next);
    texture.levels.push_back(next);
  }
  for (std::size_t k = 0; k < texture.levels.size(); ++k) {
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
    mip.inverse_texel = static_cast<float>(1.0 / (texel_m * std::ldexp(1.0, static_cast<int>(k))));
    mip.half = std::ldexp(0.5f, -static_cast<int>(k));  // exact
    texture.mips.push_back(mip);
  }
  texture.top = static_cast<int>(texture.levels.size()) - 1;
  texture.last_k = std::max(texture.top - 1, 0);
  texture.top_f = static_cast<float>(texture.top);
  return texture;
}

}  // namespace es::sim
