// The potential surface against values computed by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "es/accumulator/accumulator.hpp"
#include "event_helpers.hpp"

namespace es::accumulator {
namespace {

using test::ev;
using test::kMs;

int byte_at(const Accumulator& a, int x, int y) {
  cv::Mat image;
  a.render(image);
  return image.at<std::uint8_t>(y, x);
}

TEST(Accumulator, TwoHalfContributionsSaturate) {
  // The example: contribution 0.5 in [0, 1]; one event gives round(127.5) = 128, two 255.
  Accumulator a(test::plain_settings(SliceMethod::number, 0.5), 4, 3);
  const Events one = {ev(0, 2, 1, 1)};
  a.accumulate(one.data(), one.data() + 1);
  EXPECT_EQ(byte_at(a, 2, 1), 128);
  EXPECT_EQ(byte_at(a, 0, 0), 0);
  a.accumulate(one.data(), one.data() + 1);
  EXPECT_EQ(byte_at(a, 2, 1), 255);
  EXPECT_FLOAT_EQ(a.potential(2, 1), 1.0f);
  a.reset();
  EXPECT_EQ(byte_at(a, 2, 1), 0);
}

TEST(Accumulator, RectifyCountsOffEventsAsOn) {
  AccumulatorSettings s = test::plain_settings(SliceMethod::number, 0.25);
  Accumulator a(s, 4, 3);
  const Events events = {ev(0, 1, 1, 0), ev(1, 1, 1, 0), ev(2, 1, 1, 1)};
  a.accumulate(events.data(), events.data() + events.size());
  EXPECT_FLOAT_EQ(a.potential(1, 1), 0.75f);
  EXPECT_EQ(byte_at(a, 1, 1), 191);  // round(191.25)
}

TEST(Accumulator, KeepSubtractsOffEventsAndClampsEachEvent) {
  AccumulatorSettings s = test::plain_settings(SliceMethod::number, 0.4);
  s.polarity = PolarityMode::keep;
  s.neutral_potential = 0.5;
  Accumulator a(s, 4, 3);
  const Events events = {ev(0, 0, 0, 1), ev(1, 0, 0, 1), ev(2, 0, 0, 1), ev(3, 0, 0, 0),  // pixel (0,0)
                         ev(4, 3, 2, 0), ev(5, 3, 2, 0)};                                  // pixel (3,2)
  a.accumulate(events.data(), events.data() + events.size());
  // 0.5 -> 0.9 -> 1 (clamped) -> 1 -> 0.6: clamping happens per event, not once at the end.
  EXPECT_NEAR(a.potential(0, 0), 0.6f, 1e-6);
  EXPECT_EQ(byte_at(a, 0, 0), 153);
  // 0.5 -> 0.1 -> 0 (clamped).
  EXPECT_FLOAT_EQ(a.potential(3, 2), 0.0f);
  EXPECT_EQ(byte_at(a, 3, 2), 0);
  EXPECT_EQ(byte_at(a, 1, 1), 128);  // neutral 0.5 is mid-grey
}

TEST(Accumulator, RectifyClampsAtMax) {
  Accumulator a(test::plain_settings(SliceMethod::number, 0.2), 2, 2);
  const Events events(9, ev(0, 1, 0, 1));
  a.accumulate(events.data(), events.data() + events.size());
  EXPECT_FLOAT_EQ(a.potential(1, 0), 1.0f);
  EXPECT_EQ(byte_at(a, 1, 0), 255);
}

TEST(Accumulator, ByteMappingUsesTheWholeRange) {
  // [-2, 2] from neutral 0: one event of 0.5 is round(255 * 2.5 / 4) = round(159.375) = 159.
  AccumulatorSettings s = test::plain_settings(SliceMethod::number, 0.5);
  s.min_potential = -2;
  s.max_potential = 2;
  Accumulator a(s, 2, 2);
  const Events events = {ev(0, 0, 1, 1)};
  a.accumulate(events.data(), events.data() + 1);
  EXPECT_EQ(byte_at(a, 0, 1), 159);
  EXPECT_EQ(byte_at(a, 1, 1), 128);  // round(127.5)
}

TEST(Accumulator, StepCountingMatchesTheFloatPathBitForBit) {
  // Step + rectify counts events; decay none runs the general float add-and-clamp. From a fresh
  // surface both must give the same bytes for any stream.
  std::mt19937_64 rng(7);
  for (double c : {0.2, 0.33, 0.07, 0.5}) {
    AccumulatorSettings step = test::plain_settings(SliceMethod::number, c);
    AccumulatorSettings none = step;
    none.decay_function = DecayFunction::none;
    Events events;
    for (int i = 0; i < 5000; ++i) {
      events.push_back(ev(i, static_cast<int>(rng() % 8), static_cast<int>(rng() % 6), static_cast<int>(rng() % 2)));
    }
    Accumulator counting(step, 8, 6), floating(none, 8, 6);
    counting.accumulate(events.data(), events.data() + events.size());
    floating.accumulate(events.data(), events.data() + events.size());
    cv::Mat a, b;
    counting.render(a);
    floating.render(b);
    EXPECT_EQ(cv::countNonZero(a != b), 0) << "contribution " << c;
  }
}

TEST(Accumulator, LinearDecayReachesNeutralInDecayParam) {
  // decay_param 1 s over [0, 1] from neutral 0: the rate is 1 per second.
  AccumulatorSettings s = test::plain_settings(SliceMethod::time, 0.5);
  s.decay_function = DecayFunction::linear;
  s.decay_param = 1.0;
  Accumulator a(s, 2, 2);
  const Events first = {ev(0, 0, 0, 1)}, second = {ev(200 * kMs, 0, 0, 1)};
  a.accumulate(first.data(), first.data() + 1);
  a.decay_to(100 * kMs);
  EXPECT_NEAR(a.potential(0, 0), 0.4f, 1e-6);
  // The second event decays the pixel to its own time first: 0.5 - 0.2 + 0.5 = 0.8.
  a.accumulate(second.data(), second.data() + 1);
  EXPECT_NEAR(a.potential(0, 0), 0.8f, 1e-6);
  a.decay_to(700 * kMs);
  EXPECT_NEAR(a.potential(0, 0), 0.3f, 1e-6);
  a.decay_to(2000 * kMs);
  EXPECT_EQ(a.potential(0, 0), 0.0f);  // never past neutral
}

TEST(Accumulator, LinearDecayRisesFromBelowNeutral) {
  // keep, neutral 0.5 in [0, 1]: the furthest a pixel can be is 0.5, reached back in decay_param.
  AccumulatorSettings s = test::plain_settings(SliceMethod::time, 0.4);
  s.polarity = PolarityMode::keep;
  s.neutral_potential = 0.5;
  s.decay_function = DecayFunction::linear;
  s.decay_param = 0.5;
  Accumulator a(s, 2, 2);
  const Events off = {ev(0, 1, 1, 0)};
  a.accumulate(off.data(), off.data() + 1);  // 0.1
  a.decay_to(250 * kMs);                      // rate 1 per s: +0.25
  EXPECT_NEAR(a.potential(1, 1), 0.35f, 1e-6);
  a.decay_to(1000 * kMs);
  EXPECT_EQ(a.potential(1, 1), 0.5f);
}

TEST(Accumulator, ExponentialDecayFollowsItsTimeConstant) {
  AccumulatorSettings s = test::plain_settings(SliceMethod::time, 0.5);
  s.decay_function = DecayFunction::exponential;
  s.decay_param = 0.1;
  Accumulator a(s, 2, 2);
  const Events first = {ev(0, 1, 0, 1)}, second = {ev(50 * kMs, 1, 0, 1)};
  a.accumulate(first.data(), first.data() + 1);
  a.decay_to(100 * kMs);
  EXPECT_NEAR(a.potential(1, 0), 0.5 * std::exp(-1.0), 1e-6);
  a.decay_to(300 * kMs);
  EXPECT_NEAR(a.potential(1, 0), 0.5 * std::exp(-3.0), 1e-6);

  Accumulator b(s, 2, 2);
  b.accumulate(first.data(), first.data() + 1);
  b.accumulate(second.data(), second.data() + 1);  // 0.5 e^-0.5 + 0.5 at 50 ms
  b.decay_to(150 * kMs);
  EXPECT_NEAR(b.potential(1, 0), (0.5 * std::exp(-0.5) + 0.5) * std::exp(-1.0), 1e-6);
}

TEST(Accumulator, ExponentialDecayTowardMidGrey) {
  AccumulatorSettings s = test::plain_settings(SliceMethod::time, 0.25);
  s.polarity = PolarityMode::keep;
  s.neutral_potential = 0.5;
  s.decay_function = DecayFunction::exponential;
  s.decay_param = 0.2;
  Accumulator a(s, 2, 2);
  const Events on = {ev(0, 0, 1, 1)};
  a.accumulate(on.data(), on.data() + 1);
  a.decay_to(200 * kMs);
  EXPECT_NEAR(a.potential(0, 1), 0.5 + 0.25 * std::exp(-1.0), 1e-6);
}

}  // namespace
}  // namespace es::accumulator
