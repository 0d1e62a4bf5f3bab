#pragma once
// The drawing scripts (scripts/*.py, matplotlib) run by Debian's /usr/bin/python3, found in the
// source tree es was built from, as the sweep's heatmaps always were. Arguments are passed as an
// argv (no shell), so paths with spaces or quotes are safe.
#include <filesystem>
#include <string>
#include <vector>

namespace es {

/// <source>/scripts/<name>.
std::filesystem::path python_script(const std::string& name);

/// Why a script cannot run here ("" when it can): no /usr/bin/python3, or no such script.
std::string python_script_unavailable(const std::string& name);

/// Runs /usr/bin/python3 <source>/scripts/<name> args... and waits; returns its exit code
/// (128 + signal when killed, -1 when it could not be started).
int run_python_script(const std::string& name, const std::vector<std::string>& args);

}  // namespace es
