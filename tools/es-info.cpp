// es-info SEQ: what a sequence holds (a directory of the ECD layout, a .zip of one, or a ROS bag):
// files or topics, counts, time spans, event rates, sensor size, calibration, as text or as one JSON
// object (--json). Events are streamed, never held: memory stays bounded on any length.
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "es/core/cli.hpp"
#include "es/core/paths.hpp"
#include "es/core/tool.hpp"
#include "es/io/catalog.hpp"
#include "es/io/dataset.hpp"
#include "es/io/sequence.hpp"
#include "es/io/sequence_info.hpp"
#include "es/io/sequence_sensor.hpp"

namespace {

// The dataset's streams by their names in its form, and whether each is there.
std::vector<std::pair<std::string, bool>> streams_of(const es::io::Dataset& d) {
  return {{d.events_name(), d.has_events()}, {d.imu_name(), d.has_imu()}, {d.groundtruth_name(), d.has_groundtruth()},
          {d.images_name(), d.has_images()}, {d.calib_name(), d.has_calib()}};
}

nlohmann::json span_json(const std::optional<es::io::StreamSpan>& span) {
  if (!span) return nullptr;
  return {{"count", span->count},
          {"t_start_s", es::to_seconds(span->t_start)},
          {"t_end_s", es::to_seconds(span->t_end)},
          {"duration_s", span->duration_s()},
          {"rate_hz", span->rate_hz()}};
}

nlohmann::json camera_json(const std::optional<es::PinholeRadtan>& c, const char* source) {
  if (!c) return nullptr;
  return {{"source", source}, {"model", "pinhole-radtan"}, {"fx", c->fx}, {"fy", c->fy}, {"cx", c->cx},
          {"cy", c->cy}, {"k1", c->k1}, {"k2", c->k2}, {"p1", c->p1}, {"p2", c->p2}, {"k3", c->k3}};
}

void print_span(const char* name, const std::optional<es::io::StreamSpan>& span, const char* unit) {
  if (!span) {
    std::printf("%-12s none\n", name);
    return;
  }
  std::printf("%-12s %zu %s, %s .. %s s (%.3f s, %.1f Hz)\n", name, span->count, unit,
              es::format_seconds(span->t_start).c_str(), es::format_seconds(span->t_end).c_str(), span->duration_s(),
              span->rate_hz());
}

}  // namespace

