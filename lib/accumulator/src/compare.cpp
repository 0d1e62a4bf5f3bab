#include "es/accumulator/compare.hpp"

#include <algorithm>

#include <opencv2/imgproc.hpp>

#include "es/accumulator/frame_generator.hpp"
#include "es/core/error.hpp"
#include "es/io/yaml.hpp"

namespace es::accumulator {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kFontScale = 0.5;
constexpr int kMargin = 8;

int text_width(const std::string& text) {
  int baseline = 0;
  return cv::getTextSize(text, kFont, kFontScale, 1, &baseline).width;
}

void put_label(cv::Mat& picture, const std::string& text, int x, int y_center) {
  cv::putText(picture, text, cv::Point(x, y_center + 5), kFont, kFontScale, cv::Scalar(0), 1, cv::LINE_AA);
}

std::string seconds_label(Nanoseconds t) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "t = %.3f s", to_seconds(t));
  return buffer;
}

// The frames of one setting at the requested times, in the order of `times`.
std::vector<cv::Mat> frames_at(FrameGenerator& generator, int width, int height, const std::vector<Nanoseconds>& times) {
  std::vector<std::size_t> order(times.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return times[a] < times[b]; });
  std::vector<cv::Mat> tiles(times.size());
  Frame frame, latest;
  bool have_latest = false, pending = generator.next(frame);
  for (std::size_t i : order) {
    while (pending && frame.t <= times[i]) {
      latest = frame;
      have_latest = true;
      pending = generator.next(frame);
    }
    tiles[i] = have_latest ? latest.image.clone() : cv::Mat(height, width, CV_8UC1, cv::Scalar(128));
  }
  return tiles;
}

}  // namespace

std::vector<LabelledSettings> load_compare_file(const std::filesystem::path& path, const AccumulatorSettings& base) {
  const std::string file = path.string();
  const YAML::Node root = io::load_yaml_file(path);
  if (!root || !root.IsMap()) throw InputError(file, "expected a map with the key 'compare'");
  io::yaml_check_keys(file, root, {"compare"}, "comparison file");
  const YAML::Node list = root["compare"];
  if (!list || !list.IsSequence() || list.size() == 0) {
    io::yaml_fail(file, list ? list : root, "compare", "a non-empty list of {label, accumulator keys...}");
  }
  std::vector<LabelledSettings> rows;
  for (const YAML::Node& entry : list) {
    if (!entry.IsMap()) io::yaml_fail(file, entry, "compare", "a map with a label and accumulator keys");
    LabelledSettings row;
    row.label = io::yaml_get<std::string>(file, entry, "label");
    YAML::Node keys(YAML::NodeType::Map);
    for (const auto& kv : entry) {
      if (kv.first.as<std::string>() != "label") keys[kv.first] = kv.second;
    }
    row.settings = settings_from_yaml(keys, file, base);
    rows.push_back(row);
  }
  return rows;
}

namespace {

// The picture, each row's tiles from `tiles_of(settings)`.
template <typename Tiles>
cv::Mat picture_of(const std::vector<LabelledSettings>& rows, int width, int height,
                   const std::vector<Nanoseconds>& times, int scale, Tiles&& tiles_of) {
  const int tile_w = width * scale, tile_h = height * scale;
  int label_w = 0;
  for (const auto& row : rows) label_w = std::max(label_w, text_width(row.label));
  label_w += 2 * kMargin;
  const int header_h = 28;
  const int cols = static_cast<int>(times.size()), nrows = static_cast<int>(rows.size());
  cv::Mat picture(header_h + nrows * (tile_h + kMargin), label_w + cols * (tile_w + kMargin), CV_8UC1,
                  cv::Scalar(255));
  for (int c = 0; c < cols; ++c) {
    const std::string text = seconds_label(times[static_cast<std::size_t>(c)]);
    put_label(picture, text, label_w + c * (tile_w + kMargin) + (tile_w - text_width(text)) / 2, header_h / 2);
  }
  for (int r = 0; r < nrows; ++r) {
    const int y = header_h + r * (tile_h + kMargin);
    put_label(picture, rows[static_cast<std::size_t>(r)].label, kMargin, y + tile_h / 2);
    const std::vector<cv::Mat> tiles = tiles_of(rows[static_cast<std::size_t>(r)].settings);
    for (int c = 0; c < cols; ++c) {
      cv::Mat target = picture(cv::Rect(label_w + c * (tile_w + kMargin), y, tile_w, tile_h));
      cv::resize(tiles[static_cast<std::size_t>(c)], target, target.size(), 0, 0, cv::INTER_NEAREST);
    }
  }
  return picture;
}

}  // namespace

cv::Mat compare_picture(const std::vector<LabelledSettings>& rows, const Events& events, int width, int height,
                        const std::vector<Nanoseconds>& times, int scale) {
  return picture_of(rows, width, height, times, scale, [&](const AccumulatorSettings& settings) {
    FrameGenerator generator(settings, events, width, height);
    return frames_at(generator, width, height, times);
  });
}

cv::Mat compare_picture(const std::vector<LabelledSettings>& rows,
                        const std::function<std::unique_ptr<io::EventStream>()>& open_events, int width, int height,
                        const std::vector<Nanoseconds>& times, int scale) {
  return picture_of(rows, width, height, times, scale, [&](const AccumulatorSettings& settings) {
    FrameGenerator generator(settings, open_events(), width, height);
    return frames_at(generator, width, height, times);
  });
}

}  // namespace es::accumulator
