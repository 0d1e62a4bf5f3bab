// es-bench-sim: renders twins of the catalog to disk, as es-sim does (events streamed to
// events.txt), and prints per twin the wall and CPU time, the real-time factor, the events made
// and the peak resident memory. Targets (issue 11): a 60 s twin of any scene in <= 120 s of one
// core and <= 1 GB RSS. Each twin renders in a child process of its own, so that its peak RSS
// (getrusage's ru_maxrss) is its own and not the largest of the twins before it.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "bench_timing.hpp"
#include "es/core/cli.hpp"
#include "es/core/error.hpp"
#include "es/core/paths.hpp"
#include "es/core/tool.hpp"
#include "es/sim/simulate.hpp"

namespace {

double seconds(const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); }

// Renders one twin and prints its line; runs in the child.
int bench_twin(const std::string& twin, double duration, const std::filesystem::path& dir, bool keep) {
  const auto config = es::sim::load_sim_config(es::configs_dir() / "sim" / (twin + ".yaml"), std::nullopt, duration);
  const double wall0 = es::bench::wall_seconds();
  const es::sim::SimResult result = es::sim::render_sequence(config, dir);
  const double wall = es::bench::wall_seconds() - wall0;
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const double cpu = seconds(usage.ru_utime) + seconds(usage.ru_stime);
  std::uintmax_t bytes = 0;
  if (std::filesystem::exists(dir / "events.txt")) bytes = std::filesystem::file_size(dir / "events.txt");
  std::printf("%-18s %7.1f %11zu %8zu %8.1f %8.1f %7.2f %10.0f %8.1f %9.0f\n", twin.c_str(), duration, result.event_count,
              result.image_renders, wall, cpu, duration / cpu, static_cast<double>(result.event_count) / cpu,
              static_cast<double>(usage.ru_maxrss) / 1024.0, static_cast<double>(bytes) / (1024.0 * 1024.0));
  std::fflush(stdout);
  if (!keep) std::filesystem::remove_all(dir);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return es::run_tool("es-bench-sim", [&]() {
    CLI::App app{"Benchmark es-sim on catalog twins: time, real-time factor and peak memory"};
    std::vector<std::string> twins{"poster_6dof", "boxes_6dof"};
    double duration = 60;
    bool keep = false;
    std::string root = std::filesystem::temp_directory_path().string();
    app.add_option("--twins", twins, "twin configurations of configs/sim/ (names without .yaml)");
    app.add_option("--duration", duration, "seconds to render per twin");
    app.add_option("--dir", root, "where to render (each twin in es-bench-sim-<twin>/ below it; ~100 MB per second of twin)");
    app.add_flag("--keep", keep, "keep the rendered sequences");
    if (const auto code = es::parse_flags(app, argc, argv)) return *code;
    std::printf("%-18s %7s %11s %8s %8s %8s %7s %10s %8s %9s\n", "twin", "seconds", "events", "aps_rend", "wall_s", "cpu_s", "x_real",
                "events/s", "rss_MB", "text_MB");
    int status = 0;
    for (const std::string& twin : twins) {
      const auto dir = std::filesystem::path(root) / ("es-bench-sim-" + twin);
      std::fflush(stdout);
      const pid_t child = fork();
      if (child < 0) throw std::runtime_error("fork failed");
      if (child == 0) {
        int code = 2;
        try {
          code = bench_twin(twin, duration, dir, keep);
        } catch (const std::exception& e) {
          std::fprintf(stderr, "es-bench-sim: %s: %s\n", twin.c_str(), e.what());
          std::filesystem::remove_all(dir);
        }
        std::fflush(stdout);
        _exit(code);
      }
      int wstatus = 0;
      waitpid(child, &wstatus, 0);
      if (!WIFEXITED(wstatus) || WEXITSTATUS(wstatus) != 0) status = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : 1;
    }
    std::printf("(x_real: simulated seconds per CPU second, one core; cpu_s user + system from getrusage; rss_MB: peak resident set)\n");
    return status;
  });
}
