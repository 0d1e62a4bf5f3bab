#include "es/io/cache_bound.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <tuple>

#include "es/core/error.hpp"

namespace es::io {

std::size_t prune_least_recently_used(std::vector<CacheEntry> entries, std::uint64_t max_bytes,
                                      const std::filesystem::path& keep,
                                      const std::function<bool(const CacheEntry&)>& remove) {
  std::uint64_t total = 0;
  for (const CacheEntry& e : entries) total += e.bytes;
  std::sort(entries.begin(), entries.end(), [](const CacheEntry& a, const CacheEntry& b) {
    return std::make_tuple(a.last_used, a.path.filename().string()) < std::make_tuple(b.last_used, b.path.filename().string());
  });
  std::size_t removed = 0;
  for (const CacheEntry& e : entries) {
    if (total <= max_bytes) break;
    if (e.path == keep || !remove(e)) continue;
    total -= e.bytes;
    ++removed;
  }
  return removed;
}

std::uint64_t cache_max_bytes_from_environment(const char* variable, double default_gib) {
  constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;
  const char* value = std::getenv(variable);
  if (value == nullptr || *value == '\0') return static_cast<std::uint64_t>(default_gib * kGiB);
  char* end = nullptr;
  errno = 0;
  const double gib = std::strtod(value, &end);
  if (errno != 0 || end == value || *end != '\0' || !(gib > 0) || gib > 1e6) {
    throw InputError(variable, std::string("expected a positive number of GiB, got '") + value + "'");
  }
  return static_cast<std::uint64_t>(gib * kGiB);
}

}  // namespace es::io
