// es-info SEQ_DIR: what an ECD-layout sequence directory holds (files, counts, time spans, event
// rates, sensor size, calibration), as text or as one JSON object (--json).
#include <cstdio>
#include <iostream>
#include <optional>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "es/core/cli.hpp"
#include "es/core/paths.hpp"
#include "es/core/tool.hpp"
#include "es/io/catalog.hpp"
#include "es/io/sequence.hpp"
#include "es/io/sequence_info.hpp"
#include "es/io/sequence_sensor.hpp"

namespace {

constexpr const char* kLayout[] = {"events.txt", "imu.txt", "groundtruth.txt", "images.txt", "calib.txt"};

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
    CLI::App app{"Summarize an ECD-layout sequence directory"};
    std::filesystem::path dir;
    bool json = false, no_cache = false;
    std::filesystem::path cache_dir;
    std::filesystem::path sequences_yaml = es::default_sequences_yaml();
    std::optional<int> width, height;
    app.add_option("SEQ_DIR", dir, "sequence directory (events.txt, imu.txt, groundtruth.txt, ...)")->required();
    app.add_flag("--json", json, "print one JSON object instead of the text report");
    app.add_flag("--no-cache", no_cache, "parse events.txt; neither read nor write the binary cache");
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
    const es::io::Sequence seq = es::io::read_sequence(dir, options);
    const es::io::SequenceInfo info = es::io::summarize_sequence(seq);
    std::optional<es::PinholeRadtan> camera = seq.calib;
    const char* camera_source = "calib.txt";
    if (!camera) {
      camera = es::io::camera_for(dir, catalog, size);
      camera_source = "sequences.yaml";
    }

    if (json) {
      nlohmann::json out;
      out["dir"] = std::filesystem::absolute(dir).lexically_normal().string();
      out["sequence"] = entry ? nlohmann::json(entry->name) : nlohmann::json(nullptr);
      out["sensor"] = entry ? nlohmann::json(entry->sensor) : nlohmann::json(nullptr);
      nlohmann::json files;
      for (const char* name : kLayout) files[name] = std::filesystem::exists(dir / name);
      out["files"] = files;
      out["missing_files"] = seq.missing_files;
      out["width"] = size.width;
      out["height"] = size.height;
      out["events"] = seq.events.size();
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

    std::printf("sequence    %s%s%s\n", dir.string().c_str(), entry ? "  (catalog: " : "",
                entry ? (entry->name + ", " + entry->sensor + ")").c_str() : "");
    std::printf("files      ");
    for (const char* name : kLayout) std::printf(" %s:%s", name, std::filesystem::exists(dir / name) ? "yes" : "MISSING");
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
      std::printf("camera      none (no calib.txt, no catalog sensor)\n");
    }
    return 0;
  });
}
