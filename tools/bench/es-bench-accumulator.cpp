// es-bench-accumulator: events/s of the accumulator, per decay function, on one core.
//   inner loop        Accumulator::accumulate over 1 M events (no slicing, no 8-bit image)
//   frame production  FrameGenerator at 30 Hz, time_and_number, N events: what the estimator pays
// The stream is synthetic: edges sweeping a DAVIS240C sensor at ~1 M events/s (events cluster on
// lines, as real ones do). Prints figures, best of the repeats; asserts nothing.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <random>

#include <CLI/CLI.hpp>

#include "es/core/cli.hpp"
#include "es/accumulator/frame_generator.hpp"
#include "es/core/tool.hpp"
#include "bench_timing.hpp"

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
    if (const auto code = es::parse_flags(app, argc, argv)) return *code;
    const es::Events events = sweeping_edges(count, 42);
    std::printf("%zu events, %.1f s of stream, %dx%d\n", events.size(), es::to_seconds(events.back().t), kWidth,
                kHeight);
    // Frame production events/s counts the events the frames used (N per frame at most); the
    // real-time factor is seconds of stream turned into frames per second. Figures are per second
    // of this (single-threaded) process's CPU time (wall-clock figures in brackets: lower when the cores are shared).
    std::printf("%-12s %-8s %26s %28s %10s %10s\n", "decay", "polarity", "inner loop ev/s [wall]",
                "frame production ev/s [wall]", "frames/s", "real-time");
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
        // Short runs, many of them: on shared cores the fastest one is the one nobody interrupted.
        const std::size_t chunk = std::min<std::size_t>(events.size(), 1'000'000);
        const es::bench::Timing inner = es::bench::best_of(10 * repeats, [&] {
          accumulator.reset();
          accumulator.accumulate(events.data(), events.data() + chunk);
        });
        std::size_t frames = 0, events_used = 0;
        const es::bench::Timing production = es::bench::best_of(repeats, [&] {
          es::accumulator::FrameGenerator generator(settings, events, kWidth, kHeight);
          es::accumulator::Frame frame;
          frames = 0;
          while (generator.next(frame)) ++frames;
          events_used = generator.events_used();
        });
        const double n = static_cast<double>(chunk), used = static_cast<double>(events_used);
        std::printf("%-12s %-8s %15.3g [%8.3g] %17.3g [%8.3g] %10.0f %9.0fx\n", es::accumulator::to_string(decay).c_str(),
                    es::accumulator::to_string(polarity).c_str(), n / inner.cpu_s, n / inner.wall_s,
                    used / production.cpu_s, used / production.wall_s, static_cast<double>(frames) / production.cpu_s,
                    es::to_seconds(events.back().t - events.front().t) / production.cpu_s);
      }
    }
    return 0;
  });
}
