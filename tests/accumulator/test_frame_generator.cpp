// Slicing against frames computed by hand or by brute force on tiny streams.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <string>

#include "es/accumulator/frame_generator.hpp"
#include "event_helpers.hpp"

namespace es::accumulator {
namespace {

using test::ev;

TEST(MeanEventTime, IsTheExactMeanOfTheTimesAndNoneForNoEvents) {
  // Times near 2^62 ns: a sum of the times themselves would overflow, and doubles would round.
  const Nanoseconds base = Nanoseconds{1} << 62;
  const Events events = {ev(base + 1, 0, 0, 1), ev(base + 2, 0, 0, 1), ev(base + 4, 0, 0, 1), ev(base + 9, 0, 0, 1)};
  EXPECT_EQ(mean_event_time(events.data(), events.data() + events.size(), -1), base + 4);  // 16 / 4
  EXPECT_EQ(mean_event_time(events.data(), events.data() + 3, -1), base + 2);  // 7 / 3, rounded down
  EXPECT_EQ(mean_event_time(events.data(), events.data(), -1), -1);
}
using test::kMs;

std::vector<Frame> all_frames(FrameGenerator& generator) {
  std::vector<Frame> frames;
  Frame f;
  while (generator.next(f)) frames.push_back(f);
  return frames;
}

int px(const Frame& f, int x, int y) { return f.image.at<std::uint8_t>(y, x); }

// Events every 10 ms, each at its own pixel (x = i % 16, y = i / 16), starting at t = 5 ms.
Events spread_events(int count) {
  Events events;
  for (int i = 0; i < count; ++i) events.push_back(ev(5 * kMs + i * 10 * kMs, i % 16, i / 16, 1));
  return events;
}

TEST(FrameGenerator, TimeAndNumberFramesAreRegularWithTheLatestNEvents) {
  AccumulatorSettings s = test::plain_settings(SliceMethod::time_and_number, 0.5);
  s.frame_rate_hz = 20;  // 50 ms
  s.event_window_size = 7;
  const Events events = spread_events(40);  // 5 ms .. 395 ms
  FrameGenerator generator(s, events, 16, 3);
  const std::vector<Frame> frames = all_frames(generator);
  const Nanoseconds t0 = events.front().t;
  ASSERT_EQ(frames.size(), 7u);  // t_k = 5 ms + k 50 ms <= 395 ms
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const Nanoseconds tk = t0 + static_cast<Nanoseconds>(k + 1) * 50 * kMs;
    EXPECT_EQ(frames[k].t, tk);
    // Brute force: the events strictly before t_k, the last 7 of them.
    std::vector<int> before;
    for (int i = 0; i < static_cast<int>(events.size()); ++i) {
      if (events[static_cast<std::size_t>(i)].t < tk) before.push_back(i);
    }
    std::set<int> lit(before.size() > 7 ? before.end() - 7 : before.begin(), before.end());
    EXPECT_EQ(frames[k].events_in_slice, lit.size());
    for (int i = 0; i < static_cast<int>(events.size()); ++i) {
      EXPECT_EQ(px(frames[k], i % 16, i / 16), lit.count(i) ? 128 : 0) << "frame " << k << " event " << i;
    }
  }
  EXPECT_EQ(frames[0].events_in_slice, 5u);  // fewer than N exist: all of them
  EXPECT_EQ(frames[1].events_in_slice, 7u);
  EXPECT_EQ(generator.events_used(), 35u);  // every event before the last frame time, 355 ms
}

TEST(FrameGenerator, TimeSlicesAreDisjointIntervals) {
  AccumulatorSettings s = test::plain_settings(SliceMethod::time, 0.5);
  s.frame_rate_hz = 10;
  // t_0 = 0; frames at 100, 200, 300 ms. An event exactly at 100 ms belongs to the second slice.
  const Events events = {ev(0, 0, 0, 1), ev(99 * kMs, 1, 0, 1), ev(100 * kMs, 2, 0, 1), ev(250 * kMs, 3, 0, 0),
                         ev(300 * kMs, 0, 1, 1)};
  FrameGenerator generator(s, events, 4, 2);
  const std::vector<Frame> frames = all_frames(generator);
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[0].t, 100 * kMs);
  EXPECT_EQ(frames[2].t, 300 * kMs);
  EXPECT_EQ(frames[0].events_in_slice, 2u);
  EXPECT_EQ(frames[1].events_in_slice, 1u);
  EXPECT_EQ(frames[2].events_in_slice, 1u);
  // Step decay: each frame shows its slice only.
  EXPECT_EQ(px(frames[0], 0, 0), 128);
  EXPECT_EQ(px(frames[0], 1, 0), 128);
  EXPECT_EQ(px(frames[0], 2, 0), 0);
  EXPECT_EQ(px(frames[1], 0, 0), 0);
  EXPECT_EQ(px(frames[1], 2, 0), 128);
  EXPECT_EQ(px(frames[2], 3, 0), 128);
  EXPECT_EQ(px(frames[2], 2, 0), 0);
}

