#include "es/accumulator/frame_generator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace es::accumulator {
namespace {

/// Events [begin, begin + count), the first of them the stream's event number `first_index`, after
/// an event at `previous_t` (numeric_limits::min() for none).
void check_events(const Event* begin, std::size_t count, std::size_t first_index, Nanoseconds previous_t, int width,
                  int height) {
  for (std::size_t i = 0; i < count; ++i) {
    const Event& e = begin[i];
    if (e.x >= width || e.y >= height || e.polarity > 1) {
      throw std::invalid_argument("FrameGenerator: event " + std::to_string(first_index + i) + " at (" +
                                  std::to_string(e.x) + ", " + std::to_string(e.y) + ") polarity " +
                                  std::to_string(e.polarity) + " is outside a " + std::to_string(width) + "x" +
                                  std::to_string(height) + " sensor or has a polarity other than 0/1");
    }
    if (e.t < (i > 0 ? begin[i - 1].t : previous_t)) {
      throw std::invalid_argument("FrameGenerator: event " + std::to_string(first_index + i) +
                                  " is older than the one before it");
    }
  }
}

std::unique_ptr<io::EventStream> checked_memory_stream(const Events& events, int width, int height) {
  check_events(events.data(), events.size(), 0, std::numeric_limits<Nanoseconds>::min(), width, height);
  return io::memory_event_stream(events);
}

}  // namespace

FrameGenerator::FrameGenerator(const AccumulatorSettings& settings, std::unique_ptr<io::EventStream> stream, int width,
                               int height, Nanoseconds t_start, Nanoseconds t_end)
    : settings_(settings), stream_(std::move(stream)), width_(width), height_(height),
      accumulator_(settings, width, height), t_start_(t_start), t_end_(t_end) {
  // The first event at or after t_start; of those before it, only the ones the first frame can show
  // are kept (keep_from() with the next slice starting after everything read so far).
  while (!stream_done_ && last_t_ < t_start) {
    interval_begin_ = end_;
    pull();
  }
  start_index_ = lower_bound_from(base_, t_start);
  interval_begin_ = start_index_;
  added_end_ = start_index_;
  used_end_ = start_index_;
}

FrameGenerator::FrameGenerator(const AccumulatorSettings& settings, std::unique_ptr<io::EventStream> stream, int width,
                               int height, Nanoseconds clock_offset)
    : settings_(settings), stream_(std::move(stream)), width_(width), height_(height),
      accumulator_(settings, width, height) {
  if (clock_offset < 0) throw std::invalid_argument("FrameGenerator: the frame clock's offset must be >= 0");
  if (!pull()) {  // no events, no frames
    t_start_ = 0;
    t_end_ = -1;
    return;
  }
  t_start_ = buffer_.front().t + clock_offset;
  t_end_ = std::numeric_limits<Nanoseconds>::max();
  to_stream_end_ = true;
  if (clock_offset == 0) return;  // the first event is at t_0: every index starts at 0
  // As the bounded constructor does: the first event at or after t_0 opens the first slice (and
  // the first window of slicing by number); time_and_number may still show earlier ones.
  start_index_ = lower_bound_from(base_, t_start_);
  interval_begin_ = start_index_;
  added_end_ = start_index_;
  used_end_ = start_index_;
}

FrameGenerator::FrameGenerator(const AccumulatorSettings& settings, const Events& events, int width, int height,
                               Nanoseconds t_start, Nanoseconds t_end)
    : FrameGenerator(settings, checked_memory_stream(events, width, height), width, height, t_start, t_end) {}

FrameGenerator::FrameGenerator(const AccumulatorSettings& settings, const Events& events, int width, int height,
                               Nanoseconds clock_offset)
    : FrameGenerator(settings, checked_memory_stream(events, width, height), width, height, clock_offset) {}

std::size_t FrameGenerator::keep_from() const {
  if (settings_.slice_method != SliceMethod::time_and_number) return interval_begin_;
  const std::size_t window = static_cast<std::size_t>(settings_.event_window_size);
  return interval_begin_ >= window ? interval_begin_ - window : 0;
}

