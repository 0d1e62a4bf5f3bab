#pragma once
// Frames on disk, for people to look at (the estimator takes them in memory from FrameGenerator):
//   DIR/frames/000000.png ...   one 8-bit PNG per frame, numbered in order
//   DIR/frames.txt              "t frames/000000.png" per frame, like images.txt; a repeated frame
//                               (no motion) has a third field, "repeated"
//   DIR/stats.json              frames, events used, repeated frames, events per frame, settings
// frames.txt and stats.json are written last and atomically: when they exist, the frames are whole.
#include <filesystem>
#include <memory>
#include <string>

#include "es/accumulator/frame_generator.hpp"
#include "es/accumulator/settings.hpp"

namespace es::accumulator {

struct FrameRange {
  Nanoseconds t_start;  ///< t_0 of the frame times
  Nanoseconds t_end;    ///< last possible frame time
};

/// Writes the frames of events in `range` to `out_dir` and returns their statistics.
FrameStatistics write_frame_directory(const AccumulatorSettings& settings, const Events& events, int width,
                                      int height, const FrameRange& range, const std::filesystem::path& out_dir);
/// The same from a stream, read as the frames need it (memory: what FrameGenerator holds).
FrameStatistics write_frame_directory(const AccumulatorSettings& settings, std::unique_ptr<io::EventStream> events,
                                      int width, int height, const FrameRange& range,
                                      const std::filesystem::path& out_dir);

/// stats.json's content: the statistics, the range and the resolved settings.
std::string stats_json(const FrameStatistics& stats, const AccumulatorSettings& settings, const FrameRange& range);

}  // namespace es::accumulator