TEST(FrameGenerator, NumberSlicesAreStampedWithTheirLastEvent) {
  AccumulatorSettings s = test::plain_settings(SliceMethod::number, 0.5);
  s.event_window_size = 3;
  const Events events = {ev(10, 0, 0, 1), ev(20, 0, 0, 1), ev(35, 1, 0, 1), ev(36, 1, 0, 1),
                         ev(80, 2, 0, 1), ev(900, 2, 0, 1), ev(901, 3, 0, 1)};
  FrameGenerator generator(s, events, 4, 1);
  const std::vector<Frame> frames = all_frames(generator);
  ASSERT_EQ(frames.size(), 2u);  // the 7th event alone makes no frame
  EXPECT_EQ(frames[0].t, 35);
  EXPECT_EQ(frames[1].t, 900);
  EXPECT_EQ(px(frames[0], 0, 0), 255);
  EXPECT_EQ(px(frames[0], 1, 0), 128);
  EXPECT_EQ(px(frames[1], 0, 0), 0);
  EXPECT_EQ(px(frames[1], 1, 0), 128);
  EXPECT_EQ(px(frames[1], 2, 0), 255);
  EXPECT_EQ(generator.events_used(), 6u);
}

TEST(FrameGenerator, NoMotionRepeatsThePreviousFrame) {
  AccumulatorSettings s = test::plain_settings(SliceMethod::time, 0.5);
  s.frame_rate_hz = 10;
  s.no_motion_threshold = 3;
  // Intervals [0,100) 4 events, [100,200) 1 event, [200,300) 3 events; t_end 300 ms.
  const Events events = {ev(0, 0, 0, 1),        ev(10 * kMs, 1, 0, 1),  ev(20 * kMs, 2, 0, 1),
                         ev(30 * kMs, 3, 0, 1), ev(150 * kMs, 0, 1, 1), ev(210 * kMs, 1, 1, 1),
                         ev(220 * kMs, 2, 1, 1), ev(230 * kMs, 3, 1, 1), ev(300 * kMs, 3, 1, 1)};
  FrameGenerator generator(s, events, 4, 2);
  const std::vector<Frame> frames = all_frames(generator);
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_FALSE(frames[0].repeated);
  EXPECT_TRUE(frames[1].repeated);
  EXPECT_FALSE(frames[2].repeated);
  EXPECT_EQ(frames[1].events_in_interval, 1u);
  EXPECT_EQ(frames[1].events_in_slice, 0u);
  EXPECT_EQ(frames[1].t, 200 * kMs);
  EXPECT_EQ(frames[0].content_t, 15 * kMs);  // mean of 0, 10, 20, 30 ms
  EXPECT_EQ(frames[1].content_t, frames[0].content_t);  // a repeat shows the same instant
  EXPECT_EQ(frames[2].content_t, 220 * kMs);
  EXPECT_EQ(cv::countNonZero(frames[0].image != frames[1].image), 0);
  EXPECT_EQ(px(frames[1], 0, 1), 0);  // the lone event is not shown
  EXPECT_EQ(px(frames[2], 1, 1), 128);
  EXPECT_EQ(px(frames[2], 0, 0), 0);
  EXPECT_EQ(generator.events_used(), 7u);
}

