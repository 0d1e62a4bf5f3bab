#include "es/core/paths.hpp"

#include <cstdlib>

namespace es {
namespace {

std::optional<std::filesystem::path> env_path(const char* name) {
  const char* value = std::getenv(name);
  if (value == nullptr || *value == '\0') return std::nullopt;
  return std::filesystem::path(value);
}

}  // namespace

std::filesystem::path source_dir() { return std::filesystem::path(ES_SOURCE_DIR); }

std::filesystem::path default_sequences_yaml() {
  return env_path("ES_SEQUENCES_YAML").value_or(source_dir() / "sequences.yaml");
}

std::filesystem::path configs_dir() { return source_dir() / "configs"; }

std::optional<std::filesystem::path> shared_dir() {
  const std::filesystem::path dir = env_path("ES_SHARED_DIR").value_or(source_dir().parent_path() / "shared");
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
