// es-bench-vio: the estimator's speed on a sequence (frame generation, tracking and estimation,
// one core), as real-time factors (wall and CPU) and mean CPU milliseconds per frame and stage.
// Nothing is asserted.
//   es-bench-vio SEQ_DIR [--frames events|images] [--vio V.yaml] [--duration S]
// Events are accumulated with the catalog's settings for the sequence named by SEQ_DIR's basename
// (Table 2 for a twin such as .../poster_6dof), frame by frame inside the timed run, as es-vio does;
// images are decoded before timing so that the figure is the estimator's own. The events stream from
// the file as the frames need them (their reading is the event_reading stage); the process's peak
// RSS is printed last.
#include <sys/resource.h>

#include <iomanip>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "es/core/cli.hpp"
#include "es/core/paths.hpp"
#include "es/core/tool.hpp"
#include "es/io/catalog.hpp"
#include "es/vio/run.hpp"

int main(int argc, char** argv) {
  return es::run_tool("es-bench-vio", [&] {
    CLI::App app{"Benchmarks the estimator on a sequence's event frames or images"};
    std::string sequence_dir, vio_file, frames_kind = "events";
    double duration_s = 0;
    app.add_option("SEQ_DIR", sequence_dir, "ECD-layout sequence with events.txt or images.txt, and imu.txt")->required();
    app.add_option("--frames", frames_kind, "events (accumulated) or images")->check(CLI::IsMember({"events", "images"}));
    app.add_option("--vio", vio_file, "YAML with estimator settings (VINS-Mono names)");
    app.add_option("--duration", duration_s, "only the frames of the first S seconds (0: all)")->check(CLI::NonNegativeNumber);
    if (const auto code = es::parse_flags(app, argc, argv)) return *code;
    const es::io::Catalog catalog = es::io::Catalog::load_default();
    const es::vio::RunSettings settings =
        es::vio::resolve(catalog, es::vio::sequence_for_directory(catalog, sequence_dir),
                         es::vio::overrides_from_files(es::vio::parse_frame_kind(frames_kind, "--frames"), "", vio_file));
    es::vio::RunOptions options;
    options.max_seconds = duration_s;
    options.decode_images_first = true;
    const es::vio::VioRunResult result = es::vio::run(es::vio::load_run(settings, sequence_dir), options);
    const es::vio::VioRunStats& s = result.stats;
    std::cout << std::fixed << std::setprecision(3) << sequence_dir << " (" << frames_kind << "): " << s.frames
              << " frames, sequence " << s.sequence_s << " s, wall " << s.wall_s << " s, CPU " << s.cpu_s
              << " s\n  real-time factor " << s.realtime_factor << " (wall), "
              << (s.cpu_s > 0 ? s.sequence_s / s.cpu_s : 0) << " (CPU)\n  CPU ms per frame:\n";
    double sum = 0;
    for (const auto& [stage, ms] : s.stage_ms) {
      std::cout << "    " << std::left << std::setw(18) << stage << std::right << std::setw(8) << ms << "\n";
      sum += ms;
    }
    std::cout << "    " << std::left << std::setw(18) << "total" << std::right << std::setw(8) << sum << "\n";
    std::cout << "  tracks lost per frame " << s.tracks_lost_per_frame << " (";
    const char* separator = "";
    for (const auto& [check, per_frame] : s.tracks_lost_per_frame_by_check) {
      std::cout << separator << check << " " << per_frame;
      separator = ", ";
    }
    std::cout << "), reinitializations " << s.reinitializations << "\n";
    for (const std::string& failure : s.failures) std::cout << "    " << failure << "\n";
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    std::cout << "  events " << s.events << ", peak RSS " << static_cast<double>(usage.ru_maxrss) / 1024.0 << " MB\n";
    return 0;
  });
}
