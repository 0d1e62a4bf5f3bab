#include "es/vio/frame_sources.hpp"

#include <algorithm>
#include <memory>

#include <opencv2/imgcodecs.hpp>

#include "es/core/error.hpp"
#include "es/core/time.hpp"

namespace es::vio {

FrameSource event_frame_source(accumulator::FrameGenerator& generator) {
  struct Timing {
    bool first = true;
    Nanoseconds lag = 0;     ///< stamp - content time of the latest frame that showed new events
    Nanoseconds last_t = 0;  ///< the previous time handed on
  };
  auto timing = std::make_shared<Timing>();
  return [&generator, timing](FrameInput& in) {
    accumulator::Frame frame;
    if (!generator.next(frame)) return false;
    const bool shows_new_events = !frame.repeated && frame.events_in_interval > 0;
    if (shows_new_events) timing->lag = frame.t - frame.content_t;
    Nanoseconds t = frame.t - timing->lag;
    if (!timing->first) t = std::max(t, timing->last_t + 1'000'000);
    timing->first = false;
    timing->last_t = t;
    in.t = t;
    in.gray = frame.image;
    return true;
  };
}

FrameSource image_frame_source(const std::vector<io::ImageEntry>& images, std::size_t first) {
  auto next = std::make_shared<std::size_t>(first);
  return [&images, next](FrameInput& in) {
    if (*next >= images.size()) return false;
    const io::ImageEntry& image = images[(*next)++];
    in.t = image.t;
    io::load_image_gray(image, in.gray);  // a file, or an image inside a zip or bag
    return true;
  };
}

FrameSource memory_frame_source(const std::vector<FrameInput>& frames) {
  auto next = std::make_shared<std::size_t>(0);
  return [&frames, next](FrameInput& in) {
    if (*next >= frames.size()) return false;
    in = frames[(*next)++];
    return true;
  };
}

FrameSource first_seconds(FrameSource source, double seconds) {
  if (seconds <= 0) return source;
  auto first_t = std::make_shared<Nanoseconds>(-1);
  return [source = std::move(source), seconds, first_t](FrameInput& in) {
    if (!source(in)) return false;
    if (*first_t < 0) *first_t = in.t;
    return to_seconds(in.t - *first_t) <= seconds;
  };
}

}  // namespace es::vio
