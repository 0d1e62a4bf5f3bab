#include <gtest/gtest.h>

#include <fstream>

#include "es/accumulator/compare.hpp"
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
