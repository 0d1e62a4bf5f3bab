// es-bench-io: how fast events come out of every form of a sequence, side by side: events.txt
// parsed in memory and from the file, the same file in a zip (deflated and stored), ROS bags
// (uncompressed and lz4; bz2 with --bz2), and the binary cache. Generates a synthetic ECD-like
// events.txt (absolute timestamps with 9 decimals, DAVIS240C coordinates, ~1 M events/s), writes
// the other forms from it (the deflated zip at level 6, --zip-level: the zip tool's default, so
// what downloaded archives hold), then times each reader through its event stream (batches
// counted, never collected), best of N. Prints figures; asserts nothing.
//
// Each line gives two figures: wall (elapsed time) and cpu (user + system time of every thread of
// the process, i.e. what the read costs in cores). The parse always runs in the calling thread; a
// deflated zip entry is inflated by default in a reader thread ("thread" column), which costs no
// less CPU but overlaps inflating with parsing: on an idle 2-core machine its wall figure is the
// one that shows the gain, on a loaded one wall time only measures the wait for a core.
#include <zip.h>

#include <algorithm>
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
#include "es/io/convert.hpp"
#include "es/io/dataset.hpp"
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

// `thread`: "yes" or "no" for a reader thread, "-" where there is none to have.
void print(const char* what, const char* thread, const Timing& timing, double million_events, double megabytes) {
  std::printf("%-44s %-6s wall %7.3f s %7.1f M events/s %8.1f MB/s | cpu %7.3f s %7.1f M events/s %8.1f MB/s\n",
              what, thread, timing.wall_s, million_events / timing.wall_s, megabytes / timing.wall_s, timing.cpu_s,
              million_events / timing.cpu_s, megabytes / timing.cpu_s);
}
void print(const char* what, const Timing& timing, double million_events, double megabytes) {
  print(what, "-", timing, million_events, megabytes);
}

// CPU time of the calling thread alone (the process's is every thread's).
double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Events through a dataset's stream: counted batch by batch, as es-info reads them.
std::size_t stream_count(const std::filesystem::path& path, const std::filesystem::path& cache_dir = {},
                         es::io::ReaderThread thread = es::io::ReaderThread::automatic) {
  const std::unique_ptr<es::io::Dataset> dataset = es::io::open_dataset(path, {}, thread);
  const std::unique_ptr<es::io::EventStream> stream = dataset->events(240, 180, cache_dir);
  es::Events batch;
  std::size_t n = 0;
  while (stream->next(batch)) n += batch.size();
  return n;
}

// `level` is the deflate level (1-9); stored entries ignore it.
void zip_events_txt(const std::filesystem::path& file, const std::filesystem::path& zip_path, bool deflate, int level) {
  int error = 0;
  zip_t* zip = zip_open(zip_path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &error);
  if (zip == nullptr) throw std::runtime_error("cannot create " + zip_path.string());
  zip_source_t* source = zip_source_file(zip, file.c_str(), 0, -1);
  const zip_int64_t index = zip_file_add(zip, "events.txt", source, ZIP_FL_OVERWRITE);
  zip_set_file_compression(zip, static_cast<zip_uint64_t>(index), deflate ? ZIP_CM_DEFLATE : ZIP_CM_STORE,
                           deflate ? static_cast<zip_uint32_t>(level) : 0);
  if (zip_close(zip) != 0) throw std::runtime_error("cannot write " + zip_path.string());
}

double megabytes(const std::filesystem::path& file) { return static_cast<double>(std::filesystem::file_size(file)) / 1e6; }

}  // namespace

