#include "es/accumulator/frame_directory.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "es/core/atomic_file.hpp"
#include "es/core/text_file.hpp"

namespace es::accumulator {

namespace {

FrameStatistics write_frames(const AccumulatorSettings& settings, FrameGenerator& generator, const FrameRange& range,
                             const std::filesystem::path& out_dir) {
  const std::filesystem::path frames_dir = out_dir / "frames";
  std::filesystem::create_directories(frames_dir);
  std::vector<bool> repeated;
  std::vector<std::size_t> events_in_slice;
  std::string listing = "# t path [repeated]: frames of es-accumulate, times in seconds\n";
  std::vector<std::uint8_t> png;
  Frame frame;
  while (generator.next(frame)) {
    char name[32];
    std::snprintf(name, sizeof name, "%06zu.png", repeated.size());
    if (!cv::imencode(".png", frame.image, png)) throw std::runtime_error(std::string("cannot encode ") + name);
    std::ofstream out(frames_dir / name, std::ios::binary);
    out.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
    if (!out) throw std::runtime_error("cannot write " + (frames_dir / name).string());
    listing += format_seconds(frame.t) + " frames/" + name + (frame.repeated ? " repeated\n" : "\n");
    repeated.push_back(frame.repeated);
    events_in_slice.push_back(frame.events_in_slice);
  }
  const FrameStatistics stats = frame_statistics(repeated, events_in_slice, generator.events_used());
  write_file_atomic(out_dir / "frames.txt", listing);
  write_file_atomic(out_dir / "stats.json", stats_json(stats, settings, range));
  return stats;
}

}  // namespace

FrameStatistics write_frame_directory(const AccumulatorSettings& settings, const Events& events, int width,
                                      int height, const FrameRange& range, const std::filesystem::path& out_dir) {
  FrameGenerator generator(settings, events, width, height, range.t_start, range.t_end);
  return write_frames(settings, generator, range, out_dir);
}

FrameStatistics write_frame_directory(const AccumulatorSettings& settings, std::unique_ptr<io::EventStream> events,
                                      int width, int height, const FrameRange& range,
                                      const std::filesystem::path& out_dir) {
  FrameGenerator generator(settings, std::move(events), width, height, range.t_start, range.t_end);
  return write_frames(settings, generator, range, out_dir);
}

std::string stats_json(const FrameStatistics& stats, const AccumulatorSettings& settings, const FrameRange& range) {
  nlohmann::ordered_json j;
  j["frames"] = stats.frames;
  j["events_used"] = stats.events_used;
  j["repeated_frames"] = stats.repeated_frames;
  j["events_per_frame"] = {{"min", stats.events_per_frame_min},
                           {"median", stats.events_per_frame_median},
                           {"max", stats.events_per_frame_max}};
  j["t_start"] = format_seconds(range.t_start);
  j["t_end"] = format_seconds(range.t_end);
  // The settings as to_yaml() records them, numbers as numbers: one list of keys for both formats.
  nlohmann::ordered_json s = nlohmann::ordered_json::object();
  for (const auto& entry : to_yaml(settings)) {
    const std::string text = entry.second.Scalar();
    std::int64_t integer = 0;
    double number = 0;
    if (parse_int64(text, integer)) {
      s[entry.first.Scalar()] = integer;
    } else if (parse_double(text, number)) {
      s[entry.first.Scalar()] = number;
    } else {
      s[entry.first.Scalar()] = text;
    }
  }
  j["accumulator"] = s;
  return j.dump(2) + "\n";
}

}  // namespace es::accumulator
