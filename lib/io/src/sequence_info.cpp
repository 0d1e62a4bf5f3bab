#include "es/io/sequence_info.hpp"

#include <algorithm>

#include "es/io/dataset.hpp"

namespace es::io {
namespace {

template <typename Stamped, typename Stamp>
std::optional<StreamSpan> span_of(const std::vector<Stamped>& items, Stamp stamp) {
  if (items.empty()) return std::nullopt;
  return StreamSpan{items.size(), stamp(items.front()), stamp(items.back())};
}

// Everything but the events from `sequence`; the events from `meter`.
SequenceInfo summarize_streams(const Sequence& sequence, const EventRateMeter& meter) {
  SequenceInfo info;
  info.events = meter.span();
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
    info.event_rate_mean_hz = meter.mean_hz();
    info.event_rate_peak_hz = meter.peak_hz();
  }
  return info;
}

}  // namespace

double StreamSpan::rate_hz() const {
  return count >= 2 && t_end > t_start ? static_cast<double>(count - 1) / duration_s() : 0.0;
}

void EventRateMeter::add(const Event* events, std::size_t count) {
  // The most events within less than `window` of each other: for each event, those of the window
  // that ends at it, (t - window, t]; the same count as the windows [t, t + window) that start at one.
  for (std::size_t i = 0; i < count; ++i) {
    const Nanoseconds t = events[i].t;
    if (count_ == 0) first_ = t;
    last_ = t;
    ++count_;
    while (ring_head_ < ring_.size() && t - ring_[ring_head_] >= window_) ++ring_head_;
    if (ring_head_ > 4096 && ring_head_ * 2 > ring_.size()) {
      ring_.erase(ring_.begin(), ring_.begin() + static_cast<std::ptrdiff_t>(ring_head_));
      ring_head_ = 0;
    }
    ring_.push_back(t);
    best_ = std::max(best_, ring_.size() - ring_head_);
  }
}

std::optional<StreamSpan> EventRateMeter::span() const {
  if (count_ == 0) return std::nullopt;
  return StreamSpan{count_, first_, last_};
}

double EventRateMeter::mean_hz() const { return count_ == 0 ? 0.0 : span()->rate_hz(); }

double EventRateMeter::peak_hz() const {
  if (count_ == 0) return 0.0;
  return std::max(static_cast<double>(best_) / to_seconds(window_), mean_hz());
}

std::size_t max_events_in_window(const Events& events, Nanoseconds window) {
  EventRateMeter meter(window);
  meter.add(events.data(), events.size());
  return meter.max_in_window();
}

SequenceInfo summarize_sequence(const Sequence& sequence, Nanoseconds peak_window) {
  EventRateMeter meter(peak_window);
  meter.add(sequence.events.data(), sequence.events.size());
  return summarize_streams(sequence, meter);
}

SequenceInfo summarize_sequence_streaming(const std::filesystem::path& path, const ReadOptions& options,
                                          Sequence& sequence, Nanoseconds peak_window) {
  ReadOptions rest = options;
  rest.load_events = false;
  sequence = read_sequence(path, rest);
  EventRateMeter meter(peak_window);
  if (sequence.has_events && options.load_events) {
    const std::unique_ptr<Dataset> dataset = open_dataset(path, options.topics, options.reader_thread);
    const std::unique_ptr<EventStream> stream =
        dataset->events(options.width, options.height, event_cache_dir(options));
    Events batch;
    while (stream->next(batch)) meter.add(batch.data(), batch.size());
  }
  return summarize_streams(sequence, meter);
}

}  // namespace es::io
