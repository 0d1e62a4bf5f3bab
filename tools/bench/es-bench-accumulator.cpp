// es-bench-accumulator: events/s of the accumulator, per decay function, on one core.
//   inner loop        Accumulator::accumulate over the whole stream (no slicing, no 8-bit image)
//   frame production  FrameGenerator at 30 Hz, time_and_number, N events: what the estimator pays
// The stream is synthetic: edges sweeping a DAVIS240C sensor at ~1 M events/s (events cluster on
// lines, as real ones do). Prints figures, best of the repeats; asserts nothing.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>

#include <CLI/CLI.hpp>

#include "es/accumulator/frame_generator.hpp"
#include "es/core/tool.hpp"

namespace {

constexpr int kWidth = 240, kHeight = 180;

es::Events sweeping_edges(std::size_t count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> jitter(0.0, 1.0);
  es::Events events;
  events.reserve(count);
  es::Nanoseconds t = 0;
  while (events.size() < count) {
    // A vertical or horizontal edge at a position that sweeps across the sensor once per second.
    const double phase = es::to_seconds(t) - static_cast<double>(static_cast<long long>(es::to_seconds(t)));
    const bool vertical = (events.size() / 4096) % 2 == 0;
    const double along = unit(rng);
    const double across = phase * (vertical ? kWidth : kHeight) + jitter(rng);
    const int x = std::clamp(static_cast<int>(vertical ? across : along * kWidth), 0, kWidth - 1);
    const int y = std::clamp(static_cast<int>(vertical ? along * kHeight : across), 0, kHeight - 1);
    t += static_cast<es::Nanoseconds>(2000 * unit(rng));
    events.push_back({t, static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y),
                      static_cast<std::uint8_t>(unit(rng) < 0.5)});
  }
  return events;
}

template <typename Body>
double fastest_run_seconds(int repeats, Body body) {
  double fastest = 1e300;
  for (int r = 0; r < repeats; ++r) {
    const auto begin = std::chrono::steady_clock::now();
    body();
    fastest = std::min(fastest, std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count());
  }
  return fastest;
}

}  // namespace

int main(int argc, char** argv) {
  return es::run_tool("es-bench-accumulator", [&] {
    CLI::App app{"Accumulator speed in events/s, per decay function"};
    std::size_t count = 20'000'000;
    int repeats = 3;
    long long window = 10000;
    app.add_option("--events", count, "synthetic events (about 1 M per second of stream)");
    app.add_option("--repeats", repeats, "runs per figure; the fastest is printed");
    app.add_option("--window", window, "event_window_size N for frame production");
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return app.exit(e);
    }
    const es::Events events = sweeping_edges(count, 42);
    std::printf("%zu events, %.1f s of stream, %dx%d\n", events.size(), es::to_seconds(events.back().t), kWidth,
                kHeight);
    // Frame production events/s counts the events the frames used (N per frame at most); the
    // real-time factor is seconds of stream turned into frames per second of wall time.
    std::printf("%-12s %-9s %16s %22s %10s %16s\n", "decay", "polarity", "inner loop ev/s", "frame production ev/s",
                "frames/s", "real-time factor");
    using es::accumulator::DecayFunction;
    using es::accumulator::PolarityMode;
    for (DecayFunction decay :
         {DecayFunction::step, DecayFunction::none, DecayFunction::linear, DecayFunction::exponential}) {
      for (PolarityMode polarity : {PolarityMode::rectify, PolarityMode::keep}) {
        es::accumulator::AccumulatorSettings settings;
        settings.decay_function = decay;
        settings.polarity = polarity;
        settings.event_window_size = window;
        if (polarity == PolarityMode::keep) settings.neutral_potential = 0.5;

        es::accumulator::Accumulator accumulator(settings, kWidth, kHeight);
        const double inner_s = fastest_run_seconds(repeats, [&] {
          accumulator.reset();
          accumulator.accumulate(events.data(), events.data() + events.size());
        });
        std::size_t frames = 0, events_used = 0;
        const double frames_s = fastest_run_seconds(repeats, [&] {
          es::accumulator::FrameGenerator generator(settings, events, kWidth, kHeight);
          es::accumulator::Frame frame;
          frames = 0;
          while (generator.next(frame)) ++frames;
          events_used = generator.events_used();
        });
        std::printf("%-12s %-9s %16.3g %22.3g %10.0f %16.0f\n", es::accumulator::to_string(decay).c_str(),
                    es::accumulator::to_string(polarity).c_str(), static_cast<double>(events.size()) / inner_s,
                    static_cast<double>(events_used) / frames_s, static_cast<double>(frames) / frames_s,
                    es::to_seconds(events.back().t - events.front().t) / frames_s);
      }
    }
    return 0;
  });
}
