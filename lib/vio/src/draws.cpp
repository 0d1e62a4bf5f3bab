#include "es/vio/draws.hpp"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "es/vio/run.hpp"

namespace es::vio {

std::vector<double> draw_fractions(std::size_t draws, std::uint64_t seed) {
  std::vector<double> fractions;
  if (seed == 0) {
    for (std::size_t k = 0; k < draws; ++k) fractions.push_back(static_cast<double>(k) / static_cast<double>(draws));
    return fractions;
  }
  std::mt19937_64 random(seed);
  // 53 random bits: uniform in [0, 1) and the same on every platform (unlike uniform_real_distribution).
  for (std::size_t k = 0; k < draws; ++k) fractions.push_back(static_cast<double>(random() >> 11) * 0x1.0p-53);
  return fractions;
}

Nanoseconds draw_offset_ns(double fraction, double frame_rate_hz) {
  return static_cast<Nanoseconds>(std::floor(fraction * 1e9 / frame_rate_hz));
}

void set_draw(RunOptions& options, std::size_t index, std::size_t draws, std::uint64_t seed, double frame_rate_hz) {
  if (index >= draws)
    throw std::invalid_argument("draw " + std::to_string(index) + " of " + std::to_string(draws) +
                                ": the index must be below the number of draws");
  options.frame_clock_offset = draw_offset_ns(draw_fractions(draws, seed)[index], frame_rate_hz);
  options.first_image = index;
}

}  // namespace es::vio
