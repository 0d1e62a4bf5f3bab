#pragma once
// One picture that sets several accumulator settings side by side at chosen times (rows: settings,
// columns: times), labelled, like Figures 5 and 9 of the paper.
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "es/accumulator/settings.hpp"
#include "es/core/types.hpp"
#include "es/io/event_stream.hpp"

namespace es::accumulator {

struct LabelledSettings {
  std::string label;
  AccumulatorSettings settings;
};

/// Reads a comparison file:
///   compare:
///     - {label: "N = 3000", event_window_size: 3000}
///     - {label: "keep, neutral 0.5", polarity: keep, neutral_potential: 0.5}
/// Each entry is a label plus accumulator keys applied over `base`. Errors name the file and key.
std::vector<LabelledSettings> load_compare_file(const std::filesystem::path& path, const AccumulatorSettings& base);

/// The comparison picture (CV_8UC1). Each tile is the last frame with t_k <= the column's time, the
/// stream starting at the first event; a time before a setting's first frame gives a blank tile.
/// `scale` enlarges the tiles (nearest neighbour) so the pixels stay visible.
cv::Mat compare_picture(const std::vector<LabelledSettings>& rows, const Events& events, int width, int height,
                        const std::vector<Nanoseconds>& times, int scale = 2);
/// The same from streams: `open_events` is called once per row for a stream from the first event,
/// which is read only up to the latest time (memory: what FrameGenerator holds).
cv::Mat compare_picture(const std::vector<LabelledSettings>& rows,
                        const std::function<std::unique_ptr<io::EventStream>()>& open_events, int width, int height,
                        const std::vector<Nanoseconds>& times, int scale = 2);

}  // namespace es::accumulator
