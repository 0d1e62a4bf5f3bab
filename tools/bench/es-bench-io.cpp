// es-bench-io: how fast events.txt is parsed from text and loaded from the binary cache.
// Generates a synthetic ECD-like events.txt (absolute timestamps with 9 decimals, DAVIS240C
// coordinates, a few hundred thousand to a few million events per second), then times each path,
// best of N, on one core. Prints figures; asserts nothing.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>


#include <CLI/CLI.hpp>

#include "bench_timing.hpp"
#include "es/core/cli.hpp"
#include "es/core/tool.hpp"
#include "es/io/event_cache.hpp"
#include "es/io/events_text.hpp"
#include "es/io/sequence.hpp"

namespace {

es::Events synthetic_events(std::size_t count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> x(0, 239), y(0, 179), p(0, 1);
  // Gaps of 0-2 us on average ~1 M events/s, ECD's usual rate; equal stamps occur as in real data.
  std::uniform_int_distribution<es::Nanoseconds> gap(0, 2000);
  es::Events events(count);
  es::Nanoseconds t = 1468941032275531768;
  for (auto& e : events) {
    t += gap(rng);
    e = {t, static_cast<std::uint16_t>(x(rng)), static_cast<std::uint16_t>(y(rng)), static_cast<std::uint8_t>(p(rng))};
  }
  return events;
}

// Wall-clock and CPU seconds of the fastest run. The machine is shared: CPU time (user + system of
// this single-threaded process) is the figure for "one core"; wall time includes waiting for it.
using es::bench::best_of;
using es::bench::Timing;

void print(const char* what, const Timing& timing, double million_events, double megabytes) {
  std::printf("%-44s wall %7.3f s %7.1f M events/s %8.1f MB/s | cpu %7.3f s %7.1f M events/s %8.1f MB/s\n", what,
              timing.wall_s, million_events / timing.wall_s, megabytes / timing.wall_s, timing.cpu_s,
              million_events / timing.cpu_s, megabytes / timing.cpu_s);
}

}  // namespace

int main(int argc, char** argv) {
  return es::run_tool("es-bench-io", [&] {
    CLI::App app{"Times events.txt parsing and binary cache loading"};
    std::size_t count = 30'000'000;
    int repeats = 3;
    std::filesystem::path work = std::filesystem::temp_directory_path() / "es-bench-io";
    app.add_option("--events", count, "number of synthetic events")->capture_default_str();
    app.add_option("--repeats", repeats, "runs per figure; the best is printed")->capture_default_str();
    app.add_option("--work-dir", work, "scratch directory (removed afterwards)")->capture_default_str();
    if (const auto code = es::parse_flags(app, argc, argv)) return *code;

    std::filesystem::create_directories(work);
    const auto events_txt = work / "events.txt";
    const es::Events events = synthetic_events(count, 1);
    std::string formatted;
    const Timing format = best_of(repeats, [&] {
      formatted.clear();
      es::io::append_events_text(formatted, events.data(), events.size());
    });
    std::string().swap(formatted);
    const Timing write = best_of(1, [&] { es::io::write_events(events_txt, events); });
    const double text_mb = static_cast<double>(std::filesystem::file_size(events_txt)) / 1e6;
    const double million = static_cast<double>(count) / 1e6;
    std::printf("events.txt: %zu events, %.1f MB; best of %d; MB/s of events.txt for text, of the cache file for it\n",
                count, text_mb, repeats);
    print("format events (in memory)", format, million, text_mb);
    print("write_events (format, write, fsync)", write, million, text_mb);

    es::io::ReadOptions text_only;
    text_only.use_cache = false;
    std::size_t parsed = 0;
    const std::string name = events_txt.string();
    std::string text;
    {
      std::ifstream in(events_txt, std::ios::binary);
      text.assign(std::istreambuf_iterator<char>(in), {});
    }
    // The parser alone, on text already in memory.
    const Timing parse_memory = best_of(repeats, [&] { parsed = es::io::parse_events_text(text, name, 240, 180).size(); });
    std::string().swap(text);
    print("text parse (in memory)", parse_memory, million, text_mb);
    const Timing parse_file = best_of(repeats, [&] { parsed = es::io::read_events(events_txt, text_only).size(); });
    print("text parse (read_events, file, no cache)", parse_file, million, text_mb);

    es::io::ReadOptions cached;
    cached.cache_dir = work / "cache";
    const auto key = es::io::event_cache_key(events_txt, cached.width, cached.height);
    const auto cache_file = es::io::event_cache_file(cached.cache_dir, key);
    const Timing cache_write = best_of(1, [&] { es::io::write_event_cache(cache_file, key, events); });
    const double cache_mb = static_cast<double>(std::filesystem::file_size(cache_file)) / 1e6;
    print("cache write", cache_write, million, cache_mb);
    std::size_t loaded = 0;
    const Timing load = best_of(repeats, [&] { loaded = es::io::read_events(events_txt, cached).size(); });
    print("cache load (read_events, cache hit)", load, million, cache_mb);
    std::filesystem::remove_all(work);
    return parsed == count && loaded == count ? 0 : es::kExitFailure;
  });
}
