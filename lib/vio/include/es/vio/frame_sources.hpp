#pragma once
// The estimator's frame sources, shared by es-vio, the sweep pipeline and the benchmarks so that
// they all feed it alike.
//
// Event frames. An event frame stamped t_k shows the slice of events
// before t_k (the N latest ones for time_and_number), so what it pictures happened earlier: an
// edge is drawn where it was on average over the slice. The estimator is given each frame at the
// mean time of its events, so the camera-IMU offset it estimates (td) is the sensor's, not the
// slice's lag, which changes with the event rate. Frames that show nothing new (repeated by the
// no-motion rule, or no event since the previous frame) keep the previous frame's lag, and the
// times handed on always increase (by at least 1 ms).
#include <functional>
#include <vector>

#include <opencv2/core.hpp>

#include "es/accumulator/frame_generator.hpp"
#include "es/core/types.hpp"
#include "es/io/sequence.hpp"

namespace es::vio {

struct FrameInput {
  Nanoseconds t;
  cv::Mat gray;  ///< CV_8UC1, raw (distorted) sensor pixels
};

/// Pulls frames in time order; returns false at the end.
using FrameSource = std::function<bool(FrameInput&)>;

/// A FrameSource pulling from `generator`, which must outlive it.
FrameSource event_frame_source(accumulator::FrameGenerator& generator);

/// A FrameSource decoding `images` (which must outlive it) one at a time from image `first` on, at
/// their stamps; an unreadable image is an InputError naming its file.
FrameSource image_frame_source(const std::vector<io::ImageEntry>& images, std::size_t first = 0);

/// A FrameSource handing on `frames` (which must outlive it) in order.
FrameSource memory_frame_source(const std::vector<FrameInput>& frames);

/// `source` up to the first frame more than `seconds` after its first frame (seconds <= 0: all).
FrameSource first_seconds(FrameSource source, double seconds);

}  // namespace es::vio
