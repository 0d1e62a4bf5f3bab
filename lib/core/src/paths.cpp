#include "es/core/paths.hpp"

#include <cstdlib>
#include <string>

#include "es/core/error.hpp"

namespace es {
namespace {

std::optional<std::filesystem::path> env_path(const char* name) {
  const char* value = std::getenv(name);
  if (value == nullptr || *value == '\0') return std::nullopt;
  return std::filesystem::path(value);
}

bool holds_catalog(const std::filesystem::path& dir) {
  std::error_code ec;
  return std::filesystem::is_regular_file(dir / "sequences.yaml", ec);
}

/// <directory of /proc/self/exe>/../share/es, lexically normal; empty if the link cannot be read.
std::filesystem::path beside_executable() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  return (exe.parent_path() / ".." / "share" / "es").lexically_normal();
}

}  // namespace

std::filesystem::path data_dir() {
  if (auto dir = env_path("ES_DATA_DIR")) {
    if (holds_catalog(*dir)) return *dir;
    throw InputError(dir->string(), "$ES_DATA_DIR names no es data directory (no sequences.yaml there)");
  }
  const std::filesystem::path dir = beside_executable();
  if (!dir.empty() && holds_catalog(dir)) return dir;
  throw InputError(dir.empty() ? "/proc/self/exe" : dir.string(),
                   "no es data directory (sequences.yaml, configs/, python/) here, beside the executable, and "
                   "$ES_DATA_DIR is not set; install es (cmake --install) or set ES_DATA_DIR to an installed "
                   "<prefix>/share/es or a build tree's build/share/es");
}

std::filesystem::path default_sequences_yaml() {
  if (auto file = env_path("ES_SEQUENCES_YAML")) return *file;
  return data_dir() / "sequences.yaml";
}

std::filesystem::path configs_dir() { return data_dir() / "configs"; }

std::optional<std::filesystem::path> shared_dir() {
  std::filesystem::path dir;
  if (auto env = env_path("ES_SHARED_DIR")) {
    dir = *env;
  } else {
    try {
      dir = data_dir() / "shared";
    } catch (const InputError&) {
      return std::nullopt;  // no data directory: no shared data either
    }
  }
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return std::nullopt;
  return dir;
}

std::filesystem::path user_cache_dir() {
  if (auto dir = env_path("ES_CACHE_DIR")) return *dir;
  if (auto dir = env_path("XDG_CACHE_HOME")) return *dir / "es";
  if (auto dir = env_path("HOME")) return *dir / ".cache" / "es";
  return "/tmp/es-cache";
}

}  // namespace es
