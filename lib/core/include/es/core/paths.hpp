#pragma once
// Where es finds its own files and the data beside it. Nothing here is fixed at build time: the
// data directory (sequences.yaml, configs/, python/) is found at run time, so an installed prefix,
// a build tree and a copy of either all find their own.
#include <filesystem>
#include <optional>

namespace es {

/// The data directory: $ES_DATA_DIR, else <directory of the running executable>/../share/es (an
/// installed prefix's share/es; a build tree lays out build/share/es at configure time, pointing
/// at its source tree). InputError naming where it looked when neither holds a sequences.yaml.
std::filesystem::path data_dir();
/// $ES_SEQUENCES_YAML, else <data dir>/sequences.yaml.
std::filesystem::path default_sequences_yaml();
/// <data dir>/configs.
std::filesystem::path configs_dir();
/// The shared data directory: $ES_SHARED_DIR, else <data dir>/shared (in a build tree a link to the
/// source tree's ../shared); nullopt if it does not exist.
std::optional<std::filesystem::path> shared_dir();
/// $ES_CACHE_DIR, else $XDG_CACHE_HOME/es, else $HOME/.cache/es, else /tmp/es-cache.
std::filesystem::path user_cache_dir();

}  // namespace es