int main(int argc, char** argv) {
  return es::run_tool("es-bench-io", [&] {
    CLI::App app{"Times events.txt parsing and binary cache loading"};
    std::size_t count = 30'000'000;
    int repeats = 3;
    std::filesystem::path work = std::filesystem::temp_directory_path() / "es-bench-io";
    app.add_option("--events", count, "number of synthetic events")->capture_default_str();
    std::filesystem::path from;
    app.add_option("--from", from,
                   "time the events of this events.txt (e.g. a twin's; DAVIS240C) instead of synthetic ones: "
                   "every form is written from them")
        ->check(CLI::ExistingFile);
    app.add_option("--repeats", repeats, "runs per figure; the best is printed")->capture_default_str();
    app.add_option("--work-dir", work, "scratch directory (removed afterwards)")->capture_default_str();
    // Level 6 is the zip tool's, zlib's and Python's zipfile's default, so what a downloaded archive
    // holds; level 1 (fastest to write) leaves ~25 % more work to the inflater per byte.
    int zip_level = 6;
    app.add_option("--zip-level", zip_level, "deflate level of the deflated zip (1-9; 6 is zip's default)")
        ->check(CLI::Range(1, 9))
        ->capture_default_str();
    bool bz2 = false;
    app.add_flag("--bz2", bz2, "also a bz2 bag (slow to write and to read: bzip2 runs at ~10-30 MB/s)");
    std::vector<std::string> forms = {"text", "zip", "bag", "cache"};
    app.add_option("--forms", forms, "forms to time: text, zip, bag, cache")
        ->delimiter(',')
        ->check(CLI::IsMember({"text", "zip", "bag", "cache"}))
        ->capture_default_str();
    if (const auto code = es::parse_flags(app, argc, argv)) return *code;
    auto timed = [&](const char* form) { return std::find(forms.begin(), forms.end(), form) != forms.end(); };

    std::filesystem::create_directories(work / "text");
    const auto events_txt = work / "text" / "events.txt";
    es::io::ReadOptions source;
    source.use_cache = false;
    const es::Events events = from.empty() ? synthetic_events(count, 1) : es::io::read_events(from, source);
    count = events.size();
    const double million = static_cast<double>(count) / 1e6;
    std::string formatted;
    Timing format;
    if (timed("text")) {
      format = best_of(repeats, [&] {
        formatted.clear();
        es::io::append_events_text(formatted, events.data(), events.size());
      });
    }
    std::string().swap(formatted);
    const Timing write = best_of(1, [&] { es::io::write_events(events_txt, events); });
    const double text_mb = static_cast<double>(std::filesystem::file_size(events_txt)) / 1e6;
    std::printf("events.txt: %zu events (%s), %.1f MB; best of %d; MB/s of the file each reader reads\n", count,
                from.empty() ? "synthetic" : from.c_str(), text_mb, repeats);
    std::printf("wall: elapsed time; cpu: user + system time of all the process's threads (cores used); thread: the\n"
                "bytes made in a reader thread (yes), by the caller (no), or no reader thread to have (-)\n");
    bool all = true;
    using es::io::ReaderThread;
    if (timed("text")) {
      print("format events (in memory)", format, million, text_mb);
      print("write_events (format, write, fsync)", write, million, text_mb);
      es::io::ReadOptions text_only;
      text_only.use_cache = false;
      text_only.reader_thread = ReaderThread::off;
      std::size_t parsed = 0;
      const std::string name = events_txt.string();
      std::string text;
      {
        std::ifstream in(events_txt, std::ios::binary);
        text.assign(std::istreambuf_iterator<char>(in), {});
      }
      // The parser alone, on text already in memory.
      const Timing parse_memory =
          best_of(repeats, [&] { parsed = es::io::parse_events_text(text, name, 240, 180).size(); });
      std::string().swap(text);
      print("text parse (in memory)", parse_memory, million, text_mb);
      const Timing parse_file = best_of(repeats, [&] { parsed = es::io::read_events(events_txt, text_only).size(); });
      print("text parse (read_events, file, no cache)", "no", parse_file, million, text_mb);
      all = all && parsed == count;
      for (const ReaderThread thread : {ReaderThread::off, ReaderThread::on}) {
        const Timing stream_text = best_of(repeats, [&] { parsed = stream_count(work / "text", {}, thread); });
        print("directory: events.txt stream", thread == ReaderThread::on ? "yes" : "no", stream_text, million, text_mb);
        all = all && parsed == count;
      }
    }

    if (timed("zip")) {
      // The default (ReaderThread::automatic) is a thread for the deflated entry, none for the stored.
      for (const bool deflate : {true, false}) {
        const auto zip = work / (deflate ? "deflated.zip" : "stored.zip");
        zip_events_txt(events_txt, zip, deflate, zip_level);
        for (const ReaderThread thread : {ReaderThread::off, ReaderThread::on}) {
          std::size_t n = 0;
          double caller_cpu_s = 1e300;
          const Timing timing = best_of(repeats, [&] {
            const double begin = thread_cpu_seconds();
            n = stream_count(zip, {}, thread);
            caller_cpu_s = std::min(caller_cpu_s, thread_cpu_seconds() - begin);
          });
          const bool is_default = (thread == ReaderThread::on) == deflate;
          const std::string what = (deflate ? "zip (deflated " + std::to_string(zip_level) + ")" : std::string("zip (stored)")) + ": events.txt entry" +
                                   (is_default ? " (default)" : "");
          print(what.c_str(), thread == ReaderThread::on ? "yes" : "no", timing, million, megabytes(zip));
          if (thread == ReaderThread::on) {
            // The two threads' shares of the CPU: on two idle cores the wall time approaches the larger.
            const double reader_cpu_s = std::max(timing.cpu_s - caller_cpu_s, 0.0);
            std::printf("%-51s caller (parse) cpu %.3f s, reader (bytes) cpu %.3f s: on 2 idle cores ~%.1f M events/s\n",
                        "", caller_cpu_s, reader_cpu_s, million / std::max(caller_cpu_s, reader_cpu_s));
          }
          all = all && n == count;
        }
        std::filesystem::remove(zip);
      }
    }

    if (timed("bag")) {
      std::vector<std::string> codecs = {"none", "lz4"};
      if (bz2) codecs.push_back("bz2");
      for (const std::string& codec : codecs) {
        es::io::BagWriteOptions options;
        options.compression = codec;
        const auto bag = work / ("events_" + codec + ".bag");
        const Timing write_bag =
            best_of(1, [&] { es::io::write_bag(*es::io::open_dataset(work / "text"), 240, 180, bag, options); });
        print(("bag write (" + codec + ", 10 ms EventArrays)").c_str(), write_bag, million, megabytes(bag));
        std::size_t n = 0;
        const Timing read_bag = best_of(repeats, [&] { n = stream_count(bag); });
        print(("bag (" + codec + "): /dvs/events stream").c_str(), read_bag, million, megabytes(bag));
        all = all && n == count;
        std::filesystem::remove(bag);
      }
    }

    if (timed("cache")) {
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
      std::size_t streamed = 0;
      const Timing cache_stream = best_of(repeats, [&] { streamed = stream_count(work / "text", cached.cache_dir); });
      print("cache stream (directory, cache hit)", cache_stream, million, cache_mb);
      all = all && loaded == count && streamed == count;
    }
    std::filesystem::remove_all(work);
    return all ? 0 : es::kExitFailure;
  });
}
