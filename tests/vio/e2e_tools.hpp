#pragma once
// Helpers of the end-to-end tests: the built tools (es-sim, es-vio, es-eval) run as shell commands.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <initializer_list>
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
/// or one of es-sim, es-vio, es-eval (and `more`) is not built there.
inline std::string tools_dir(std::filesystem::path& bin, std::initializer_list<const char*> more = {}) {
  const char* bin_env = std::getenv("ES_BIN_DIR");
  if (!bin_env) return "ES_BIN_DIR is not set (run through ctest)";
  bin = bin_env;
  for (std::initializer_list<const char*> tools : {std::initializer_list<const char*>{"es-sim", "es-vio", "es-eval"}, more}) {
    for (const char* tool : tools) {
      if (!std::filesystem::exists(bin / tool)) return std::string(tool) + " is not built in " + bin.string();
    }
  }
  return "";
}

/// A fresh scratch directory for one test process: TMP/es_e2e_NAME_PID.
inline std::filesystem::path work_dir(const std::string& name) {
  const std::filesystem::path work =
      std::filesystem::temp_directory_path() / ("es_e2e_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(work);
  return work;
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
