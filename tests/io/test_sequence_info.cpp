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

}  // namespace
}  // namespace es::io
