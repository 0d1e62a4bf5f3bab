// es-vio: the VINS-Mono-style estimator on a sequence, offline at the frame rate of the frames.
//   es-vio SEQ --out TRAJ.txt [--settings S.yaml] [--vio V.yaml] [--frames events|images]
//          [--sensor NAME] [--output-frame camera|body] [--duration S] [--draw K --draws N
//          [--draw-seed S]] [--json]
// SEQ is a directory, a .zip or a .bag; its events stream from the file as the frames need them.
// Frames come from the accumulator (the catalog's settings for the sequence named by SEQ_DIR's
// basename, then --settings) or from the sequence's images. Estimator settings: the catalog's
// sensor and estimator blocks, then --vio (VINS-Mono names, at the top level or under estimator:).
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "es/core/cli.hpp"
#include "es/core/error.hpp"
#include "es/core/paths.hpp"
#include "es/core/tool.hpp"
#include "es/eval/plot.hpp"
#include "es/io/catalog.hpp"
#include "es/io/tum.hpp"
#include "es/vio/draws.hpp"
#include "es/vio/run.hpp"

int main(int argc, char** argv) {
  return es::run_tool("es-vio", [&] {
    CLI::App app{"Runs the visual-inertial estimator on a sequence and writes its trajectory (TUM)"};
    std::string sequence_dir, out_file, settings_file, vio_file, frames_kind = "events", output_frame = "camera";
    std::string catalog_file = es::default_sequences_yaml().string();
    std::string states_file, plot_out, sensor;
    bool json = false;
    double duration_s = 0;
    std::size_t draw = 0, draws = 1;
    std::uint64_t draw_seed = 0;
    app.add_option("SEQ_DIR", sequence_dir, "sequence: ECD-layout directory, .zip or .bag")->required();
    app.add_option("--out", out_file, "trajectory file (TUM)")->required();
    app.add_option("--settings", settings_file, "YAML with an accumulator: map over the sequence's defaults");
    app.add_option("--vio", vio_file, "YAML with estimator settings (VINS-Mono names) over the catalog's");
    app.add_option("--frames", frames_kind, "events (accumulated) or images (the sequence's own)")
        ->check(CLI::IsMember({"events", "images"}));
    app.add_option("--output-frame", output_frame, "camera (as ECD ground truth) or body (IMU)")
        ->check(CLI::IsMember({"camera", "body"}));
    app.add_option("--sensor", sensor,
                   "catalog sensor (size, camera, IMU noise, bag topics), e.g. DAVIS346 (default: the sequence's, else DAVIS240C)");
    es::add_catalog_flag(app, catalog_file);
    app.add_option("--states", states_file, "CSV of the per-frame velocity, biases and td");
    app.add_option("--duration", duration_s, "only the frames of the first S seconds (0: all)")->check(CLI::NonNegativeNumber);
    app.add_option("--draw", draw, "draw K of --draws: the frame clock moved by a fraction of a period (images: start at image K), as es-sweep's draws");
    app.add_option("--draws", draws, "number of draws that --draw counts in (default 1: no draw)")->check(CLI::PositiveNumber);
    app.add_option("--draw-seed", draw_seed, "0: the fractions k/N of a period; another seed: seeded uniform ones (es-sweep's draw_seed)");
    app.add_flag("--json", json, "print a JSON summary on stdout");
    app.add_option("--plot", plot_out, "also draw the run against the sequence's ground truth (es-eval --plot): OUT.png or DIR");
    if (const auto code = es::parse_flags(app, argc, argv)) return *code;

    const es::io::Catalog catalog = es::io::Catalog::load(catalog_file);
    es::vio::RunOverrides overrides =
        es::vio::overrides_from_files(es::vio::parse_frame_kind(frames_kind, "--frames"), settings_file, vio_file);
    overrides.sensor = sensor;
    const es::vio::RunSettings settings =
        es::vio::resolve(catalog, es::vio::sequence_for_directory(catalog, sequence_dir), overrides);
    for (const std::string& note : settings.notes) std::cerr << "es-vio: note: " << note << "\n";
    const es::vio::VioInput input = es::vio::load_run(settings, sequence_dir, !plot_out.empty());

    const bool terminal = isatty(STDERR_FILENO);
    int last_percent = -1;
    es::vio::RunOptions options;
    options.max_seconds = duration_s;
    if (draw >= draws) 
      throw es::InputError("--draw", "expected a draw below --draws (" + std::to_string(draws) + "), got " + std::to_string(draw));
    es::vio::set_draw(options, draw, draws, draw_seed, settings.accumulator.frame_rate_hz);
    options.progress = [&](double done) {
      const int percent = static_cast<int>(done * 100);
      if (terminal && percent != last_percent) {
        std::fprintf(stderr, "\res-vio: %3d%%", percent);
        last_percent = percent;
      }
    };
    const es::vio::VioRunResult result = es::vio::run(input, options);
    if (terminal) std::fprintf(stderr, "\n");
    for (const std::string& failure : result.stats.failures) std::cerr << "es-vio: failure at " << failure << "\n";

    es::io::write_tum(out_file, output_frame == "camera" ? result.camera_trajectory : result.body_trajectory);

    if (!states_file.empty()) es::vio::write_states_csv(states_file, result.states);
    if (!plot_out.empty()) {
      for (const auto& file : es::eval::plot_run(input.sequence.groundtruth, result.camera_trajectory, result.stats.failures,
                                                 std::filesystem::path(sequence_dir), catalog, plot_out)) {
        std::cerr << "es-vio: wrote " << file.string() << "\n";
      }
    }
    const es::vio::VioRunStats& s = result.stats;
    if (json) {
      nlohmann::ordered_json j;
      j["frames"] = s.frames;
      j["keyframes"] = s.keyframes;
      j["poses"] = result.camera_trajectory.size();
      j["wall_s"] = s.wall_s;
      j["cpu_s"] = s.cpu_s;
      j["sequence_s"] = s.sequence_s;
      j["realtime_factor"] = s.realtime_factor;
      j["initialized_at_s"] = s.initialized_at_s;
      j["reinitializations"] = s.reinitializations;
      j["failures"] = s.failures;
      j["restarts"] = nlohmann::ordered_json::array();
      for (const auto& r : s.restarts) j["restarts"].push_back({{"t_s", r.t_s}, {"reason", r.reason}});
      j["tracks_lost_per_frame"] = s.tracks_lost_per_frame;
      j["tracks_lost_per_frame_by_check"] = s.tracks_lost_per_frame_by_check;
      j["stage_ms"] = s.stage_ms;
      std::cout << j.dump(2) << "\n";
    } else {
      std::cout << "es-vio: " << s.frames << " frames, " << result.camera_trajectory.size() << " poses, initialized at "
                << s.initialized_at_s << " s, " << s.reinitializations << " reinitializations, "
                << s.realtime_factor << "x real time\n";
    }
    return 0;
  });
}
