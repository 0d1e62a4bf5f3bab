// The window figures against independent computations: OpenCV's connected components, hand-made
// frames whose regions are known, and counts done by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include <opencv2/imgproc.hpp>

#include "es/realism/frame_statistics.hpp"

namespace {

using es::Event;
using es::realism::pixel_weighted_mean_size;
using es::realism::region_sizes;
using es::realism::window_figures;

std::vector<std::uint8_t> mask_from(const std::vector<const char*>& rows) {
  std::vector<std::uint8_t> mask;
  for (const char* row : rows)
    for (const char* c = row; *c != '\0'; ++c) mask.push_back(*c == '#' ? 1 : 0);
  return mask;
}

TEST(RegionSizes, HandMadeFrame) {
  // Three regions: 4 pixels joined through a diagonal, a vertical pair, a diagonal line of 3.
  const auto mask = mask_from({
      "##....#",
      "..#...#",
      "..#....",
      "....#..",
      ".....#.",
      "......#",
  });
  const auto sizes = region_sizes(mask, 7, 6);
  ASSERT_EQ(sizes.size(), 3u);
  EXPECT_EQ(sizes[0], 4u);  // (0,0) (1,0) (2,1) (2,2)
  EXPECT_EQ(sizes[1], 2u);  // (6,0) (6,1)
  EXPECT_EQ(sizes[2], 3u);  // the diagonal (4,3) (5,4) (6,5)
  EXPECT_DOUBLE_EQ(pixel_weighted_mean_size(sizes), (16.0 + 4.0 + 9.0) / 9.0);
}

TEST(RegionSizes, EqualsOpenCvEightConnectedComponents) {
  std::mt19937_64 rng(7);
  for (const double density : {0.1, 0.3, 0.45, 0.6}) {
    const int w = 61, h = 47;
    std::vector<std::uint8_t> mask(static_cast<std::size_t>(w * h));
    std::bernoulli_distribution on(density);
    for (auto& m : mask) m = on(rng) ? 1 : 0;
    cv::Mat1b image(h, w);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) image(y, x) = mask[static_cast<std::size_t>(y * w + x)];
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(image, labels, stats, centroids, 8, CV_32S);
    std::vector<std::size_t> expected;
    for (int k = 1; k < n; ++k) expected.push_back(static_cast<std::size_t>(stats.at<int>(k, cv::CC_STAT_AREA)));
    auto got = region_sizes(mask, w, h);
    std::sort(expected.begin(), expected.end());
    std::sort(got.begin(), got.end());
    EXPECT_EQ(got, expected) << "density " << density;
  }
}

TEST(WindowFigures, CountsByHand) {
  // 6 events on 3 pixels of a 4 x 3 sensor, 4 ON; pixels (0,0) and (1,1) touch diagonally.
  const std::vector<Event> events = {{1000, 0, 0, 1}, {2000, 0, 0, 0}, {3000, 1, 1, 1},
                                     {4000, 3, 2, 1}, {5000, 3, 2, 0}, {6000, 3, 2, 1}};
  const auto f = window_figures(events.data(), events.data() + events.size(), 4, 3);
  EXPECT_EQ(f.events, 6u);
  EXPECT_DOUBLE_EQ(f.event_rate_hz, 5.0 / 5e-6);
  EXPECT_DOUBLE_EQ(f.events_per_active_pixel, 2.0);
  EXPECT_DOUBLE_EQ(f.active_fraction, 3.0 / 12.0);
  EXPECT_DOUBLE_EQ(f.region_size_px, (4.0 + 1.0) / 3.0);
  EXPECT_DOUBLE_EQ(f.on_share, 4.0 / 6.0);
}

TEST(WindowFigures, EmptyWindowIsAllZero) {
  const std::vector<Event> none;
  const auto f = window_figures(none.data(), none.data(), 4, 3);
  EXPECT_EQ(f.events, 0u);
  EXPECT_EQ(f.active_fraction, 0.0);
}

}  // namespace