int main(int argc, char** argv) {
  return es::run_tool("es-info", [&] {
    CLI::App app{"Summarize a sequence: an ECD-layout directory, a .zip of one, or a ROS bag"};
    std::filesystem::path dir;
    bool json = false, no_cache = false;
    std::filesystem::path cache_dir;
    std::filesystem::path sequences_yaml = es::default_sequences_yaml();
    std::optional<int> width, height;
    app.add_option("SEQ", dir, "sequence: directory (events.txt, imu.txt, groundtruth.txt, ...), .zip of one, or .bag")
        ->required();
    app.add_flag("--json", json, "print one JSON object instead of the text report");
    app.add_flag("--no-cache", no_cache, "read the events from the sequence; neither read nor write the binary cache");
    app.add_option("--cache-dir", cache_dir, "binary event cache directory (default: user cache dir/events)");
    app.add_option("--width", width, "sensor width (default: the catalog sensor of SEQ_DIR's name, else 240)");
    app.add_option("--height", height, "sensor height (default: the catalog sensor of SEQ_DIR's name, else 180)");
    es::add_catalog_flag(app, sequences_yaml)->capture_default_str();
    if (const auto code = es::parse_flags(app, argc, argv)) return *code;

    const es::io::Catalog catalog = es::io::Catalog::load(sequences_yaml);
    const es::io::SequenceEntry* entry = es::io::catalog_entry_for(dir, catalog);
    const es::io::SensorSize size = es::io::sensor_size_for(dir, catalog, width, height);
    es::io::ReadOptions options;
    options.width = size.width;
    options.height = size.height;
    options.use_cache = !no_cache;
    options.cache_dir = cache_dir;
    options.topics = size.topics;
    es::io::Sequence seq;
    const es::io::SequenceInfo info = es::io::summarize_sequence_streaming(dir, options, seq);
    const std::unique_ptr<es::io::Dataset> dataset = es::io::open_dataset(dir, size.topics);
    const auto streams = streams_of(*dataset);
    const std::size_t events = info.events ? info.events->count : 0;
    std::optional<es::PinholeRadtan> camera = seq.calib;
    const std::string calib_name = dataset->calib_name();
    const char* camera_source = calib_name.c_str();
    if (!camera) {
      camera = es::io::camera_for(dir, catalog, size);
      camera_source = "sequences.yaml";
    }

    if (json) {
      nlohmann::json out;
      out["dir"] = std::filesystem::absolute(dir).lexically_normal().string();
      out["format"] = es::io::format_name(dataset->format());
      out["sequence"] = entry ? nlohmann::json(entry->name) : nlohmann::json(nullptr);
      out["sensor"] = entry ? nlohmann::json(entry->sensor) : nlohmann::json(nullptr);
      nlohmann::json files;
      for (const auto& [name, present] : streams) files[name] = present;
      out["files"] = files;
      out["missing_files"] = seq.missing_files;
      out["width"] = size.width;
      out["height"] = size.height;
      out["events"] = events;
      out["imu_samples"] = seq.imu.size();
      out["groundtruth_poses"] = seq.groundtruth.size();
      out["images"] = seq.images.size();
      out["t_start_s"] = es::to_seconds(info.t_start);
      out["t_end_s"] = es::to_seconds(info.t_end);
      out["duration_s"] = es::to_seconds(info.t_end - info.t_start);
      out["event_rate_mean_hz"] = info.event_rate_mean_hz;
      out["event_rate_peak_hz"] = info.event_rate_peak_hz;
      out["event_rate_peak_window_s"] = 0.033;
      out["streams"] = {{"events", span_json(info.events)},
                        {"imu", span_json(info.imu)},
                        {"groundtruth", span_json(info.groundtruth)},
                        {"images", span_json(info.images)}};
      out["calibration"] = camera_json(camera, camera_source);
      std::cout << out.dump(2) << "\n";
      return 0;
    }

    std::printf("sequence    %s (%s)%s%s\n", dir.string().c_str(), es::io::format_name(dataset->format()),
                entry ? "  (catalog: " : "", entry ? (entry->name + ", " + entry->sensor + ")").c_str() : "");
    std::printf(dataset->format() == es::io::DatasetFormat::bag ? "topics     " : "files      ");
    for (const auto& [name, present] : streams) std::printf(" %s:%s", name.c_str(), present ? "yes" : "MISSING");
    std::printf("\nsensor      %dx%d\n", size.width, size.height);
    print_span("events", info.events, "events");
    if (info.events) {
      std::printf("event rate  mean %.0f ev/s, peak %.0f ev/s (33 ms windows)\n", info.event_rate_mean_hz,
                  info.event_rate_peak_hz);
    }
    print_span("imu", info.imu, "samples");
    print_span("groundtruth", info.groundtruth, "poses");
    print_span("images", info.images, "frames");
    std::printf("span        %s .. %s s (%.3f s)\n", es::format_seconds(info.t_start).c_str(),
                es::format_seconds(info.t_end).c_str(), es::to_seconds(info.t_end - info.t_start));
    if (camera) {
      std::printf("camera      pinhole-radtan (%s): fx %.6g fy %.6g cx %.6g cy %.6g k1 %.6g k2 %.6g p1 %.6g p2 %.6g k3 %.6g\n",
                  camera_source, camera->fx, camera->fy, camera->cx, camera->cy, camera->k1, camera->k2, camera->p1,
                  camera->p2, camera->k3);
    } else {
      std::printf("camera      none (no %s, no catalog sensor)\n", calib_name.c_str());
    }
    return 0;
  });
}
