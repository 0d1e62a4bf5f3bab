#pragma once
// Helpers of the end-to-end tests: the built tools (es-sim, es-vio, es-eval) run as shell commands.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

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

}  // namespace es::vio::testing
