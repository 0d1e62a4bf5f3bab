// es-bench-vio: the estimator's speed on a sequence (frame generation, tracking and estimation,
// one core), as real-time factors (wall and CPU) and mean CPU milliseconds per frame and stage.
// Nothing is asserted.
//   es-bench-vio SEQ_DIR [--frames events|images] [--vio V.yaml] [--seconds S]
// Events are accumulated with the catalog's settings for the sequence named by SEQ_DIR's basename
// (Table 2 for a twin such as .../poster_6dof), frame by frame inside the timed run, as es-vio does;
// images are decoded before timing so that the figure is the estimator's own.
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "es/accumulator/frame_generator.hpp"
#include "es/accumulator/settings.hpp"
#include "es/core/error.hpp"
#include "es/core/paths.hpp"
#include "es/core/tool.hpp"
#include "es/io/catalog.hpp"
#include "es/io/sequence.hpp"
#include "es/io/yaml.hpp"
#include "es/vio/frame_sources.hpp"
#include "es/vio/run.hpp"

int main(int argc, char** argv) {
  return es::run_tool("es-bench-vio", [&] {
    CLI::App app{"Benchmarks the estimator on a sequence's event frames or images"};
    std::string sequence_dir, vio_file, frames_kind = "events";
    double seconds = 0;
    app.add_option("SEQ_DIR", sequence_dir, "ECD-layout sequence with events.txt or images.txt, and imu.txt")->required();
    app.add_option("--frames", frames_kind, "events (accumulated) or images")->check(CLI::IsMember({"events", "images"}));
    app.add_option("--vio", vio_file, "YAML with estimator settings (VINS-Mono names)");
    app.add_option("--seconds", seconds, "only the first S seconds of frames (default: all)");
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return app.exit(e);
    }
    const es::io::Catalog catalog = es::io::Catalog::load_default();
    const es::vio::VioSequence input = es::vio::read_vio_sequence(catalog, sequence_dir, frames_kind,
                                                            es::vio::read_vio_overrides(vio_file), vio_file);
    const es::io::Sequence& sequence = input.sequence;
    const es::vio::VioConfig& config = input.config;
    const bool events = frames_kind == "events";

    es::vio::FrameSource source;
    std::unique_ptr<es::accumulator::FrameGenerator> generator;
    std::vector<es::vio::FrameInput> images;
    std::size_t next = 0;
    es::Nanoseconds first_t = -1;
    auto within = [&](es::Nanoseconds t) {
      if (first_t < 0) first_t = t;
      return seconds <= 0 || es::to_seconds(t - first_t) <= seconds;
    };
    if (events) {
      if (sequence.events.empty()) throw es::InputError(sequence_dir + "/events.txt", "no events");
      generator = std::make_unique<es::accumulator::FrameGenerator>(
          es::accumulator::settings_for_directory(catalog, sequence_dir), sequence.events, sequence.width,
          sequence.height);
      source = [&, events_source = es::vio::event_frame_source(*generator)](es::vio::FrameInput& frame) {
        return events_source(frame) && within(frame.t);
      };
    } else {
      const es::vio::FrameSource decode = es::vio::image_frame_source(sequence.images);
      es::vio::FrameInput image;
      while (decode(image) && within(image.t)) images.push_back(image);
      source = [&](es::vio::FrameInput& f) { return next < images.size() ? (f = images[next++], true) : false; };
    }
    const es::vio::VioRunResult result = es::vio::run_vio(config, source, sequence.imu);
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
    std::cout << "  tracks lost per frame " << s.tracks_lost_per_frame << ", reinitializations " << s.reinitializations
              << "\n";
    for (const std::string& failure : s.failures) std::cout << "    " << failure << "\n";
    return 0;
  });
}