bool FrameGenerator::pull() {
  while (!stream_done_) {
    if (!stream_->next(batch_)) {
      stream_done_ = true;
      break;
    }
    if (batch_.empty()) continue;
    check_events(batch_.data(), batch_.size(), end_, last_t_, width_, height_);
    // Drop the events no later frame shows once they are half the buffer: each event is moved
    // at most once on average, and the buffer holds at most twice what the frames need.
    const std::size_t dead = keep_from() - base_;
    if (dead > 0 && dead >= buffer_.size() / 2) {
      buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(dead));
      base_ += dead;
    }
    buffer_.insert(buffer_.end(), batch_.begin(), batch_.end());
    end_ += batch_.size();
    last_t_ = batch_.back().t;
    peak_buffered_ = std::max(peak_buffered_, buffer_.size());
    return true;
  }
  return false;
}

void FrameGenerator::pull_until(Nanoseconds t) {
  while (last_t_ < t && pull()) {
  }
}

void FrameGenerator::pull_count(std::size_t count) {
  while (end_ < count && pull()) {
  }
}

std::size_t FrameGenerator::lower_bound_from(std::size_t from, Nanoseconds t) {
  pull_until(t);
  const Event* end = buffer_.data() + buffer_.size();
  const Event* it = std::lower_bound(at(from), end, t, [](const Event& e, Nanoseconds value) { return e.t < value; });
  return base_ + static_cast<std::size_t>(it - buffer_.data());
}

Nanoseconds FrameGenerator::frame_time(long long k) const {
  return t_start_ + static_cast<Nanoseconds>(std::llround(static_cast<double>(k) * 1e9 / settings_.frame_rate_hz));
}

// Offsets from the first event summed in 128 bits: no rounding and no overflow.
Nanoseconds mean_event_time(const Event* begin, const Event* end, Nanoseconds none) {
  if (begin == end) return none;
  __int128 sum = 0;
  for (const Event* e = begin; e != end; ++e) sum += e->t - begin->t;
  return begin->t + static_cast<Nanoseconds>(sum / (end - begin));
}

void FrameGenerator::set_slice_warp(SliceWarp warp) {
  if (warp && settings_.decay_function != DecayFunction::step)
    throw std::invalid_argument("motion compensation needs step decay: the other decays keep older slices' events");
  warp_ = std::move(warp);
}

bool FrameGenerator::next(Frame& out) {
  const std::size_t window = static_cast<std::size_t>(settings_.event_window_size);
  Nanoseconds t = 0;
  std::size_t slice_begin = 0, slice_end = 0;
  if (settings_.slice_method == SliceMethod::number) {
    slice_begin = start_index_ + static_cast<std::size_t>(k_) * window;
    slice_end = slice_begin + window;
    pull_count(slice_end);
    if (slice_end > end_ || at(slice_end - 1)->t > t_end_) return false;
    t = at(slice_end - 1)->t;
  } else {
    t = frame_time(k_ + 1);
    if (t > t_end_) return false;
    slice_end = lower_bound_from(interval_begin_, t);
    if (to_stream_end_ && last_t_ < t) return false;  // past the stream's last event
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

  out.content_t = mean_event_time(at(slice_begin), at(slice_end), t);
  if (settings_.decay_function == DecayFunction::step) {
    accumulator_.reset();
    if (warp_) {
      warp_(at(slice_begin), at(slice_end), out.content_t, warped_);
      accumulator_.accumulate(warped_.data(), warped_.data() + warped_.size());
    } else {
      accumulator_.accumulate(at(slice_begin), at(slice_end));
    }
  } else {
    const std::size_t add_begin = std::max(slice_begin, added_end_);
    if (add_begin < slice_end) accumulator_.accumulate(at(add_begin), at(slice_end));
    added_end_ = std::max(added_end_, slice_end);
    accumulator_.decay_to(t);
  }
  const std::size_t first_unused = std::max(slice_begin, used_end_);
  if (first_unused < slice_end) events_used_ += slice_end - first_unused;
  used_end_ = std::max(used_end_, slice_end);

  out.events_in_slice = slice_end - slice_begin;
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
