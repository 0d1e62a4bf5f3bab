#include <gtest/gtest.h>

#include <cmath>

#include "es/sim/event_simulator.hpp"

namespace {

es::sim::EventSimulator one_pixel(double threshold, es::Nanoseconds refractory, std::mt19937_64& rng) {
  es::sim::EventSettings s;
  s.contrast_on = s.contrast_off = threshold;
  s.refractory = refractory;
  return es::sim::EventSimulator(1, 1, s, rng);
}

}  // namespace

TEST(EventSimulator, RampGivesExactlyTheExpectedEvents) {
  // Log intensity rising 0.125 per 100 ms; threshold 0.25: an event every 200 ms, at 200, 400, ...
  std::mt19937_64 rng(1);
  auto pixel = one_pixel(0.25, 0, rng);
  pixel.reset({0.0f}, 0);
  es::Events events;
  for (int k = 1; k <= 10; ++k) pixel.step({0.125f * static_cast<float>(k)}, k * 100'000'000LL, events);
  ASSERT_EQ(events.size(), 5u);
  for (std::size_t i = 0; i < events.size(); ++i) {
    EXPECT_EQ(events[i].t, static_cast<es::Nanoseconds>(i + 1) * 200'000'000LL);
    EXPECT_EQ(events[i].polarity, 1);
  }
}

TEST(EventSimulator, CrossingsInsideOneStepAreInterpolatedToTheMicrosecond) {
  std::mt19937_64 rng(1);
  auto pixel = one_pixel(0.25, 0, rng);
  pixel.reset({0.5f}, 1'000'000);
  es::Events events;
  pixel.step({-0.5f}, 1'003'000, events);  // -1.0 over 3 us... crossings at 0.75, 1.5, 2.25, 3.0 us
  ASSERT_EQ(events.size(), 4u);
  const es::Nanoseconds expected[4] = {1'001'000, 1'002'000, 1'002'000, 1'003'000};  // rounded to us
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(events[static_cast<std::size_t>(i)].t, expected[i]);
    EXPECT_EQ(events[static_cast<std::size_t>(i)].polarity, 0);  // darker: OFF
  }
}

TEST(EventSimulator, PolarityFollowsTheSignAndAsymmetricThresholds) {
  es::sim::EventSettings s;
  s.contrast_on = 0.5;
  s.contrast_off = 0.25;
  std::mt19937_64 rng(1);
  es::sim::EventSimulator pixel(1, 1, s, rng);
  pixel.reset({0.0f}, 0);
  es::Events events;
  pixel.step({1.0f}, 1'000'000, events);  // up 1.0: two ON events
  pixel.step({0.0f}, 2'000'000, events);  // down 1.0 from reference 1.0: four OFF events
  ASSERT_EQ(events.size(), 6u);
  for (int i = 0; i < 2; ++i) EXPECT_EQ(events[static_cast<std::size_t>(i)].polarity, 1);
  for (int i = 2; i < 6; ++i) EXPECT_EQ(events[static_cast<std::size_t>(i)].polarity, 0);
  EXPECT_EQ(events[1].t, 1'000'000);
  EXPECT_EQ(events[2].t, 1'250'000);
}

TEST(EventSimulator, RefractoryPeriodDropsEventsTooSoonAfterTheLast) {
  // Crossings at 250, 500, 750, 1000 us; refractory 300 us keeps 250 and 750 only.
  std::mt19937_64 rng(1);
  auto pixel = one_pixel(0.25, 300'000, rng);
  pixel.reset({0.0f}, 0);
  es::Events events;
  pixel.step({1.0f}, 1'000'000, events);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].t, 250'000);
  EXPECT_EQ(events[1].t, 750'000);
}

TEST(EventSimulator, NoiseRateIsWithinStatisticalBounds) {
  es::sim::EventSettings s;
  s.noise_rate_hz = 10;
  std::mt19937_64 rng(7);
  es::sim::EventSimulator sensor(20, 20, s, rng);
  const std::vector<float> still(400, 0.3f);
  sensor.reset(still, 0);
  es::Events events;
  for (int k = 1; k <= 1000; ++k) sensor.step(still, k * 10'000'000LL, events);  // 10 s
  const double expected = 10.0 * 400 * 10, sigma = std::sqrt(expected);  // Poisson
  EXPECT_NEAR(static_cast<double>(events.size()), expected, 5 * sigma);
  std::size_t on = 0;
  for (std::size_t i = 0; i < events.size(); ++i) {
    on += events[i].polarity;
    if (i > 0) EXPECT_LE(events[i - 1].t, events[i].t);
    EXPECT_EQ(events[i].t % 1000, 0);
  }
  EXPECT_NEAR(static_cast<double>(on), 0.5 * events.size(), 5 * std::sqrt(0.25 * events.size()));
}

TEST(EventSimulator, ThresholdsSpreadAroundTheirMeans) {
  es::sim::EventSettings s;
  s.contrast_on = 0.3;
  s.contrast_off = 0.2;
  s.contrast_sigma = 0.03;
  std::mt19937_64 rng(3);
  es::sim::EventSimulator sensor(100, 100, s, rng);
  double on = 0, off = 0, on2 = 0;
  for (std::size_t i = 0; i < 10000; ++i) {
    on += sensor.thresholds_on()[i];
    off += sensor.thresholds_off()[i];
    on2 += std::pow(sensor.thresholds_on()[i] - 0.3, 2);
  }
  EXPECT_NEAR(on / 10000, 0.3, 0.002);
  EXPECT_NEAR(off / 10000, 0.2, 0.002);
  EXPECT_NEAR(std::sqrt(on2 / 10000), 0.03, 0.002);
}
