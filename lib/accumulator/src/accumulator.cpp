#include "es/accumulator/accumulator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace es::accumulator {
namespace {

// Count tables longer than this (tiny contributions) are not worth it; the float path takes over.
constexpr std::size_t kMaxCountTable = 1u << 16;

// min/max rather than branches: with signed contributions the clamp direction is unpredictable.
inline float clamp_potential(float v, float lo, float hi) { return std::min(std::max(v, lo), hi); }

inline std::uint8_t potential_to_byte(float p, float lo, float scale) {
  // p is clamped to [lo, hi], so the value lies in [0, 255.5): truncation of +0.5 rounds half up.
  return static_cast<std::uint8_t>((p - lo) * scale + 0.5f);
}

}  // namespace

Accumulator::Accumulator(const AccumulatorSettings& settings, int width, int height)
    : settings_(settings), width_(width), height_(height) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("Accumulator: width and height must be > 0");
  min_ = static_cast<float>(settings.min_potential);
  max_ = static_cast<float>(settings.max_potential);
  neutral_ = static_cast<float>(settings.neutral_potential);
  const float c = static_cast<float>(settings.event_contribution);
  contribution_[1] = c;
  contribution_[0] = settings.polarity == PolarityMode::keep ? -c : c;
  to_byte_scale_ = 255.0f / (max_ - min_);
  const double reach = std::max(settings.max_potential - settings.neutral_potential,
                                settings.neutral_potential - settings.min_potential);
  linear_rate_per_ns_ = reach / (settings.decay_param * 1e9);
  inverse_tau_per_ns_ = 1.0 / (settings.decay_param * 1e9);

  const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  if (settings.decay_function == DecayFunction::step && settings.polarity == PolarityMode::rectify) {
    std::vector<float> table{neutral_};
    for (;;) {
      const float next = clamp_potential(table.back() + c, min_, max_);
      if (next == table.back() || table.size() >= kMaxCountTable) break;
      table.push_back(next);
    }
    // Stopped because the value no longer changes: counts beyond the table saturate at its end.
    if (table.size() < kMaxCountTable) {
      counting_ = true;
      count_potential_ = table;
      for (float p : table) count_byte_.push_back(potential_to_byte(p, min_, to_byte_scale_));
      counts_.assign(pixels, 0);
    }
  }
  potentials_.assign(pixels, neutral_);
  if (settings.decay_function == DecayFunction::linear || settings.decay_function == DecayFunction::exponential) {
    last_update_.assign(pixels, 0);
  }
}

void Accumulator::reset() {
  if (counting_) {
    std::fill(counts_.begin(), counts_.end(), 0u);
  } else {
    std::fill(potentials_.begin(), potentials_.end(), neutral_);
  }
}

void Accumulator::decay_pixel(std::size_t i, Nanoseconds t) {
  const Nanoseconds dt = t - last_update_[i];
  if (dt <= 0) return;  // an event older than the pixel's state adds without decay
  last_update_[i] = t;
  const float p = potentials_[i];
  if (settings_.decay_function == DecayFunction::linear) {
    const float step = static_cast<float>(linear_rate_per_ns_ * static_cast<double>(dt));
    potentials_[i] = p > neutral_ ? std::max(neutral_, p - step) : std::min(neutral_, p + step);
  } else {
    const double factor = std::exp(-static_cast<double>(dt) * inverse_tau_per_ns_);
    potentials_[i] = static_cast<float>(neutral_ + (p - neutral_) * factor);
  }
}

void Accumulator::accumulate(const Event* begin, const Event* end) {
  const std::size_t w = static_cast<std::size_t>(width_);
  if (counting_) {
    std::uint32_t* counts = counts_.data();
    for (const Event* e = begin; e != end; ++e) ++counts[e->y * w + e->x];
    return;
  }
  float* p = potentials_.data();
  const float lo = min_, hi = max_;
  const float c[2] = {contribution_[0], contribution_[1]};
  if (last_update_.empty()) {
    for (const Event* e = begin; e != end; ++e) {
      const std::size_t i = e->y * w + e->x;
      p[i] = clamp_potential(p[i] + c[e->polarity != 0], lo, hi);
    }
    return;
  }
  for (const Event* e = begin; e != end; ++e) {
    const std::size_t i = e->y * w + e->x;
    decay_pixel(i, e->t);
    p[i] = clamp_potential(p[i] + c[e->polarity != 0], lo, hi);
  }
}

void Accumulator::decay_to(Nanoseconds t) {
  if (last_update_.empty()) return;
  for (std::size_t i = 0; i < potentials_.size(); ++i) decay_pixel(i, t);
}

void Accumulator::render(cv::Mat& out) const {
  out.create(height_, width_, CV_8UC1);
  std::uint8_t* dst = out.ptr<std::uint8_t>(0);  // create() makes a continuous matrix
  const std::size_t n = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  if (counting_) {
    const std::size_t last = count_byte_.size() - 1;
    const std::uint8_t* table = count_byte_.data();
    for (std::size_t i = 0; i < n; ++i) dst[i] = table[std::min<std::size_t>(counts_[i], last)];
    return;
  }
  const float lo = min_, scale = to_byte_scale_;
  for (std::size_t i = 0; i < n; ++i) dst[i] = potential_to_byte(potentials_[i], lo, scale);
}

float Accumulator::potential(int x, int y) const {
  const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x);
  if (counting_) return count_potential_[std::min<std::size_t>(counts_[i], count_potential_.size() - 1)];
  return potentials_[i];
}

}  // namespace es::accumulator
