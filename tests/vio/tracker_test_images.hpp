#pragma once
// Images whose motion is known exactly, for the front end's tests: an analytic texture (a sum of
// sinusoids) sampled at shifted positions, so every true displacement is known to float precision.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <opencv2/core.hpp>

#include "es/core/camera.hpp"
#include "es/core/types.hpp"

namespace es::vio::test {

inline es::PinholeRadtan test_camera(bool distorted = false) {
  es::PinholeRadtan camera;
  camera.fx = 200;
  camera.fy = 198;
  camera.cx = 121.5;
  camera.cy = 88.25;
  if (distorted) {
    camera.k1 = -0.35;
    camera.k2 = 0.15;
    camera.p1 = 1e-3;
    camera.p2 = -5e-4;
  }
  return camera;
}

struct Wave {
  double kx, ky, phase, amplitude;
};

/// A smooth, corner-rich texture that can be evaluated anywhere.
class Texture {
 public:
  explicit Texture(std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> angle(0, 2 * M_PI), wavelength(7, 30), amplitude(0.5, 1.0);
    for (int i = 0; i < 24; ++i) {
      const double a = angle(rng), k = 2 * M_PI / wavelength(rng);
      waves_.push_back({k * std::cos(a), k * std::sin(a), angle(rng), amplitude(rng)});
    }
  }
  double operator()(double x, double y) const {
    double sum = 0, norm = 0;
    for (const Wave& w : waves_) {
      sum += w.amplitude * std::sin(w.kx * x + w.ky * y + w.phase);
      norm += w.amplitude;
    }
    return 128 + 110 * sum / norm * 2.5;
  }

 private:
  std::vector<Wave> waves_;
};

inline unsigned char to_byte(double v) { return static_cast<unsigned char>(std::clamp(std::lround(v), 0L, 255L)); }

/// The texture translated by `shift` px: pixel (x, y) shows texture(x - shift).
inline cv::Mat shifted(const Texture& texture, cv::Point2d shift, int width = 240, int height = 180) {
  cv::Mat image(height, width, CV_8UC1);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) image.at<unsigned char>(y, x) = to_byte(texture(x - shift.x, y - shift.y));
  return image;
}

inline es::Nanoseconds frame_time(int i) { return 1'000'000'000 + static_cast<es::Nanoseconds>(i) * 33'333'333; }

}  // namespace es::vio::test
