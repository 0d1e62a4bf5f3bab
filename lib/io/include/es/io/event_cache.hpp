#pragma once
// The binary event cache: parsing a 4 GB events.txt takes seconds, loading the same events from
// their in-memory layout takes a fraction of that. A cache file belongs to one events.txt as it was
// (absolute path, size, mtime in ns) read for one sensor size; any change makes it stale and the
// text is parsed again. Cache files live under a cache directory, never beside the dataset.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "es/core/types.hpp"

namespace es::io {

/// What a cache file must match to stand in for its events.txt.
struct EventCacheKey {
  std::string source;  ///< absolute path of events.txt
  std::uint64_t size = 0;
  std::int64_t mtime_ns = 0;
  int width = 0;
  int height = 0;
};

/// The key of events.txt as it is now; throws InputError if it cannot be stat'ed.
EventCacheKey event_cache_key(const std::filesystem::path& events_txt, int width, int height);

/// The cache file of `key` under `cache_dir` (one file per source and sensor size).
std::filesystem::path event_cache_file(const std::filesystem::path& cache_dir, const EventCacheKey& key);

/// The events of a valid cache file for `key`; nullopt when the file is missing, stale, short or
/// damaged (never throws for a bad cache: the caller re-parses the text).
std::optional<Events> load_event_cache(const std::filesystem::path& cache_file, const EventCacheKey& key);

/// Writes the cache file atomically. Throws std::runtime_error when it cannot.
void write_event_cache(const std::filesystem::path& cache_file, const EventCacheKey& key, const Events& events);

}  // namespace es::io
