// es-vio's draws are es-sweep's: the frame clock's offset and the first image of draw k of N.
#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "es/vio/draws.hpp"
#include "es/vio/run.hpp"

namespace {

TEST(VioDraws, DrawKOfNMovesTheFrameClockByKOverNOfAPeriodAndStartsAtImageK) {
  es::vio::RunOptions options;
  es::vio::set_draw(options, 0, 1, 0, 30);
  EXPECT_EQ(options.frame_clock_offset, 0);
  EXPECT_EQ(options.first_image, 0u);
  es::vio::set_draw(options, 3, 5, 0, 30);
  // 3/5 of 1/30 s, rounded down: 20,000,000 ns.
  EXPECT_EQ(options.frame_clock_offset, 20'000'000);
  EXPECT_EQ(options.first_image, 3u);
  es::vio::set_draw(options, 1, 3, 0, 30);
  EXPECT_EQ(options.frame_clock_offset, 11'111'111);  // floor(1e9 / 90)
}

TEST(VioDraws, ASeededDrawTakesTheSweepsSeededFraction) {
  es::vio::RunOptions options;
  const std::vector<double> fractions = es::vio::draw_fractions(4, 7);
  es::vio::set_draw(options, 2, 4, 7, 25);
  EXPECT_EQ(options.frame_clock_offset, static_cast<es::Nanoseconds>(std::floor(fractions[2] * 1e9 / 25)));
  EXPECT_EQ(options.frame_clock_offset, es::vio::draw_offset_ns(fractions[2], 25));
  EXPECT_GE(options.frame_clock_offset, 0);
  EXPECT_LT(options.frame_clock_offset, 40'000'000);
}

TEST(VioDraws, ADrawBeyondTheDrawsIsAnError) {
  es::vio::RunOptions options;
  EXPECT_THROW(es::vio::set_draw(options, 5, 5, 0, 30), std::invalid_argument);
}

}  // namespace
