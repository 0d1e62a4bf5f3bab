#include "es/io/sequence_info.hpp"

#include <algorithm>

namespace es::io {
namespace {

template <typename Stamped, typename Stamp>
std::optional<StreamSpan> span_of(const std::vector<Stamped>& items, Stamp stamp) {
  if (items.empty()) return std::nullopt;
  return StreamSpan{items.size(), stamp(items.front()), stamp(items.back())};
}

}  // namespace

double StreamSpan::rate_hz() const {
  return count >= 2 && t_end > t_start ? static_cast<double>(count - 1) / duration_s() : 0.0;
}

std::size_t max_events_in_window(const Events& events, Nanoseconds window) {
  // Events are sorted: a window starting at event `begin` holds events up to the first t >= t + window.
  std::size_t best = 0;
  std::size_t end = 0;
  for (std::size_t begin = 0; begin < events.size(); ++begin) {
    end = std::max(end, begin);
    while (end < events.size() && events[end].t - events[begin].t < window) ++end;
    best = std::max(best, end - begin);
  }
  return best;
}

SequenceInfo summarize_sequence(const Sequence& sequence, Nanoseconds peak_window) {
  SequenceInfo info;
  info.events = span_of(sequence.events, [](const Event& e) { return e.t; });
  info.imu = span_of(sequence.imu, [](const ImuSample& s) { return s.t; });
  info.groundtruth = span_of(sequence.groundtruth, [](const StampedPose& p) { return p.t; });
  info.images = span_of(sequence.images, [](const ImageEntry& i) { return i.t; });
  bool any = false;
  for (const auto* span : {&info.events, &info.imu, &info.groundtruth, &info.images}) {
    if (!span->has_value()) continue;
    info.t_start = any ? std::min(info.t_start, (*span)->t_start) : (*span)->t_start;
    info.t_end = any ? std::max(info.t_end, (*span)->t_end) : (*span)->t_end;
    any = true;
  }
  if (info.events) {
    info.event_rate_mean_hz = info.events->rate_hz();
    info.event_rate_peak_hz =
        static_cast<double>(max_events_in_window(sequence.events, peak_window)) / to_seconds(peak_window);
  }
  return info;
}

}  // namespace es::io
