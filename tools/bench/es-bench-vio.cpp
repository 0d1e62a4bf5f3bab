// es-bench-vio: the estimator's speed on a sequence's images (tracking + estimation, one core),
// as a real-time factor and mean milliseconds per frame and stage. Nothing is asserted.
//   es-bench-vio SEQ_DIR [--vio V.yaml] [--seconds S]
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>

#include "es/core/error.hpp"
#include "es/core/paths.hpp"
#include "es/core/tool.hpp"
#include "es/io/catalog.hpp"
#include "es/io/sequence.hpp"
#include "es/io/yaml.hpp"
#include "es/vio/run.hpp"

int main(int argc, char** argv) {
  return es::run_tool("es-bench-vio", [&] {
    CLI::App app{"Benchmarks the estimator on a sequence's images"};
    std::string sequence_dir, vio_file;
    double seconds = 0;
    app.add_option("SEQ_DIR", sequence_dir, "ECD-layout sequence with images.txt and imu.txt")->required();
    app.add_option("--vio", vio_file, "YAML with estimator settings (VINS-Mono names)");
    app.add_option("--seconds", seconds, "only the first S seconds of frames (default: all)");
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return app.exit(e);
    }
    const es::io::Catalog catalog = es::io::Catalog::load_default();
    const YAML::Node overrides = es::vio::read_vio_overrides(vio_file);
    es::vio::VioConfig config = es::vio::make_vio_config(catalog, "DAVIS240C", overrides, vio_file);
    es::io::ReadOptions options;
    options.load_events = false;
    options.require_images = true;
    options.require_imu = true;
    const es::io::Sequence sequence = es::io::read_sequence(sequence_dir, options);
    if (sequence.calib) config.camera = *sequence.calib;
    // Images are decoded before timing so the figure is the estimator's own.
    std::vector<es::vio::FrameInput> frames;
    for (const es::io::ImageEntry& image : sequence.images) {
      if (seconds > 0 && es::to_seconds(image.t - sequence.images.front().t) > seconds) break;
      frames.push_back({image.t, cv::imread(image.path.string(), cv::IMREAD_GRAYSCALE)});
      if (frames.back().gray.empty()) throw es::InputError(image.path.string(), "not a readable image");
    }
    std::size_t next = 0;
    const es::vio::VioRunResult result = es::vio::run_vio(
        config, [&](es::vio::FrameInput& f) { return next < frames.size() ? (f = frames[next++], true) : false; },
        sequence.imu);
    const es::vio::VioRunStats& s = result.stats;
    std::cout << "frames " << s.frames << ", sequence " << s.sequence_s << " s, wall " << s.wall_s << " s, real-time factor "
              << s.realtime_factor << "\n";
    for (const auto& [stage, ms] : s.stage_ms) std::cout << "  " << stage << ": " << ms << " ms/frame\n";
    return 0;
  });
}
