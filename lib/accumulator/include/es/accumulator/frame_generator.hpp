#pragma once
// Slicing the event stream into frames (dv-processing's EventStreamSlicer + Accumulator, pulled one
// frame at a time so the estimator never holds the whole sequence's frames):
//   time_and_number  frames at t_k = t_0 + k/f (k >= 1); frame k is the N latest events before t_k
//                    (all of them while fewer than N exist), taken from the whole event vector.
//   time             frame k is the events in [t_{k-1}, t_k), i.e. [t_k - 1/f, t_k) with the frame
//                    times rounded to whole ns, so every event belongs to exactly one slice.
//   number           a frame every N events from t_0 on, stamped with its last event's time;
//                    a trailing group of fewer than N events makes no frame.
// t_k = t_0 + round(k * 1e9 / f) ns; frames are produced while t_k <= t_end.
// No motion: when fewer than no_motion_threshold events arrived since the previous frame, the frame
// repeats the previous image and is marked repeated (the first frame is never a repeat).
// Step decay starts each frame from neutral (the frame shows its slice). none, linear and
// exponential keep the potentials; each frame adds the events of its slice not added before.
//
// Events are pulled from an io::EventStream as the frames need them, and only the events a later
// frame can still show are kept (the time slices since the previous frame, the N latest for
// time_and_number), so memory is bounded whatever the length of the stream: es-vio and the sweep
// feed the estimator straight from the file. The estimator pulls frames through its FrameSource
// (es/vio/frame_sources.hpp: event_frame_source).
#include <cstddef>
#include <functional>
#include <limits>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "es/accumulator/accumulator.hpp"
#include "es/accumulator/settings.hpp"
#include "es/core/types.hpp"
#include "es/io/event_stream.hpp"

namespace es::accumulator {

struct Frame {
  Nanoseconds t = 0;
  cv::Mat image;                     ///< CV_8UC1, raw (distorted) sensor pixels, owned by this frame
  bool repeated = false;             ///< no motion: a copy of the previous frame's image
  std::size_t events_in_slice = 0;   ///< events the image shows (0 for a repeated frame)
  std::size_t events_in_interval = 0;  ///< events since the previous frame (what no motion tests)
  /// Mean time of the events the image shows (t when it shows none; the previous frame's for a
  /// repeated one): the instant an edge's image in the frame stands for, which lags t by about
  /// half the slice. The estimator times the frame by it.
  Nanoseconds content_t = 0;
};

class FrameGenerator {
 public:
  /// Frames of the events `stream` hands out; they must be in non-decreasing time with x < width,
  /// y < height and polarity 0 or 1 (std::invalid_argument, when the event is pulled, otherwise).
  /// t_0 = t_start; frames up to t_end.
  FrameGenerator(const AccumulatorSettings& settings, std::unique_ptr<io::EventStream> stream, int width, int height,
                 Nanoseconds t_start, Nanoseconds t_end);
  /// The whole stream: t_0 is the first event's time plus `clock_offset` (>= 0; a sweep's draw
  /// moves the frame clock by a fraction of a frame period), t_end the last event's. With slicing
  /// by number the first window starts at the first event at or after t_0, so it moves alike.
  /// No events, no frames.
  FrameGenerator(const AccumulatorSettings& settings, std::unique_ptr<io::EventStream> stream, int width, int height,
                 Nanoseconds clock_offset = 0);
  /// The same over events in memory, which must stay alive and unchanged while the generator is
  /// used; they are all checked here (std::invalid_argument).
  FrameGenerator(const AccumulatorSettings& settings, const Events& events, int width, int height,
                 Nanoseconds t_start, Nanoseconds t_end);
  FrameGenerator(const AccumulatorSettings& settings, const Events& events, int width, int height,
                 Nanoseconds clock_offset = 0);

  /// Moves each event of a slice to where it would have been seen at `t_ref` (its x, y; the
  /// others kept), writing those still inside the sensor to `out` in order (out is cleared first).
  using SliceWarp = std::function<void(const Event* begin, const Event* end, Nanoseconds t_ref, Events& out)>;
  /// Frames drawn from warped slices: each slice's events are moved to its content_t before they
  /// are accumulated (motion compensation), so an edge is drawn where it was at that instant
  /// instead of smeared along its path. Step decay only, whose frames show just their slice
  /// (std::invalid_argument otherwise: the potentials of the other decays hold older slices).
  /// Events a warp moves off the sensor are not drawn; events_in_slice still counts them.
  void set_slice_warp(SliceWarp warp);

  /// The next frame; false once there are no more.
  bool next(Frame& out);

  /// Distinct events that appeared in at least one frame so far.
  std::size_t events_used() const { return events_used_; }
  /// Events pulled from the stream so far.
  std::size_t events_read() const { return end_; }
  /// The most events held in memory at once so far (what bounds the generator's memory).
  std::size_t peak_buffered() const { return peak_buffered_; }

 private:
  /// Pulls one batch from the stream (dropping events no later frame needs first); false at its end.
  bool pull();
  /// Pulls until every event before `t` is held (or the stream ends).
  void pull_until(Nanoseconds t);
  /// Pulls until `count` events have been read (or the stream ends).
  void pull_count(std::size_t count);
  /// The index of the first event at or after `t`, at or after index `from` (pulling as needed).
  std::size_t lower_bound_from(std::size_t from, Nanoseconds t);
  const Event* at(std::size_t index) const { return buffer_.data() + (index - base_); }
  /// The first event index a later frame can still show.
  std::size_t keep_from() const;
  Nanoseconds frame_time(long long k) const;

  AccumulatorSettings settings_;
  std::unique_ptr<io::EventStream> stream_;
  int width_, height_;
  Accumulator accumulator_;
  Nanoseconds t_start_ = 0, t_end_ = 0;
  bool to_stream_end_ = false;      ///< t_end is the last event's time, known once the stream ends
  Events buffer_;                   ///< events [base_, end_) of the stream
  Events batch_;
  std::size_t base_ = 0, end_ = 0;
  bool stream_done_ = false;
  Nanoseconds last_t_ = std::numeric_limits<Nanoseconds>::min();  ///< the latest event read
  std::size_t peak_buffered_ = 0;
  long long k_ = 0;                 ///< frames produced so far
  std::size_t start_index_ = 0;     ///< first event at or after t_start
  std::size_t interval_begin_ = 0;  ///< first event at or after the previous frame time
  std::size_t added_end_ = 0;       ///< events before this index are in the potentials (non-step)
  std::size_t used_end_ = 0;        ///< events before this index were counted in events_used_
  std::size_t events_used_ = 0;
  SliceWarp warp_;
  Events warped_;  ///< the current slice, warped
  cv::Mat previous_image_;
  Nanoseconds previous_content_t_ = 0;
};

/// Mean of the events' times (Frame::content_t of a slice), exact in integer nanoseconds;
/// `none` when there are no events.
Nanoseconds mean_event_time(const Event* begin, const Event* end, Nanoseconds none);

/// Counts over a run of frames, for stats.json and sweep logs.
struct FrameStatistics {
  std::size_t frames = 0;
  std::size_t repeated_frames = 0;
  std::size_t events_used = 0;
  /// events_in_slice over frames that are not repeated; 0 when there are none.
  std::size_t events_per_frame_min = 0;
  double events_per_frame_median = 0;
  std::size_t events_per_frame_max = 0;
};

/// Statistics of frames described by their repeated flags and events_in_slice.
FrameStatistics frame_statistics(const std::vector<bool>& repeated, const std::vector<std::size_t>& events_in_slice,
                                 std::size_t events_used);

}  // namespace es::accumulator
