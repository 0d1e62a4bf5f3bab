#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "es/sim/event_simulator.hpp"

namespace {

es::sim::EventSimulator one_pixel(double threshold, es::Nanoseconds refractory, std::mt19937_64& rng) {
  es::sim::EventSettings s;
  s.contrast_on = s.contrast_off = threshold;
  s.refractory = refractory;
  return es::sim::EventSimulator(1, 1, s, rng);
}

es::sim::EventSettings with_noise(double noise_rate_hz, int hot_pixels, double hot_pixel_rate_hz) {
  es::sim::EventSettings s;
  s.noise_rate_hz = noise_rate_hz;
  s.hot_pixels = hot_pixels;
  s.hot_pixel_rate_hz = hot_pixel_rate_hz;
  return s;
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
    if (i > 0) {
      EXPECT_LE(events[i - 1].t, events[i].t);
    }
    EXPECT_EQ(events[i].t % 1000, 0);
  }
  EXPECT_NEAR(static_cast<double>(on), 0.5 * events.size(), 5 * std::sqrt(0.25 * events.size()));
}

TEST(EventSimulator, ThresholdMismatchHasTheConfiguredSpread) {
  // A DAVIS240C-sized array: the sample mean and standard deviation of each polarity's
  // thresholds against the configured ones, within 5 standard errors (sd of a sample sd of n
  // normal values: sigma / sqrt(2 (n - 1))); ON and OFF drawn independently.
  es::sim::EventSettings s;
  s.contrast_on = 0.3;
  s.contrast_off = 0.2;
  s.contrast_sigma = 0.03;
  std::mt19937_64 rng(3);
  es::sim::EventSimulator sensor(240, 180, s, rng);
  const auto& on = sensor.thresholds_on();
  const auto& off = sensor.thresholds_off();
  const double n = static_cast<double>(on.size());
  auto mean = [&](const std::vector<double>& v) {
    double sum = 0;
    for (double x : v) sum += x;
    return sum / n;
  };
  const double on_mean = mean(on), off_mean = mean(off);
  double on_var = 0, off_var = 0, cov = 0;
  for (std::size_t i = 0; i < on.size(); ++i) {
    on_var += (on[i] - on_mean) * (on[i] - on_mean);
    off_var += (off[i] - off_mean) * (off[i] - off_mean);
    cov += (on[i] - on_mean) * (off[i] - off_mean);
  }
  const double on_sd = std::sqrt(on_var / (n - 1)), off_sd = std::sqrt(off_var / (n - 1));
  const double sd_error = s.contrast_sigma / std::sqrt(2 * (n - 1)), mean_error = s.contrast_sigma / std::sqrt(n);
  EXPECT_NEAR(on_sd, 0.03, 5 * sd_error);
  EXPECT_NEAR(off_sd, 0.03, 5 * sd_error);
  EXPECT_NEAR(on_mean, 0.3, 5 * mean_error);
  EXPECT_NEAR(off_mean, 0.2, 5 * mean_error);
  EXPECT_LT(std::abs(cov / std::sqrt(on_var * off_var)), 5 / std::sqrt(n));  // uncorrelated
}

