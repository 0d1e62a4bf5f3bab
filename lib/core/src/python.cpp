#include "es/core/python.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <iostream>

#include "es/core/error.hpp"
#include "es/core/paths.hpp"

namespace es {
namespace {

constexpr const char* kPython = "/usr/bin/python3";

}  // namespace

std::filesystem::path python_script(const std::string& name) { return data_dir() / "python" / name; }

std::string python_script_unavailable(const std::string& name) {
  if (!std::filesystem::exists(kPython)) return std::string(kPython) + " is not installed (scripts/install-deps.sh)";
  std::filesystem::path script;
  try {
    script = python_script(name);
  } catch (const InputError& e) {
    return e.what();
  }
  if (!std::filesystem::exists(script)) return script.string() + " does not exist";
  return "";
}

int run_python_script(const std::string& name, const std::vector<std::string>& args) {
  if (!python_script_unavailable(name).empty()) return -1;
  std::vector<std::string> argv_text{kPython, python_script(name).string()};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& arg : argv_text) argv.push_back(arg.data());
  argv.push_back(nullptr);
  // What this process has buffered comes before what the script prints.
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    ::execv(kPython, argv.data());
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return WEXITSTATUS(status);
}

}  // namespace es
