#include "es/sim/event_simulator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace es::sim {

EventSimulator::EventSimulator(int width, int height, const EventSettings& settings, std::mt19937_64& rng)
    : width_(width), height_(height), settings_(settings), noise_rng_(rng()) {
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  on_.resize(n);
  off_.resize(n);
  std::normal_distribution<double> spread(0.0, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double a = settings.contrast_sigma > 0 ? spread(rng) : 0.0;
    const double b = settings.contrast_sigma > 0 ? spread(rng) : 0.0;
    on_[i] = std::max(0.01, settings.contrast_on + settings.contrast_sigma * a);
    off_[i] = std::max(0.01, settings.contrast_off + settings.contrast_sigma * b);
  }
  last_event_.assign(n, std::numeric_limits<Nanoseconds>::min() / 2);
  // Drawn after the thresholds, from a stream of their own, so that hot pixels leave the
  // thresholds and the background activity as they were.
  std::uniform_int_distribution<int> pixel(0, static_cast<int>(n) - 1);
  const int hot = std::min(settings.hot_pixels, static_cast<int>(n));
  while (static_cast<int>(hot_.size()) < hot) {
    const int i = pixel(rng);
    if (std::find(hot_.begin(), hot_.end(), i) == hot_.end()) hot_.push_back(i);
  }
  hot_rng_.seed(rng());
  // Drawn last, from a stream of their own, so that without a spread nothing else changes.
  if (settings.refractory_sigma > 0) {
    std::mt19937_64 refractory_rng(rng());
    std::normal_distribution<double> period(static_cast<double>(settings.refractory), static_cast<double>(settings.refractory_sigma));
    refractory_.resize(n);
    for (Nanoseconds& r : refractory_) r = std::max<Nanoseconds>(0, std::llround(period(refractory_rng)));
  }
}

void EventSimulator::reset(const std::vector<float>& log_image, Nanoseconds t) {
  previous_ = log_image;
  reference_.assign(log_image.begin(), log_image.end());
  t_previous_ = t;
  next_noise_s_ = to_seconds(t);
  if (settings_.noise_rate_hz > 0) {
    next_noise_s_ += std::exponential_distribution<double>(settings_.noise_rate_hz * width_ * height_)(noise_rng_);
  }
  next_hot_s_ = to_seconds(t);
  if (!hot_.empty() && settings_.hot_pixel_rate_hz > 0) {
    next_hot_s_ += std::exponential_distribution<double>(settings_.hot_pixel_rate_hz * static_cast<double>(hot_.size()))(hot_rng_);
  }
}

void EventSimulator::step_pixel(int x, int y, float value, Nanoseconds t_from, Nanoseconds t_to, Events& out) {
  const std::size_t i = static_cast<std::size_t>(y * width_ + x);
  const double from = previous_[i], to = value;
  previous_[i] = value;
  if (from == to) return;
  double& reference = reference_[i];
  const double slope = to - from;
  const double dt = static_cast<double>(t_to - t_from);
  // The intensity is linear in between, so all crossings of one step go one way.
  const bool up = to > reference;
  const double threshold = up ? on_[i] : off_[i];
  const double sign = up ? 1.0 : -1.0;
  while (sign * (to - reference) >= threshold) {
    reference += sign * threshold;
    const double fraction = std::clamp((reference - from) / slope, 0.0, 1.0);
    const Nanoseconds stamp = round_to_microsecond(t_from + static_cast<Nanoseconds>(std::llround(fraction * dt)));
    out.push_back({stamp, static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y), static_cast<std::uint8_t>(up ? 1 : 0)});
  }
}

void EventSimulator::step_region(int x0, int y0, int x1, int y1, const float* values, Nanoseconds t_from, Nanoseconds t_to,
                                 Events& out) {
  const int region_width = x1 - x0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) step_pixel(x, y, values[(y - y0) * region_width + (x - x0)], t_from, t_to, out);
}

void EventSimulator::add_noise(Nanoseconds t_to, Events& out) {
  const double end_s = to_seconds(t_to);
  auto emit = [&](double t_s, int i, std::mt19937_64& rng) {
    const auto polarity = static_cast<std::uint8_t>(rng() >> 63);
    out.push_back({round_to_microsecond(from_seconds(t_s)), static_cast<std::uint16_t>(i % width_), static_cast<std::uint16_t>(i / width_),
                   polarity});
  };
  if (settings_.noise_rate_hz > 0) {
    std::exponential_distribution<double> gap(settings_.noise_rate_hz * width_ * height_);
    std::uniform_int_distribution<int> pixel(0, width_ * height_ - 1);
    while (next_noise_s_ <= end_s) {
      emit(next_noise_s_, pixel(noise_rng_), noise_rng_);
      next_noise_s_ += gap(noise_rng_);
    }
  }
  // The hot pixels together are one Poisson process of rate count * rate, each event going to one
  // of them at random: the same as one process of `rate` per hot pixel.
  if (!hot_.empty() && settings_.hot_pixel_rate_hz > 0) {
    std::exponential_distribution<double> gap(settings_.hot_pixel_rate_hz * static_cast<double>(hot_.size()));
    std::uniform_int_distribution<std::size_t> which(0, hot_.size() - 1);
    while (next_hot_s_ <= end_s) {
      emit(next_hot_s_, hot_[which(hot_rng_)], hot_rng_);
      next_hot_s_ += gap(hot_rng_);
    }
  }
}

void EventSimulator::apply_refractory(Events& events, std::size_t first) {
  auto kept = events.begin() + static_cast<std::ptrdiff_t>(first);
  for (auto e = kept; e != events.end(); ++e) {
    const std::size_t i = static_cast<std::size_t>(e->y) * static_cast<std::size_t>(width_) + e->x;
    Nanoseconds& last = last_event_[i];
    if (e->t - last < (refractory_.empty() ? settings_.refractory : refractory_[i])) continue;
    last = e->t;
    *kept++ = *e;
  }
  events.erase(kept, events.end());
}

void EventSimulator::step(const std::vector<float>& log_image, Nanoseconds t, Events& out) {
  const std::size_t first = out.size();
  step_region(0, 0, width_, height_, log_image.data(), t_previous_, t, out);
  add_noise(t, out);
  sort_events(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
  apply_refractory(out, first);
  t_previous_ = t;
}

void sort_events(Events::iterator begin, Events::iterator end) {
  std::sort(begin, end, [](const Event& a, const Event& b) {
    if (a.t != b.t) return a.t < b.t;
    if (a.y != b.y) return a.y < b.y;
    if (a.x != b.x) return a.x < b.x;
    return a.polarity < b.polarity;
  });
}

}  // namespace es::sim