TEST(EventSimulator, NoPixelFiresTwiceWithinTheRefractoryPeriod) {
  // Crossings, background activity and hot pixels together, all faster than the 1 ms period.
  es::sim::EventSettings s = with_noise(200, 5, 5000);
  s.contrast_on = s.contrast_off = 0.05;
  s.refractory = 1'000'000;
  const int w = 16, h = 12;
  std::mt19937_64 rng(11);
  es::sim::EventSimulator sensor(w, h, s, rng);
  std::vector<float> image(static_cast<std::size_t>(w * h));
  auto pattern = [&](double t) {
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) image[static_cast<std::size_t>(y * w + x)] = static_cast<float>(std::sin(0.7 * x + 0.3 * y - 40 * t));
  };
  pattern(0);
  sensor.reset(image, 0);
  es::Events events;
  for (int k = 1; k <= 2000; ++k) {  // 1 s in steps of 0.5 ms
    pattern(k * 5e-4);
    sensor.step(image, k * 500'000LL, events);
  }
  std::vector<es::Nanoseconds> last(static_cast<std::size_t>(w * h), -1'000'000'000LL);
  std::size_t hot_events = 0;
  for (const es::Event& e : events) {
    const std::size_t i = static_cast<std::size_t>(e.y * w + e.x);
    ASSERT_GE(e.t - last[i], s.refractory) << "pixel " << e.x << "," << e.y << " at " << e.t;
    last[i] = e.t;
    if (std::find(sensor.hot_pixels().begin(), sensor.hot_pixels().end(), static_cast<int>(i)) != sensor.hot_pixels().end()) ++hot_events;
  }
  EXPECT_GT(events.size(), 10000u);
  // The hot pixels would fire 5 x 5000 times without the period; with it, at most 1000 each.
  EXPECT_LE(hot_events, 5u * 1001u);
}

TEST(EventSimulator, HotPixelsFireAtTheirRateOnTopOfTheBackground) {
  const es::sim::EventSettings s = with_noise(0.5, 6, 300);
  const int w = 40, h = 30;
  std::mt19937_64 rng(5);
  es::sim::EventSimulator sensor(w, h, s, rng);
  ASSERT_EQ(sensor.hot_pixels().size(), 6u);
  std::vector<int> sorted = sensor.hot_pixels();
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(std::unique(sorted.begin(), sorted.end()), sorted.end());  // distinct
  const std::vector<float> still(static_cast<std::size_t>(w * h), 0.1f);
  sensor.reset(still, 0);
  es::Events events;
  for (int k = 1; k <= 200; ++k) sensor.step(still, k * 50'000'000LL, events);  // 10 s
  std::vector<double> count(static_cast<std::size_t>(w * h), 0);
  for (const es::Event& e : events) count[static_cast<std::size_t>(e.y * w + e.x)] += 1;
  double background = 0;
  for (std::size_t i = 0; i < count.size(); ++i) {
    const bool hot = std::find(sorted.begin(), sorted.end(), static_cast<int>(i)) != sorted.end();
    if (hot) {
      const double expected = (300 + 0.5) * 10;  // Poisson: sd = sqrt(expected)
      EXPECT_NEAR(count[i], expected, 5 * std::sqrt(expected)) << "hot pixel " << i;
    } else {
      background += count[i];
    }
  }
  const double expected = 0.5 * 10 * (w * h - 6);
  EXPECT_NEAR(background, expected, 5 * std::sqrt(expected));
  // No hot pixels unless asked for.
  es::sim::EventSettings none;
  std::mt19937_64 rng2(5);
  EXPECT_TRUE(es::sim::EventSimulator(w, h, none, rng2).hot_pixels().empty());
}

TEST(EventSimulator, RefractorySpreadHasTheConfiguredMeanAndSpread) {
  // Per-pixel periods of a DAVIS240C-sized array: sample mean and sd within 5 standard errors of
  // the configured ones, and the thresholds and hot pixels the same as without the spread.
  es::sim::EventSettings s = with_noise(0.05, 4, 100);
  s.contrast_sigma = 0.02;
  s.refractory = 1'800'000;
  es::sim::EventSettings without = s;
  s.refractory_sigma = 150'000;
  std::mt19937_64 rng_a(5), rng_b(5);
  es::sim::EventSimulator sensor(240, 180, s, rng_a), plain(240, 180, without, rng_b);
  const auto& periods = sensor.refractory_periods();
  ASSERT_EQ(periods.size(), 240u * 180u);
  EXPECT_TRUE(plain.refractory_periods().empty());
  const double n = static_cast<double>(periods.size());
  double sum = 0, squares = 0;
  for (es::Nanoseconds p : periods) sum += static_cast<double>(p);
  const double mean = sum / n;
  for (es::Nanoseconds p : periods) squares += (static_cast<double>(p) - mean) * (static_cast<double>(p) - mean);
  const double sd = std::sqrt(squares / (n - 1));
  EXPECT_NEAR(mean, 1.8e6, 5 * 1.5e5 / std::sqrt(n));
  EXPECT_NEAR(sd, 1.5e5, 5 * 1.5e5 / std::sqrt(2 * (n - 1)));
  EXPECT_EQ(sensor.thresholds_on(), plain.thresholds_on());
  EXPECT_EQ(sensor.thresholds_off(), plain.thresholds_off());
  EXPECT_EQ(sensor.hot_pixels(), plain.hot_pixels());
}

TEST(EventSimulator, EachPixelKeepsItsOwnRefractoryPeriod) {
  // Background activity far faster than the periods (1 ms +- 0.3 ms): no pixel fires twice within
  // its own period, and some pixels fire closer than the mean period (the spread is used).
  es::sim::EventSettings s = with_noise(20000, 0, 0);
  s.refractory = 1'000'000;
  s.refractory_sigma = 300'000;
  const int w = 8, h = 8;
  std::mt19937_64 rng(13);
  es::sim::EventSimulator sensor(w, h, s, rng);
  sensor.reset(std::vector<float>(static_cast<std::size_t>(w * h), 0.0f), 0);
  es::Events events;
  for (int k = 1; k <= 200; ++k) sensor.step(std::vector<float>(static_cast<std::size_t>(w * h), 0.0f), k * 1'000'000LL, events);
  std::vector<es::Nanoseconds> last(static_cast<std::size_t>(w * h), -1'000'000'000LL);
  es::Nanoseconds shortest = 1'000'000'000LL;
  for (const es::Event& e : events) {
    const std::size_t i = static_cast<std::size_t>(e.y * w + e.x);
    ASSERT_GE(e.t - last[i], sensor.refractory_periods()[i]) << "pixel " << e.x << "," << e.y << " at " << e.t;
    if (last[i] > 0) shortest = std::min(shortest, e.t - last[i]);
    last[i] = e.t;
  }
  EXPECT_GT(events.size(), 5000u);
  EXPECT_LT(shortest, 900'000);
}
