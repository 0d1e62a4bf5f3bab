// Event frames reach the estimator at the mean time of the events they show; frames without new
// events keep the previous lag; the times handed on increase. Images come at their stamps.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "es/core/error.hpp"
#include "es/vio/frame_sources.hpp"

namespace es::vio {
namespace {

constexpr Nanoseconds kMs = 1'000'000;

Event ev(Nanoseconds t, int x) { return Event{t, static_cast<std::uint16_t>(x), 0, 1}; }

accumulator::AccumulatorSettings time_slices(double rate_hz, int no_motion_threshold) {
  accumulator::AccumulatorSettings s;
  s.slice_method = accumulator::SliceMethod::time;
  s.frame_rate_hz = rate_hz;
  s.no_motion_threshold = no_motion_threshold;
  s.event_contribution = 0.5;
  return s;
}

std::vector<Nanoseconds> times(accumulator::FrameGenerator& generator) {
  const FrameSource source = event_frame_source(generator);
  std::vector<Nanoseconds> t;
  FrameInput in;
  while (source(in)) {
    EXPECT_FALSE(in.gray.empty());
    t.push_back(in.t);
  }
  return t;
}

TEST(EventFrameSource, TimesFramesByTheMeanTimeOfTheirEvents) {
  // 100 ms slices from t0 = 0: [0,100) holds 0, 20, 40 ms; [100,200) holds 150, 190 ms.
  const Events events = {ev(0, 0), ev(20 * kMs, 1), ev(40 * kMs, 2), ev(150 * kMs, 3), ev(190 * kMs, 4), ev(200 * kMs, 5)};
  accumulator::FrameGenerator generator(time_slices(10, 0), events, 8, 1);
  EXPECT_EQ(times(generator), (std::vector<Nanoseconds>{20 * kMs, 170 * kMs}));
}

TEST(EventFrameSource, FramesWithoutNewEventsKeepThePreviousLag) {
  // [0,100): 60, 80 ms (lag 30 ms); [100,200) and [200,300) are empty; [300,400): 390 ms.
  const Events events = {ev(60 * kMs, 0), ev(80 * kMs, 1), ev(390 * kMs, 2), ev(500 * kMs, 3)};
  accumulator::FrameGenerator generator(time_slices(10, 0), events, 8, 1);
  // t0 is the first event (60 ms): frames at 160, 260, 360, 460 ms.
  EXPECT_EQ(times(generator), (std::vector<Nanoseconds>{70 * kMs, 170 * kMs, 270 * kMs, 390 * kMs}));
}

TEST(EventFrameSource, RepeatedFramesAdvanceByTheFramePeriod) {
  // No-motion threshold 2: the middle slice (one event) repeats the first frame's image.
  const Events events = {ev(0, 0), ev(20 * kMs, 1), ev(150 * kMs, 2), ev(210 * kMs, 3), ev(230 * kMs, 4), ev(300 * kMs, 5)};
  accumulator::FrameGenerator generator(time_slices(10, 2), events, 8, 1);
  // Lag of the first frame: 100 - 10 = 90 ms; the repeat at 200 ms keeps it; the third shows 220 ms.
  EXPECT_EQ(times(generator), (std::vector<Nanoseconds>{10 * kMs, 110 * kMs, 220 * kMs}));
}

TEST(EventFrameSource, TimesAlwaysIncrease) {
  // After a long gap the number slice still holds old events: its mean time may precede the
  // previous frame's time plus a period. The source never hands on a time out of order.
  accumulator::AccumulatorSettings s;
  s.slice_method = accumulator::SliceMethod::time_and_number;
  s.frame_rate_hz = 10;
  s.event_window_size = 4;
  const Events events = {ev(0, 0), ev(10 * kMs, 1), ev(20 * kMs, 2), ev(95 * kMs, 3), ev(590 * kMs, 4), ev(600 * kMs, 5)};
  accumulator::FrameGenerator generator(s, events, 8, 1);
  const std::vector<Nanoseconds> t = times(generator);
  ASSERT_EQ(t.size(), 6u);
  for (std::size_t k = 1; k < t.size(); ++k) EXPECT_GE(t[k], t[k - 1] + kMs) << k;
}

}  // namespace
}  // namespace es::vio

namespace es::vio {
namespace {

TEST(ImageFrameSource, DecodesImagesInOrderAtTheirStamps) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "es_image_frames";
  std::filesystem::create_directories(dir);
  std::vector<io::ImageEntry> images;
  for (int k = 0; k < 2; ++k) {
    const std::filesystem::path file = dir / ("frame_" + std::to_string(k) + ".png");
    cv::imwrite(file.string(), cv::Mat(3, 4, CV_8UC1, cv::Scalar(10 * (k + 1))));
    images.push_back({(k + 1) * kMs, file});
  }
  const FrameSource source = image_frame_source(images);
  FrameInput in;
  for (int k = 0; k < 2; ++k) {
    ASSERT_TRUE(source(in));
    EXPECT_EQ(in.t, (k + 1) * kMs);
    EXPECT_EQ(in.gray.type(), CV_8UC1);
    EXPECT_EQ(in.gray.at<std::uint8_t>(1, 1), 10 * (k + 1));
  }
  EXPECT_FALSE(source(in));
}

TEST(ImageFrameSource, AnUnreadableImageNamesItsFile) {
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "es_not_an_image.png";
  std::ofstream(file) << "not a png";
  const std::vector<io::ImageEntry> images = {{kMs, file}};
  const FrameSource source = image_frame_source(images);
  FrameInput in;
  try {
    source(in);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file.string());
  }
}

}  // namespace
}  // namespace es::vio
