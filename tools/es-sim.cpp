// es-sim: renders a synthetic sequence in the ECD text layout from a configs/sim/*.yaml scene.
#include <cstdio>
#include <optional>

#include <CLI/CLI.hpp>

#include "es/core/cli.hpp"
#include "es/core/error.hpp"
#include "es/core/tool.hpp"
#include "es/sim/simulate.hpp"

int main(int argc, char** argv) {
  return es::run_tool("es-sim", [&]() {
    CLI::App app{"Render a synthetic event-camera sequence (events, IMU, ground truth, frames) in the ECD layout"};
    std::string config_path, out_dir;
    std::optional<double> duration;
    double start = 0;
    std::optional<std::uint64_t> seed;
    app.add_option("--config", config_path, "scene configuration (configs/sim/*.yaml)")->required();
    app.add_option("--out", out_dir, "output sequence directory")->required();
    app.add_option("--duration", duration, "seconds to render (default: the configuration's duration_s)");
    app.add_option("--start", start, "second of the motion at which the render starts (the output's time 0), default 0")
        ->check(CLI::NonNegativeNumber);
    app.add_option("--seed", seed, "random seed (default: the configuration's seed)");
    if (const auto code = es::parse_flags(app, argc, argv)) return *code;
    es::sim::SimConfig config = es::sim::load_sim_config(config_path, seed, duration);
    config.start_s = start;
    const es::sim::SimResult result = es::sim::render_sequence(config, out_dir);
    std::printf("%s: %.3f s, %zu events (%.0f ev/s), %zu pixel samples (%zu retried), %zu imu, %zu poses, %zu images (%zu renders) -> %s\n", config.name.c_str(),
                config.duration_s, result.event_count, static_cast<double>(result.event_count) / config.duration_s, result.renders,
                result.retried_renders, result.imu.size(), result.groundtruth.size(), result.images.size(), result.image_renders,
                out_dir.c_str());
    return 0;
  });
}
