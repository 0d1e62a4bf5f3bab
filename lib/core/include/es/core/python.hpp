#pragma once
// The drawing scripts (python/*.py, matplotlib) run by Debian's /usr/bin/python3, found in the
// data directory's python/ (es::data_dir(): installed with the tools, or the build tree's link to
// the source tree). Arguments are passed as an argv (no shell), so paths with spaces or quotes are
// safe.
#include <filesystem>
#include <string>
#include <vector>

namespace es {

/// <data dir>/python/<name>.
std::filesystem::path python_script(const std::string& name);

/// Why a script cannot run here ("" when it can): no /usr/bin/python3, no data directory or no
/// such script.
std::string python_script_unavailable(const std::string& name);

/// Runs /usr/bin/python3 <data dir>/python/<name> args... and waits; returns its exit code
/// (128 + signal when killed, -1 when it could not be started).
int run_python_script(const std::string& name, const std::vector<std::string>& args);

}  // namespace es
