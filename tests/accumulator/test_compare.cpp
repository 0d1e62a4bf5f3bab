#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>

#include "es/accumulator/compare.hpp"
#include "es/accumulator/frame_directory.hpp"
#include "es/core/error.hpp"
#include "event_helpers.hpp"

namespace es::accumulator {
namespace {

using test::ev;
using test::kMs;

TEST(Compare, PictureHoldsOneTilePerSettingAndTime) {
  std::vector<LabelledSettings> rows(2);
  rows[0].label = "a";
  rows[0].settings = test::plain_settings(SliceMethod::time, 0.5);
  rows[1].label = "b";
  rows[1].settings = test::plain_settings(SliceMethod::number, 0.5);
  Events events;
  for (int i = 0; i < 100; ++i) events.push_back(ev(i * 10 * kMs, i % 20, i % 10, 1));
  const cv::Mat picture = compare_picture(rows, events, 20, 10, {200 * kMs, 500 * kMs, 900 * kMs}, 2);
  EXPECT_EQ(picture.type(), CV_8UC1);
  EXPECT_GE(picture.cols, 3 * 40);
  EXPECT_GE(picture.rows, 2 * 20);
}

// es-accumulate streams: the pictures and frame directories from a stream (small batches) are the
// ones from the same events in memory, byte for byte.
TEST(Compare, StreamedPicturesAndFramesAreTheInMemoryOnes) {
  std::vector<LabelledSettings> rows(3);
  rows[0].settings = test::plain_settings(SliceMethod::time, 0.5);
  rows[1].settings = test::plain_settings(SliceMethod::number, 0.5);
  rows[2].settings = test::plain_settings(SliceMethod::time_and_number, 0.5);
  for (LabelledSettings& row : rows) row.settings.event_window_size = 200;
  Events events;
  for (int i = 0; i < 3000; ++i) events.push_back(ev(i * kMs / 3, (i * 7) % 20, (i * 3) % 10, i % 2));
  const std::vector<Nanoseconds> times = {900 * kMs, 200 * kMs, 500 * kMs};
  const cv::Mat in_memory = compare_picture(rows, events, 20, 10, times, 2);
  const cv::Mat streamed =
      compare_picture(rows, [&] { return io::memory_event_stream(events, 37); }, 20, 10, times, 2);
  ASSERT_EQ(in_memory.size(), streamed.size());
  EXPECT_EQ(cv::countNonZero(in_memory != streamed), 0);

  const auto root = std::filesystem::temp_directory_path() / ("es_test_frames_" + std::to_string(::getpid()));
  auto slurp = [](const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  for (const LabelledSettings& row : rows) {
    std::filesystem::remove_all(root);
    const FrameRange range{100 * kMs, 800 * kMs};
    const FrameStatistics a = write_frame_directory(row.settings, events, 20, 10, range, root / "memory");
    const FrameStatistics b =
        write_frame_directory(row.settings, io::memory_event_stream(events, 37), 20, 10, range, root / "stream");
    EXPECT_EQ(a.frames, b.frames);
    EXPECT_EQ(a.events_used, b.events_used);
    ASSERT_GT(a.frames, 0u);
    for (const char* file : {"frames.txt", "stats.json", "frames/000000.png"}) {
      EXPECT_EQ(slurp(root / "memory" / file), slurp(root / "stream" / file)) << file;
    }
    char last[32];
    std::snprintf(last, sizeof last, "frames/%06zu.png", a.frames - 1);
    EXPECT_EQ(slurp(root / "memory" / last), slurp(root / "stream" / last));
  }
  std::filesystem::remove_all(root);
}

TEST(Compare, FileEntriesAreLabelledSettings) {
  const auto path = std::filesystem::temp_directory_path() / "es_test_compare.yaml";
  std::ofstream(path) << "compare:\n  - {label: small, event_window_size: 3000}\n"
                         "  - {label: keep, polarity: keep, neutral_potential: 0.5}\n";
  const auto rows = load_compare_file(path, AccumulatorSettings{});
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].label, "small");
  EXPECT_EQ(rows[0].settings.event_window_size, 3000);
  EXPECT_EQ(rows[1].settings.polarity, PolarityMode::keep);
  std::ofstream(path) << "compare:\n  - {label: bad, event_window: 3000}\n";
  try {
    load_compare_file(path, AccumulatorSettings{});
    FAIL() << "unknown key accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("event_window"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace es::accumulator
