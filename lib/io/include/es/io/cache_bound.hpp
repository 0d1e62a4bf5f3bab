#pragma once
// The one bound of es's caches (the event cache's files, the sweep's rendered twins): entries
// removed least recently used first until the rest fit, and the bound read from the environment.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace es::io {

/// One cache entry: a file or a directory, when it was last used, and what it takes on disk.
struct CacheEntry {
  std::filesystem::path path;
  std::filesystem::file_time_type last_used;
  std::uint64_t bytes = 0;
};

/// Removes entries, oldest `last_used` first (the file name breaks ties, so the order never depends
/// on the directory's), until the total is at most `max_bytes`, never `keep`. `remove` returns
/// whether it removed the entry (one another process holds stays). Returns how many it removed.
std::size_t prune_least_recently_used(std::vector<CacheEntry> entries, std::uint64_t max_bytes,
                                      const std::filesystem::path& keep,
                                      const std::function<bool(const CacheEntry&)>& remove);

/// A cache's bound, bytes: $`variable` in GiB (a positive number), else `default_gib`. Throws
/// InputError naming the variable for a value that is not a positive number.
std::uint64_t cache_max_bytes_from_environment(const char* variable, double default_gib);

}  // namespace es::io
