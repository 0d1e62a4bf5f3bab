#pragma once
// A summary of a read sequence for reports (es-info): counts, time spans and event rates.
#include <cstddef>
#include <optional>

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
  double event_rate_peak_hz = 0;  ///< most events in any window of `peak_window`, per second
};

/// The largest number of events whose stamps fall in one half-open window [t, t + window).
std::size_t max_events_in_window(const Events& events, Nanoseconds window);

/// Summarizes a sequence; the peak event rate is taken over windows of `peak_window` (33 ms: one
/// frame at the estimator's 30 Hz).
SequenceInfo summarize_sequence(const Sequence& sequence, Nanoseconds peak_window = 33'000'000);

}  // namespace es::io
