#pragma once
// Conversions between the forms of a sequence (es-convert): any form to the ECD text layout, and
// any form to a ROS 1 bag with the ECD's topics and message types, so that es's twins reach tools
// that expect bags (VINS-Mono, ESVO, EVO). Both stream the events (bounded memory) and write every
// number so that reading it back gives the same: events, IMU samples, poses and stamps to the
// nanosecond, images pixel for pixel, the calibration to the last bit.
#include <cstddef>
#include <filesystem>
#include <string>

#include "es/io/dataset.hpp"

namespace es::io {

struct BagWriteOptions {
  BagTopics topics;
  std::string compression = "none";  ///< none | bz2 | lz4 (chunks)
  /// One dvs_msgs/EventArray per this much time (rpg_dvs_ros publishes at 30 Hz, or by count).
  Nanoseconds event_message_span = 10'000'000;
  std::size_t max_events_per_message = 100'000;
};

/// Writes every stream of `in` as a ROS bag at `bag` (atomically: a temporary file renamed into
/// place). Throws InputError for what a bag cannot hold (a negative stamp).
void write_bag(const Dataset& in, int width, int height, const std::filesystem::path& bag,
               const BagWriteOptions& options = {});

/// Writes every stream of `in` as the ECD text layout in directory `dir` (created; files atomically).
void write_text_layout(const Dataset& in, int width, int height, const std::filesystem::path& dir);

}  // namespace es::io
