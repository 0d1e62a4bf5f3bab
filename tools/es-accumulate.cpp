// es-accumulate: an ECD sequence's events as accumulated frames, to look at. The events stream from
// the sequence (directory, zip or bag) in bounded memory, whatever its length.
//   es-accumulate SEQ_DIR --out DIR [--settings S.yaml] [--start S] [--end S] [--width W --height H]
//   es-accumulate SEQ_DIR --out DIR --compare compare.yaml --at 1.0,2.5 [--settings S.yaml]
// Settings: the catalog's for the sequence named by SEQ_DIR's basename (else accumulator_defaults
// with contribution 0.2 and N 10000), then --settings over them. Times are seconds in the
// sequence's own clock (as in events.txt).
#include <cstdio>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>

#include "es/core/cli.hpp"
#include "es/accumulator/compare.hpp"
#include "es/accumulator/frame_directory.hpp"
#include "es/core/atomic_file.hpp"
#include "es/core/error.hpp"
#include "es/core/paths.hpp"
#include "es/core/tool.hpp"
#include "es/io/catalog.hpp"
#include "es/io/dataset.hpp"
#include "es/io/sequence.hpp"
#include "es/io/sequence_sensor.hpp"

namespace {

es::Nanoseconds seconds_flag(const std::string& flag, const std::string& text) {
  es::Nanoseconds t = 0;
  if (!es::parse_seconds(text, t)) throw es::InputError(flag, "expected a time in seconds (e.g. 2.5), got \"" + text + "\"");
  return t;
}

std::vector<es::Nanoseconds> seconds_list_flag(const std::string& flag, const std::string& text) {
  std::vector<es::Nanoseconds> times;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) times.push_back(seconds_flag(flag, item));
  if (times.empty()) throw es::InputError(flag, "expected a comma-separated list of times in seconds");
  return times;
}

}  // namespace

int main(int argc, char** argv) {
  return es::run_tool("es-accumulate", [&] {
    CLI::App app{"Accumulates a sequence's events into frames (PNG, frames.txt, stats.json) or a comparison picture"};
    std::string sequence_dir, out_dir, settings_file, start_text, end_text, compare_file, at_text;
    std::string catalog_file = es::default_sequences_yaml().string();
    std::optional<int> width, height;
    app.add_option("SEQ_DIR", sequence_dir, "ECD-layout sequence directory (events.txt)")->required();
    app.add_option("--out", out_dir, "output directory")->required();
    app.add_option("--settings", settings_file, "YAML file with an accumulator: map over the sequence's defaults");
    app.add_option("--start", start_text, "t_0 of the frames, seconds (default: first event)");
    app.add_option("--end", end_text, "last frame time, seconds (default: last event)");
    app.add_option("--width", width, "sensor width when SEQ_DIR is not a catalog sequence (default 240)");
    app.add_option("--height", height, "sensor height when SEQ_DIR is not a catalog sequence (default 180)");
    es::add_catalog_flag(app, catalog_file);
    app.add_option("--compare", compare_file, "YAML list of labelled settings: writes OUT/compare.png instead");
    app.add_option("--at", at_text, "with --compare: comma-separated times in seconds, e.g. 1.0,2.5");
    if (const auto code = es::parse_flags(app, argc, argv)) return *code;
    if (!compare_file.empty() && at_text.empty()) throw es::InputError("--at", "--compare needs --at TIMES");

    const es::io::Catalog catalog = es::io::Catalog::load(catalog_file);
    es::accumulator::AccumulatorSettings settings = es::accumulator::settings_for_directory(catalog, sequence_dir);
    if (!settings_file.empty()) settings = es::accumulator::load_settings_file(settings_file, settings);

    const std::filesystem::path dir(sequence_dir);
    const es::io::SensorSize size =
        es::io::sensor_size_for(dir, catalog, width, height);
    es::io::ReadOptions options;
    options.width = size.width;
    options.height = size.height;
    options.topics = size.topics;
    options.require_events = true;
    options.load_events = false;
    const std::unique_ptr<es::io::Dataset> dataset =
        es::io::open_dataset(dir, options.topics, options.reader_thread);
    (void)es::io::read_sequence(*dataset, options);  // the other streams' errors, as before
    // The events stream from the file (bounded memory): a pass for their span and count, then one
    // per output (the second pass reads the binary cache the first one wrote).
    auto open_events = [&] { return dataset->events(options.width, options.height, es::io::event_cache_dir(options)); };

    if (!compare_file.empty()) {
      const auto rows = es::accumulator::load_compare_file(compare_file, settings);
      const cv::Mat picture = es::accumulator::compare_picture(rows, open_events, options.width, options.height,
                                                               seconds_list_flag("--at", at_text));
      std::vector<std::uint8_t> png;
      cv::imencode(".png", picture, png);
      const std::filesystem::path out = std::filesystem::path(out_dir) / "compare.png";
      es::write_file_atomic(out, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
      std::cout << out.string() << ": " << rows.size() << " settings x " << seconds_list_flag("--at", at_text).size()
                << " times\n";
      return 0;
    }

    std::size_t count = 0;
    es::accumulator::FrameRange range{0, 0};
    {
      const std::unique_ptr<es::io::EventStream> stream = open_events();
      es::Events batch;
      while (stream->next(batch)) {
        if (count == 0) range.t_start = batch.front().t;
        range.t_end = batch.back().t;
        count += batch.size();
      }
    }
    if (count == 0) throw es::InputError(dataset->where(dataset->events_name()), "no events");
    if (!start_text.empty()) range.t_start = seconds_flag("--start", start_text);
    if (!end_text.empty()) range.t_end = seconds_flag("--end", end_text);
    if (range.t_end < range.t_start) throw es::InputError("--end", "expected an end time after the start time, got " + end_text);
    const auto stats = es::accumulator::write_frame_directory(settings, open_events(), options.width, options.height,
                                                              range, out_dir);
    std::cout << out_dir << ": " << stats.frames << " frames (" << stats.repeated_frames << " repeated), "
              << stats.events_used << " of " << count << " events used, events per frame "
              << stats.events_per_frame_min << "/" << stats.events_per_frame_median << "/"
              << stats.events_per_frame_max << " (min/median/max)\n";
    return 0;
  });
}
