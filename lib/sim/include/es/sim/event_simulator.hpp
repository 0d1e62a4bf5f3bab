#pragma once
// The DVS pixel model, as ESIM has it: each pixel keeps a reference log intensity; whenever its
// log intensity moves by its contrast threshold from the reference, it fires an event (ON up, OFF
// down) and the reference steps by that threshold. Between two render samples the log intensity
// is taken as linear in time, so each crossing gets an interpolated timestamp, rounded to the
// microsecond. Background activity adds Poisson noise on every pixel, and a few hot pixels fire at
// a high constant rate (Poisson too), as on the DAVIS240C. A pixel that fired less than the
// refractory period ago drops the event, whatever made it (its reference still steps, as the
// hardware's reset does). The refractory period has a per-pixel spread (normal, refractory_sigma,
// clipped at 0), as the DAVIS's reset transistors do: the real ECD windows show no pixel firing
// twice within 1.3 ms and the share of a pixel's intervals rising over 1.4-2.2 ms.
#include <cstdint>
#include <random>
#include <vector>

#include "es/core/types.hpp"

namespace es::sim {

struct EventSettings {
  double contrast_on = 0.2;     ///< mean ON threshold, log intensity
  double contrast_off = 0.2;    ///< mean OFF threshold
  double contrast_sigma = 0.0;  ///< per-pixel spread of both thresholds (normal, clipped at 0.01)
  Nanoseconds refractory = 0;   ///< minimum time between two events of one pixel (the mean over pixels)
  Nanoseconds refractory_sigma = 0;  ///< per-pixel spread of the refractory period (normal, clipped at 0)
  double noise_rate_hz = 0.0;   ///< background-activity events per pixel per second
  int hot_pixels = 0;           ///< pixels (drawn at random, distinct) that fire on their own
  double hot_pixel_rate_hz = 0; ///< events per second of each hot pixel
};

class EventSimulator {
 public:
  /// Draws the per-pixel thresholds from `rng` (width * height of them, ON then OFF per pixel),
  /// then the hot pixels, then (with refractory_sigma > 0) the seed of the refractory periods.
  EventSimulator(int width, int height, const EventSettings& settings, std::mt19937_64& rng);

  /// Sets every pixel's reference to `log_image` at time t (no events).
  void reset(const std::vector<float>& log_image, Nanoseconds t);

  /// Advances from the previous sample to (log_image, t): appends the crossings in (t_prev, t],
  /// plus background noise and hot pixels, sorted by time then y then x, refractory applied.
  void step(const std::vector<float>& log_image, Nanoseconds t, Events& out);

  /// The same for the pixels [x0, x1) x [y0, y1) only, from their last values (at t_from) to
  /// `values` (row-major over the region, at t_to); crossings only, appended unsorted, refractory
  /// not yet applied.
  void step_region(int x0, int y0, int x1, int y1, const float* values, Nanoseconds t_from, Nanoseconds t_to, Events& out);
  /// One pixel's crossings from its last value (at t_from) to `value` at t_to, appended.
  void step_pixel(int x, int y, float value, Nanoseconds t_from, Nanoseconds t_to, Events& out);
  /// Background-activity and hot-pixel events up to t_to (from where the last call stopped),
  /// appended unsorted.
  void add_noise(Nanoseconds t_to, Events& out);
  /// Drops the events of [first, end) (sorted by time) that follow the last kept event of their
  /// pixel by less than the refractory period; the last kept events carry over between calls.
  void apply_refractory(Events& events, std::size_t first);

  /// Pixel indices (y * width + x) of the hot pixels, in the order drawn.
  const std::vector<int>& hot_pixels() const { return hot_; }
  const std::vector<double>& thresholds_on() const { return on_; }
  const std::vector<double>& thresholds_off() const { return off_; }
  /// Each pixel's refractory period (ns); empty without a spread (every pixel's is `refractory`).
  const std::vector<Nanoseconds>& refractory_periods() const { return refractory_; }

 private:
  int width_, height_;
  EventSettings settings_;
  std::mt19937_64 noise_rng_, hot_rng_;
  std::vector<double> on_, off_, reference_;
  std::vector<float> previous_;
  std::vector<Nanoseconds> last_event_;
  std::vector<Nanoseconds> refractory_;  ///< per pixel, with refractory_sigma > 0 only
  Nanoseconds t_previous_ = 0;
  std::vector<int> hot_;
  double next_noise_s_ = 0;  ///< time of the next background event, seconds
  double next_hot_s_ = 0;    ///< time of the next hot-pixel event, seconds
};

/// Sorts events by time, then y, then x, then polarity: one order for equal inputs.
void sort_events(Events::iterator begin, Events::iterator end);

/// Rounds nanoseconds to the nearest microsecond (half away from zero), as events.txt holds them.
inline Nanoseconds round_to_microsecond(Nanoseconds t) {
  return t >= 0 ? (t + 500) / 1000 * 1000 : -((-t + 500) / 1000 * 1000);
}

}  // namespace es::sim
