#pragma once
// Helpers of the end-to-end tests: the built tools (es-sim, es-vio, es-eval) run as shell commands.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "es/core/paths.hpp"

namespace es::vio::testing {

/// Runs `command` through the shell; its stdout, and its exit status in `status`.
inline std::string run_capture(const std::string& command, int& status) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) {
    status = -1;
    return out;
  }
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe)) out += buffer;
  status = pclose(pipe);
  return out;
}

/// The directory of the built tools ($ES_BIN_DIR, set by ctest), or why a test must skip: unset,
/// or one of es-sim, es-vio, es-eval is not built there.
inline std::string tools_dir(std::filesystem::path& bin) {
  const char* bin_env = std::getenv("ES_BIN_DIR");
  if (!bin_env) return "ES_BIN_DIR is not set (run through ctest)";
  bin = bin_env;
  for (const char* tool : {"es-sim", "es-vio", "es-eval"}) {
    if (!std::filesystem::exists(bin / tool)) return std::string(tool) + " is not built in " + bin.string();
  }
  return "";
}

/// es-sim renders configs/sim/CONFIG for `seconds` into `seq`; its output (for failure messages).
inline std::string render_twin(const std::filesystem::path& bin, const std::string& config,
                               const std::filesystem::path& seq, int seconds, int& status) {
  return run_capture((bin / "es-sim").string() + " --config " + (es::configs_dir() / "sim" / config).string() +
                         " --out " + seq.string() + " --duration " + std::to_string(seconds) + " 2>&1",
                     status);
}

/// es-vio on `seq` (event frames, catalog settings) into `traj` and `states`; its --json summary.
inline std::string run_es_vio(const std::filesystem::path& bin, const std::filesystem::path& seq,
                              const std::filesystem::path& traj, const std::filesystem::path& states, int& status) {
  return run_capture((bin / "es-vio").string() + " " + seq.string() + " --out " + traj.string() + " --states " +
                         states.string() + " --json 2>/dev/null",
                     status);
}

}  // namespace es::vio::testing
