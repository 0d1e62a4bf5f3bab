#pragma once
// A summary of a read sequence for reports (es-info): counts, time spans and event rates.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <vector>

#include "es/core/types.hpp"
#include "es/io/sequence.hpp"

namespace es::io {

/// The time covered by one stream: its first and last stamp and its sample count.
struct StreamSpan {
  std::size_t count = 0;
  Nanoseconds t_start = 0;
  Nanoseconds t_end = 0;
  double duration_s() const { return to_seconds(t_end - t_start); }
  /// Samples per second over the span: (count - 1) intervals; 0 for fewer than two samples.
  double rate_hz() const;
};

struct SequenceInfo {
  std::optional<StreamSpan> events, imu, groundtruth, images;
  Nanoseconds t_start = 0;  ///< earliest stamp of any stream
  Nanoseconds t_end = 0;    ///< latest stamp of any stream
  double event_rate_mean_hz = 0;  ///< events->rate_hz(): (events - 1) / their span
  /// Most events in any window of `peak_window`, per second, and never below the mean: a sequence
  /// shorter than one window (or whose events no window holds its share of) reports its mean.
  double event_rate_peak_hz = 0;
};

/// Counts, span and densest window of an event stream, fed batch by batch in time order: what a
/// summary needs without holding the events (a few window's worth of stamps at most).
class EventRateMeter {
 public:
  explicit EventRateMeter(Nanoseconds window) : window_(window) {}
  void add(const Event* events, std::size_t count);
  std::optional<StreamSpan> span() const;
  std::size_t max_in_window() const { return best_; }
  double mean_hz() const;
  double peak_hz() const;  ///< max(max_in_window / window, mean_hz)

 private:
  Nanoseconds window_;
  std::size_t count_ = 0;
  Nanoseconds first_ = 0, last_ = 0;
  std::vector<Nanoseconds> ring_;  // stamps of the current window, from ring_head_ on
  std::size_t ring_head_ = 0;
  std::size_t best_ = 0;
};

/// The largest number of events whose stamps fall in one half-open window [t, t + window).
std::size_t max_events_in_window(const Events& events, Nanoseconds window);

/// Summarizes a sequence; the peak event rate is taken over windows of `peak_window` (33 ms: one
/// frame at the estimator's 30 Hz).
SequenceInfo summarize_sequence(const Sequence& sequence, Nanoseconds peak_window = 33'000'000);

/// The same for a sequence read as a stream (any length, bounded memory): `sequence` gets everything
/// read_sequence(path, options) gives but the events, which are counted as they pass.
SequenceInfo summarize_sequence_streaming(const std::filesystem::path& path, const ReadOptions& options,
                                          Sequence& sequence, Nanoseconds peak_window = 33'000'000);

}  // namespace es::io