TEST(FrameGenerator, KeepCancelsAReversingEdgeWhereRectifyShowsIt) {
  // The paper's Figure 7: an edge passes a pixel and comes back, so the pixel sees ON then OFF.
  // keep (neutral mid-grey) sums them to neutral and the edge disappears; rectify shows it.
  AccumulatorSettings rectify = test::plain_settings(SliceMethod::number, 0.25);
  rectify.event_window_size = 4;
  AccumulatorSettings keep = rectify;
  keep.polarity = PolarityMode::keep;
  keep.neutral_potential = 0.5;
  const Events events = {ev(1, 1, 0, 1), ev(2, 2, 0, 1), ev(3, 2, 0, 0), ev(4, 1, 0, 0)};
  FrameGenerator r(rectify, events, 4, 1), k(keep, events, 4, 1);
  Frame fr, fk;
  ASSERT_TRUE(r.next(fr));
  ASSERT_TRUE(k.next(fk));
  EXPECT_EQ(px(fr, 1, 0), 128);  // 0.5
  EXPECT_EQ(px(fr, 0, 0), 0);    // background
  EXPECT_EQ(px(fk, 1, 0), px(fk, 0, 0));  // edge pixel equals the background
  EXPECT_EQ(px(fk, 2, 0), 128);
}

TEST(FrameGenerator, NonStepDecayAddsEachEventOnce) {
  // time_and_number windows overlap when few events arrive; without step decay an event already in
  // the potentials must not be added again by the next frame.
  AccumulatorSettings s = test::plain_settings(SliceMethod::time_and_number, 0.25);
  s.decay_function = DecayFunction::none;
  s.frame_rate_hz = 10;
  s.event_window_size = 100;
  const Events events = {ev(0, 0, 0, 1), ev(50 * kMs, 1, 0, 1), ev(150 * kMs, 1, 0, 1), ev(250 * kMs, 2, 0, 1)};
  FrameGenerator generator(s, events, 4, 1);
  const std::vector<Frame> frames = all_frames(generator);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[1].events_in_slice, 3u);
  EXPECT_EQ(px(frames[1], 0, 0), 64);   // 0.25, once
  EXPECT_EQ(px(frames[1], 1, 0), 128);  // 0.5
}

TEST(FrameGenerator, ExponentialDecayCarriesAcrossFrames) {
  AccumulatorSettings s = test::plain_settings(SliceMethod::time, 0.8);
  s.decay_function = DecayFunction::exponential;
  s.decay_param = 0.1;
  s.frame_rate_hz = 10;
  const Events events = {ev(0, 0, 0, 1), ev(200 * kMs, 1, 0, 1)};
  FrameGenerator generator(s, events, 2, 1);
  const std::vector<Frame> frames = all_frames(generator);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(px(frames[0], 0, 0), static_cast<int>(std::lround(255 * 0.8 * std::exp(-1.0))));
  EXPECT_EQ(px(frames[1], 0, 0), static_cast<int>(std::lround(255 * 0.8 * std::exp(-2.0))));
  EXPECT_EQ(px(frames[1], 1, 0), 0);  // at 200 ms: the next slice
}

TEST(FrameGenerator, ExplicitRangeStartsFramesAtTStart) {
  AccumulatorSettings s = test::plain_settings(SliceMethod::time_and_number, 0.5);
  s.frame_rate_hz = 10;
  s.event_window_size = 2;
  const Events events = spread_events(40);
  FrameGenerator generator(s, events, 16, 3, 100 * kMs, 300 * kMs);
  const std::vector<Frame> frames = all_frames(generator);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].t, 200 * kMs);
  EXPECT_EQ(frames[1].t, 300 * kMs);
  EXPECT_EQ(frames[0].events_in_slice, 2u);
}

