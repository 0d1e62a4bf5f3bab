// es-bench-sim: renders twins of the catalog into a temporary directory and prints how long it
// took (wall and CPU), the events made, events per second and the real-time factor. Target: a
// 60 s twin at ECD-like event rates in at most 120 s on one core.
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "es/core/cli.hpp"
#include "es/core/error.hpp"
#include "es/core/paths.hpp"
#include "bench_timing.hpp"
#include "es/core/tool.hpp"
#include "es/sim/simulate.hpp"

using es::bench::cpu_seconds;
using es::bench::wall_seconds;

int main(int argc, char** argv) {
  return es::run_tool("es-bench-sim", [&]() {
    CLI::App app{"Benchmark es-sim on catalog twins"};
    std::vector<std::string> twins{"poster_6dof", "boxes_6dof"};
    double duration = 60;
    bool keep = false;
    app.add_option("--twins", twins, "twin configurations of configs/sim/ (names without .yaml)");
    app.add_option("--duration", duration, "seconds to render per twin");
    app.add_flag("--keep", keep, "keep the rendered sequences");
    if (const auto code = es::parse_flags(app, argc, argv)) return *code;
    std::printf("%-16s %8s %10s %10s %9s %9s %12s %12s %8s\n", "twin", "seconds", "events", "renders", "sim_cpu_s", "write_s",
                "wall_s", "events/s", "x_real");
    for (const std::string& twin : twins) {
      const auto config = es::sim::load_sim_config(es::configs_dir() / "sim" / (twin + ".yaml"), std::nullopt, duration);
      const auto dir = std::filesystem::temp_directory_path() / ("es-bench-sim-" + twin);
      const double wall0 = wall_seconds(), cpu0 = cpu_seconds();
      const auto result = es::sim::simulate(config);
      const double cpu1 = cpu_seconds(), wall1 = wall_seconds();
      es::sim::write_sequence(config, result, dir);
      const double wall2 = wall_seconds(), cpu2 = cpu_seconds();
      const double total_cpu = cpu2 - cpu0;
      std::printf("%-16s %8.1f %10zu %10zu %9.1f %9.1f %12.1f %12.0f %8.2f\n", twin.c_str(), duration, result.events.size(), result.renders,
                  cpu1 - cpu0, wall2 - wall1, wall2 - wall0, static_cast<double>(result.events.size()) / duration, total_cpu / duration);
      std::printf("  (cpu total %.1f s; x_real = CPU seconds per simulated second, one core)\n", total_cpu);
      if (!keep) std::filesystem::remove_all(dir);
    }
    return 0;
  });
}
