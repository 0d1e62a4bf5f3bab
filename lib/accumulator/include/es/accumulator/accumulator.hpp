#pragma once
// The potential surface: one value per pixel, starting at neutral. Each event adds its (signed)
// contribution at its pixel, clamped to [min, max]; linear and exponential decay pull each pixel
// toward neutral with the time elapsed since it last changed (per pixel, lazily, so the result does
// not depend on when frames are taken). The 8-bit image is round(255 (p - min) / (max - min)).
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "es/accumulator/settings.hpp"
#include "es/core/types.hpp"

namespace es::accumulator {

class Accumulator {
 public:
  /// `settings` must be valid (settings_from_yaml checks them). width, height > 0.
  Accumulator(const AccumulatorSettings& settings, int width, int height);

  /// Every pixel back to neutral (what step decay does before each frame).
  void reset();
  /// Adds events [begin, end) in order. Their x, y must lie inside the sensor (FrameGenerator checks).
  void accumulate(const Event* begin, const Event* end);
  /// Decays every pixel to time t (linear and exponential; no-op otherwise).
  void decay_to(Nanoseconds t);
  /// Writes the 8-bit image (CV_8UC1, height x width) into `out`, allocating it if needed.
  void render(cv::Mat& out) const;
  /// The potential at a pixel, as the float surface holds it.
  float potential(int x, int y) const;

  int width() const { return width_; }
  int height() const { return height_; }

 private:
  void decay_pixel(std::size_t index, Nanoseconds t);

  AccumulatorSettings settings_;
  int width_, height_;
  float min_, max_, neutral_;
  float contribution_[2];  ///< by polarity (0 OFF, 1 ON), signed for keep
  float to_byte_scale_;
  double linear_rate_per_ns_;   ///< linear decay: potential units per ns
  double inverse_tau_per_ns_;   ///< exponential decay: 1 / (time constant in ns)

  // Step decay with rectified polarity only ever adds +c from neutral, so a pixel's potential is a
  // function of its event count: counting is the fast inner loop, and a table built by the same
  // float add-and-clamp as the general path maps counts to potentials and bytes, bit for bit.
  bool counting_ = false;
  std::vector<std::uint32_t> counts_;
  std::vector<float> count_potential_;
  std::vector<std::uint8_t> count_byte_;

  std::vector<float> potentials_;
  std::vector<Nanoseconds> last_update_;  ///< per pixel, for linear and exponential decay
};

}  // namespace es::accumulator