TEST(FrameGenerator, ASliceWarpDrawsTheMovedEventsAtTheSlicesMeanTime) {
  AccumulatorSettings s = test::plain_settings(SliceMethod::time_and_number, 0.5);
  s.frame_rate_hz = 20;  // 50 ms
  s.event_window_size = 3;
  const Events events = spread_events(12);  // 5 .. 115 ms, one per pixel along row 0
  FrameGenerator plain(s, events, 16, 3);
  const std::vector<Frame> expected = all_frames(plain);

  // The warp sees each slice and its mean time; it moves every event one row down, and drops the
  // one at x = 0 (as a warp drops what it moves off the sensor).
  std::vector<Nanoseconds> refs;
  FrameGenerator warped(s, events, 16, 3);
  warped.set_slice_warp([&refs](const Event* begin, const Event* end, Nanoseconds t_ref, Events& out) {
    refs.push_back(t_ref);
    out.clear();
    for (const Event* e = begin; e != end; ++e)
      if (e->x != 0) out.push_back(ev(e->t, e->x, e->y + 1, e->polarity));
  });
  const std::vector<Frame> frames = all_frames(warped);
  ASSERT_EQ(frames.size(), expected.size());
  ASSERT_EQ(refs.size(), frames.size());
  for (std::size_t k = 0; k < frames.size(); ++k) {
    EXPECT_EQ(refs[k], frames[k].content_t) << "frame " << k;
    EXPECT_EQ(frames[k].content_t, expected[k].content_t);
    EXPECT_EQ(frames[k].events_in_slice, expected[k].events_in_slice);
    for (int x = 0; x < 16; ++x) {
      EXPECT_EQ(px(frames[k], x, 0), 0);
      EXPECT_EQ(px(frames[k], x, 1), x == 0 ? 0 : px(expected[k], x, 0)) << "frame " << k << " x " << x;
    }
  }

  // An identity warp gives the plain frames, byte for byte.
  FrameGenerator same(s, events, 16, 3);
  same.set_slice_warp([](const Event* begin, const Event* end, Nanoseconds, Events& out) { out.assign(begin, end); });
  const std::vector<Frame> again = all_frames(same);
  for (std::size_t k = 0; k < again.size(); ++k) EXPECT_EQ(cv::norm(again[k].image, expected[k].image, cv::NORM_INF), 0);

  s.decay_function = DecayFunction::linear;
  FrameGenerator linear(s, events, 16, 3);
  EXPECT_THROW(linear.set_slice_warp([](const Event*, const Event*, Nanoseconds, Events&) {}), std::invalid_argument);
}

TEST(FrameGenerator, RejectsEventsItCannotPlace) {
  const AccumulatorSettings s = test::plain_settings(SliceMethod::time, 0.5);
  EXPECT_THROW(FrameGenerator(s, Events{ev(0, 4, 0, 1)}, 4, 1), std::invalid_argument);
  EXPECT_THROW(FrameGenerator(s, Events{ev(0, 0, 1, 1)}, 4, 1), std::invalid_argument);
  EXPECT_THROW(FrameGenerator(s, Events{ev(0, 0, 0, 2)}, 4, 1), std::invalid_argument);
  EXPECT_THROW(FrameGenerator(s, Events{ev(5, 0, 0, 1), ev(4, 0, 0, 1)}, 4, 1), std::invalid_argument);
  const Events none;
  FrameGenerator empty(s, none, 4, 1);
  Frame f;
  EXPECT_FALSE(empty.next(f));
}

TEST(FrameStatistics, CountsAndMedian) {
  const FrameStatistics s = frame_statistics({false, true, false, false, false}, {4, 0, 10, 2, 7}, 23);
  EXPECT_EQ(s.frames, 5u);
  EXPECT_EQ(s.repeated_frames, 1u);
  EXPECT_EQ(s.events_used, 23u);
  EXPECT_EQ(s.events_per_frame_min, 2u);
  EXPECT_EQ(s.events_per_frame_max, 10u);
  EXPECT_EQ(s.events_per_frame_median, 5.5);
}

}  // namespace
}  // namespace es::accumulator

