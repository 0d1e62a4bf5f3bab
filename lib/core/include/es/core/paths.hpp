#pragma once
// Where es finds its own files and the data beside it.
#include <filesystem>
#include <optional>

namespace es {

/// The source tree es was built from (sequences.yaml, configs/).
std::filesystem::path source_dir();
/// $ES_SEQUENCES_YAML, else <source>/sequences.yaml.
std::filesystem::path default_sequences_yaml();
/// <source>/configs.
std::filesystem::path configs_dir();
/// The shared data directory: $ES_SHARED_DIR, else <source>/../shared; nullopt if it does not exist.
std::optional<std::filesystem::path> shared_dir();
/// $ES_CACHE_DIR, else $XDG_CACHE_HOME/es, else $HOME/.cache/es, else /tmp/es-cache.
std::filesystem::path user_cache_dir();

}  // namespace es
