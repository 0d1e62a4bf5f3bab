#include "es/accumulator/frame_generator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace es::accumulator {
namespace {

void check_events(const Events& events, int width, int height) {
  for (std::size_t i = 0; i < events.size(); ++i) {
    const Event& e = events[i];
    if (e.x >= width || e.y >= height || e.polarity > 1) {
      throw std::invalid_argument("FrameGenerator: event " + std::to_string(i) + " at (" + std::to_string(e.x) + ", " +
                                  std::to_string(e.y) + ") polarity " + std::to_string(e.polarity) +
                                  " is outside a " + std::to_string(width) + "x" + std::to_string(height) +
                                  " sensor or has a polarity other than 0/1");
    }
    if (i > 0 && e.t < events[i - 1].t) {
      throw std::invalid_argument("FrameGenerator: event " + std::to_string(i) + " is older than the one before it");
    }
  }
}

}  // namespace

FrameGenerator::FrameGenerator(const AccumulatorSettings& settings, const Events& events, int width, int height,
                               Nanoseconds t_start, Nanoseconds t_end)
    : settings_(settings), events_(events), accumulator_(settings, width, height), t_start_(t_start), t_end_(t_end) {
  check_events(events, width, height);
  start_index_ = lower_bound_from(0, t_start);
  interval_begin_ = start_index_;
  added_end_ = start_index_;
  used_end_ = start_index_;
}

FrameGenerator::FrameGenerator(const AccumulatorSettings& settings, const Events& events, int width, int height)
    : FrameGenerator(settings, events, width, height, events.empty() ? 0 : events.front().t,
                     events.empty() ? -1 : events.back().t) {}

std::size_t FrameGenerator::lower_bound_from(std::size_t from, Nanoseconds t) const {
  const auto it = std::lower_bound(events_.begin() + static_cast<std::ptrdiff_t>(from), events_.end(), t,
                                   [](const Event& e, Nanoseconds value) { return e.t < value; });
  return static_cast<std::size_t>(it - events_.begin());
}

Nanoseconds FrameGenerator::frame_time(long long k) const {
  return t_start_ + static_cast<Nanoseconds>(std::llround(static_cast<double>(k) * 1e9 / settings_.frame_rate_hz));
}

namespace {

/// Mean of the events' times, exact in integer nanoseconds (offsets from the first event summed
/// in 128 bits, so no rounding and no overflow); `none` when there are no events.
Nanoseconds mean_time(const Event* begin, const Event* end, Nanoseconds none) {
  if (begin == end) return none;
  __int128 sum = 0;
  for (const Event* e = begin; e != end; ++e) sum += e->t - begin->t;
  return begin->t + static_cast<Nanoseconds>(sum / (end - begin));
}

}  // namespace

bool FrameGenerator::next(Frame& out) {
  const std::size_t window = static_cast<std::size_t>(settings_.event_window_size);
  Nanoseconds t = 0;
  std::size_t slice_begin = 0, slice_end = 0;
  if (settings_.slice_method == SliceMethod::number) {
    slice_begin = start_index_ + static_cast<std::size_t>(k_) * window;
    slice_end = slice_begin + window;
    if (slice_end > events_.size() || events_[slice_end - 1].t > t_end_) return false;
    t = events_[slice_end - 1].t;
  } else {
    t = frame_time(k_ + 1);
    if (t > t_end_) return false;
    slice_end = lower_bound_from(interval_begin_, t);
    if (settings_.slice_method == SliceMethod::time) {
      slice_begin = interval_begin_;
    } else {
      slice_begin = slice_end >= window ? slice_end - window : 0;
    }
  }
  const std::size_t interval = slice_end - interval_begin_;
  interval_begin_ = slice_end;
  ++k_;

  out = Frame{};
  out.t = t;
  out.events_in_interval = interval;
  if (k_ > 1 && settings_.no_motion_threshold > 0 && interval < static_cast<std::size_t>(settings_.no_motion_threshold)) {
    out.repeated = true;
    out.image = previous_image_.clone();
    out.content_t = previous_content_t_;
    return true;
  }

  const Event* data = events_.data();
  if (settings_.decay_function == DecayFunction::step) {
    accumulator_.reset();
    accumulator_.accumulate(data + slice_begin, data + slice_end);
  } else {
    const std::size_t add_begin = std::max(slice_begin, added_end_);
    if (add_begin < slice_end) accumulator_.accumulate(data + add_begin, data + slice_end);
    added_end_ = std::max(added_end_, slice_end);
    accumulator_.decay_to(t);
  }
  const std::size_t first_unused = std::max(slice_begin, used_end_);
  if (first_unused < slice_end) events_used_ += slice_end - first_unused;
  used_end_ = std::max(used_end_, slice_end);

  out.events_in_slice = slice_end - slice_begin;
  out.content_t = mean_time(data + slice_begin, data + slice_end, t);
  previous_content_t_ = out.content_t;
  accumulator_.render(out.image);
  if (settings_.no_motion_threshold > 0) previous_image_ = out.image.clone();  // the caller may draw on its copy
  return true;
}

FrameStatistics frame_statistics(const std::vector<bool>& repeated, const std::vector<std::size_t>& events_in_slice,
                                 std::size_t events_used) {
  FrameStatistics s;
  s.frames = repeated.size();
  s.events_used = events_used;
  std::vector<std::size_t> counts;
  for (std::size_t i = 0; i < repeated.size(); ++i) {
    if (repeated[i]) {
      ++s.repeated_frames;
    } else {
      counts.push_back(events_in_slice[i]);
    }
  }
  if (counts.empty()) return s;
  std::sort(counts.begin(), counts.end());
  s.events_per_frame_min = counts.front();
  s.events_per_frame_max = counts.back();
  const std::size_t mid = counts.size() / 2;
  s.events_per_frame_median = counts.size() % 2 == 1 ? static_cast<double>(counts[mid])
                                                     : 0.5 * static_cast<double>(counts[mid - 1] + counts[mid]);
  return s;
}

}  // namespace es::accumulator
