// The event-rate summary against brute force.
#include <random>

#include <gtest/gtest.h>

#include "es/io/sequence_info.hpp"

namespace es::io {
namespace {

std::size_t brute_force_max_in_window(const Events& events, Nanoseconds window) {
  std::size_t best = 0;
  for (const Event& start : events) {
    std::size_t n = 0;
    for (const Event& e : events) n += e.t >= start.t && e.t < start.t + window;
    best = std::max(best, n);
  }
  return best;
}

TEST(SequenceInfo, MaxEventsInWindowMatchesBruteForce) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    Events events;
    Nanoseconds t = 0;
    for (int i = 0; i < 300; ++i) {
      t += static_cast<Nanoseconds>(rng() % (trial % 2 ? 50 : 5));  // bursts and equal stamps
      events.push_back({t, 0, 0, 0});
    }
    for (Nanoseconds window : {1, 10, 33, 200}) {
      EXPECT_EQ(max_events_in_window(events, window), brute_force_max_in_window(events, window));
    }
  }
  EXPECT_EQ(max_events_in_window({}, 10), 0u);
}

TEST(SequenceInfo, SpansAndRates) {
  Sequence seq;
  for (Nanoseconds i = 0; i < 11; ++i) seq.events.push_back({1'000'000'000 + i * 100'000'000, 0, 0, 0});
  seq.imu = {{500'000'000, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()},
             {3'000'000'000, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}};
  const SequenceInfo info = summarize_sequence(seq, 250'000'000);
  ASSERT_TRUE(info.events && info.imu);
  EXPECT_FALSE(info.groundtruth || info.images);
  EXPECT_EQ(info.t_start, 500'000'000);
  EXPECT_EQ(info.t_end, 3'000'000'000);
  EXPECT_DOUBLE_EQ(info.event_rate_mean_hz, 10.0);  // 10 intervals in 1 s
  EXPECT_DOUBLE_EQ(info.event_rate_peak_hz, 3 / 0.25);  // 1.0, 1.1, 1.2 within [1.0, 1.25)
  EXPECT_DOUBLE_EQ(info.events->rate_hz(), 10.0);
  EXPECT_DOUBLE_EQ(info.imu->rate_hz(), 1 / 2.5);
}

TEST(SequenceInfo, PeakRateIsNeverBelowTheMean) {
  // 30,000 events over 11 ms, shorter than one 33 ms window: the peak was 30000 / 0.033 = 0.91 M/s
  // against a mean of 2.73 M/s. A window longer than the events reports their mean.
  Sequence seq;
  for (int i = 0; i < 30000; ++i) seq.events.push_back({1'000'000'000 + i * 11'000'000LL / 29999, 0, 0, 0});
  SequenceInfo info = summarize_sequence(seq);
  EXPECT_NEAR(info.event_rate_mean_hz, 29999 / 0.011, 1e-3);
  EXPECT_GE(info.event_rate_peak_hz, info.event_rate_mean_hz);
  EXPECT_DOUBLE_EQ(info.event_rate_peak_hz, info.event_rate_mean_hz);
  // Two bursts 50 ms apart: no 33 ms window holds more than one, so the sliding peak (1000 / 33 ms)
  // is below the mean (1999 / 50 ms); the mean is reported.
  seq.events.clear();
  for (int burst = 0; burst < 2; ++burst)
    for (int i = 0; i < 1000; ++i) seq.events.push_back({burst * 50'000'000LL + i, 0, 0, 0});
  info = summarize_sequence(seq);
  EXPECT_DOUBLE_EQ(info.event_rate_peak_hz, info.event_rate_mean_hz);
  // A real burst inside a long sequence: the densest window wins.
  seq.events.clear();
  for (int i = 0; i < 1000; ++i) seq.events.push_back({i * 1'000'000LL, 0, 0, 0});  // 1 kHz for 1 s
  for (int i = 0; i < 500; ++i) seq.events.push_back({1'000'000'000LL + i * 1000, 0, 0, 0});  // 500 in 0.5 ms
  info = summarize_sequence(seq);
  EXPECT_DOUBLE_EQ(info.event_rate_peak_hz, (500 + 32) / 0.033);  // 0.968 .. 0.999 s and the burst
  EXPECT_GT(info.event_rate_peak_hz, info.event_rate_mean_hz);
}

TEST(SequenceInfo, TheStreamingMeterMatchesTheWholeSequence) {
  std::mt19937_64 rng(3);
  Events events;
  Nanoseconds t = 0;
  for (int i = 0; i < 5000; ++i) events.push_back({t += static_cast<Nanoseconds>(rng() % 20000), 0, 0, 0});
  EventRateMeter whole(33'000'000), pieces(33'000'000);
  whole.add(events.data(), events.size());
  for (std::size_t begin = 0; begin < events.size(); begin += 777) {
    pieces.add(events.data() + begin, std::min<std::size_t>(777, events.size() - begin));
  }
  EXPECT_EQ(pieces.max_in_window(), whole.max_in_window());
  EXPECT_EQ(pieces.max_in_window(), brute_force_max_in_window(events, 33'000'000));
  EXPECT_EQ(pieces.span()->count, events.size());
  EXPECT_DOUBLE_EQ(pieces.peak_hz(), whole.peak_hz());
}

}  // namespace
}  // namespace es::io