namespace es::accumulator {
namespace {

// A seeded random stream on a 12x8 sensor, with bursts and pauses so slices vary in size.
Events random_stream(std::uint64_t seed, int count) {
  std::mt19937_64 rng(seed);
  Events events;
  Nanoseconds t = 1'000'000'000;
  for (int i = 0; i < count; ++i) {
    t += (i / 50) % 3 == 0 ? static_cast<Nanoseconds>(rng() % (4 * kMs)) : static_cast<Nanoseconds>(rng() % 200'000);
    events.push_back(ev(t, static_cast<int>(rng() % 12), static_cast<int>(rng() % 8), static_cast<int>(rng() % 2)));
  }
  return events;
}

// Brute force for step decay with rectify and a contribution exact in binary: a pixel is
// min(1, count * c) over the events with index in [begin, end).
cv::Mat brute_force_frame(const Events& events, std::size_t begin, std::size_t end, double c) {
  cv::Mat counts = cv::Mat::zeros(8, 12, CV_32SC1);
  for (std::size_t i = begin; i < end; ++i) counts.at<int>(events[i].y, events[i].x) += 1;
  cv::Mat image(8, 12, CV_8UC1);
  for (int y = 0; y < 8; ++y) {
    for (int x = 0; x < 12; ++x) image.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(std::lround(255 * std::min(1.0, counts.at<int>(y, x) * c)));
  }
  return image;
}

TEST(FrameGenerator, EveryMethodMatchesBruteForceOnARandomStream) {
  const Events events = random_stream(11, 3000);
  for (SliceMethod method : {SliceMethod::time_and_number, SliceMethod::time, SliceMethod::number}) {
    AccumulatorSettings s = test::plain_settings(method, 0.25);
    s.frame_rate_hz = 40;
    s.event_window_size = 37;
    FrameGenerator generator(s, events, 12, 8);
    Frame frame;
    std::size_t k = 0;
    while (generator.next(frame)) {
      ++k;
      std::size_t begin = 0, end = 0;
      if (method == SliceMethod::number) {
        begin = (k - 1) * 37;
        end = k * 37;
        EXPECT_EQ(frame.t, events[end - 1].t);
      } else {
        const Nanoseconds tk = events.front().t + static_cast<Nanoseconds>(k) * 25 * kMs;
        EXPECT_EQ(frame.t, tk);
        for (const Event& e : events) end += e.t < tk ? 1 : 0;
        if (method == SliceMethod::time) {
          for (const Event& e : events) begin += e.t < tk - 25 * kMs ? 1 : 0;
        } else {
          begin = end > 37 ? end - 37 : 0;
        }
      }
      ASSERT_EQ(frame.events_in_slice, end - begin) << to_string(method) << " frame " << k;
      // The content time is the slice's mean event time (in long double: exact at this size).
      long double sum = 0;
      for (std::size_t i = begin; i < end; ++i) sum += static_cast<long double>(events[i].t);
      const Nanoseconds mean = end > begin ? static_cast<Nanoseconds>(sum / static_cast<long double>(end - begin)) : frame.t;
      EXPECT_NEAR(static_cast<double>(frame.content_t), static_cast<double>(mean), 1.0) << to_string(method) << " frame " << k;
      EXPECT_EQ(cv::countNonZero(frame.image != brute_force_frame(events, begin, end, 0.25)), 0)
          << to_string(method) << " frame " << k;
    }
    EXPECT_GT(k, 10u) << to_string(method);
  }
}

TEST(FrameGenerator, SameInputsGiveIdenticalFrames) {
  const Events events = random_stream(3, 2000);
  AccumulatorSettings s = test::plain_settings(SliceMethod::time_and_number, 0.3);
  s.decay_function = DecayFunction::exponential;
  s.polarity = PolarityMode::keep;
  s.neutral_potential = 0.5;
  FrameGenerator a(s, events, 12, 8), b(s, events, 12, 8);
  Frame fa, fb;
  while (a.next(fa)) {
    ASSERT_TRUE(b.next(fb));
    EXPECT_EQ(fa.t, fb.t);
    EXPECT_EQ(cv::countNonZero(fa.image != fb.image), 0);
  }
  EXPECT_FALSE(b.next(fb));
}

}  // namespace
}  // namespace es::accumulator

namespace es::accumulator {
namespace {

// Streamed in small batches, the generator must hold only what later frames show and still give
// the frames of the whole stream in one batch (itself checked against brute force above).
void expect_same_frames(FrameGenerator& whole, FrameGenerator& streamed, const std::string& what) {
  Frame a, b;
  std::size_t k = 0;
  while (whole.next(a)) {
    ASSERT_TRUE(streamed.next(b)) << what << " frame " << k;
    EXPECT_EQ(a.t, b.t) << what << " frame " << k;
    EXPECT_EQ(a.content_t, b.content_t) << what << " frame " << k;
    EXPECT_EQ(a.repeated, b.repeated) << what << " frame " << k;
    EXPECT_EQ(a.events_in_slice, b.events_in_slice) << what << " frame " << k;
    EXPECT_EQ(a.events_in_interval, b.events_in_interval) << what << " frame " << k;
    ASSERT_EQ(cv::countNonZero(a.image != b.image), 0) << what << " frame " << k;
    ++k;
  }
  EXPECT_FALSE(streamed.next(b)) << what;
  EXPECT_EQ(whole.events_used(), streamed.events_used()) << what;
  EXPECT_GT(k, 5u) << what;
}

TEST(FrameGenerator, SmallBatchesGiveTheFramesOfTheWholeStream) {
  const Events events = random_stream(5, 4000);
  for (SliceMethod method : {SliceMethod::time_and_number, SliceMethod::time, SliceMethod::number}) {
    for (DecayFunction decay : {DecayFunction::step, DecayFunction::linear, DecayFunction::exponential}) {
      AccumulatorSettings s = test::plain_settings(method, 0.25);
      s.decay_function = decay;
      s.decay_param = 0.05;
      s.frame_rate_hz = 40;
      s.event_window_size = 37;
      s.no_motion_threshold = 20;
      for (std::size_t batch : {std::size_t{1}, std::size_t{7}, std::size_t{500}}) {
        const std::string what = to_string(method) + " decay " + std::to_string(static_cast<int>(decay)) + " batch " +
                                 std::to_string(batch);
        FrameGenerator whole(s, events, 12, 8);
        FrameGenerator streamed(s, io::memory_event_stream(events, batch), 12, 8);
        expect_same_frames(whole, streamed, what);
        // An explicit range starting inside the stream (events before t_start still show in
        // time_and_number frames).
        const Nanoseconds t_start = events[1500].t + 3, t_end = events[3000].t;
        FrameGenerator whole_range(s, events, 12, 8, t_start, t_end);
        FrameGenerator streamed_range(s, io::memory_event_stream(events, batch), 12, 8, t_start, t_end);
        expect_same_frames(whole_range, streamed_range, what + " range");
        EXPECT_EQ(streamed.events_read(), events.size()) << what;
      }
    }
  }
}

TEST(FrameGenerator, HoldsOnlyTheEventsLaterFramesShow) {
  // 1 M events at 1 M/s, 30 Hz frames of the latest 5000: ~33,000 events per frame interval.
  Events events;
  std::mt19937_64 rng(7);
  for (int i = 0; i < 1'000'000; ++i)
    events.push_back(ev(1'000'000'000 + i * 1000LL, static_cast<int>(rng() % 12), static_cast<int>(rng() % 8), 1));
  AccumulatorSettings s = test::plain_settings(SliceMethod::time_and_number, 0.25);
  s.frame_rate_hz = 30;
  s.event_window_size = 5000;
  const std::size_t batch = 4096;
  FrameGenerator generator(s, io::memory_event_stream(events, batch), 12, 8);
  Frame frame;
  std::size_t frames = 0;
  while (generator.next(frame)) ++frames;
  EXPECT_EQ(frames, 29u);
  EXPECT_EQ(generator.events_read(), events.size());
  // What one frame needs (its interval, the window before it, one batch read past it), at most
  // twice over, plus the batch being added.
  const std::size_t per_frame = 1'000'000 / 30 + 1 + 5000;
  EXPECT_LE(generator.peak_buffered(), 2 * (per_frame + batch) + batch);
}

TEST(FrameGenerator, RejectsAStreamedEventItCannotPlaceWhenItIsPulled) {
  const AccumulatorSettings s = test::plain_settings(SliceMethod::time, 0.5);
  Events events;
  for (int i = 0; i < 100; ++i) events.push_back(ev(i * kMs, 0, 0, 1));
  events.push_back(ev(50 * kMs, 0, 0, 1));  // older than the one before it
  FrameGenerator generator(s, io::memory_event_stream(events, 10), 4, 1);
  Frame f;
  EXPECT_THROW(
      {
        while (generator.next(f)) {
        }
      },
      std::invalid_argument);
}

}  // namespace
}  // namespace es::accumulator
