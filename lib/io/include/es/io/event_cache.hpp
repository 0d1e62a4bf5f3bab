#pragma once
// The binary event cache: parsing a 4 GB events.txt takes seconds, loading the same events from
// their in-memory layout takes a fraction of that. A cache file belongs to one events.txt as it was
// (absolute path, size, mtime in ns) read for one sensor size; any change makes it stale and the
// text is parsed again. Cache files live under a cache directory, never beside the dataset.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "es/core/types.hpp"
#include "es/io/event_stream.hpp"

namespace es::io {

/// What a cache file must match to stand in for its events.txt.
struct EventCacheKey {
  std::string source;  ///< absolute path of events.txt (of an archive: "ARCHIVE#ENTRY", of a bag "BAG#TOPIC")
  std::uint64_t size = 0;
  std::int64_t mtime_ns = 0;
  int width = 0;
  int height = 0;
};

/// The key of events.txt as it is now; throws InputError if it cannot be stat'ed.
EventCacheKey event_cache_key(const std::filesystem::path& events_txt, int width, int height);
/// The key of events inside `file` (a zip entry, a bag topic): `inside` is appended to the source.
EventCacheKey event_cache_key(const std::filesystem::path& file, const std::string& inside, int width, int height);

/// The cache file of `key` under `cache_dir` (one file per source and sensor size).
std::filesystem::path event_cache_file(const std::filesystem::path& cache_dir, const EventCacheKey& key);

/// The events of a valid cache file for `key`; nullopt when the file is missing, stale, short or
/// damaged (never throws for a bad cache: the caller re-parses the text).
std::optional<Events> load_event_cache(const std::filesystem::path& cache_file, const EventCacheKey& key);

/// Writes the cache file atomically. Throws std::runtime_error when it cannot.
void write_event_cache(const std::filesystem::path& cache_file, const EventCacheKey& key, const Events& events);

/// A valid cache file for `key` read batch by batch; null as load_event_cache's nullopt.
std::unique_ptr<EventStream> open_event_cache(const std::filesystem::path& cache_file, const EventCacheKey& key);

/// A cache file written as events stream past: nothing is published unless commit() is called.
class EventCacheWriter {
 public:
  /// Throws std::runtime_error when the file cannot be created.
  EventCacheWriter(const std::filesystem::path& cache_file, EventCacheKey key);
  ~EventCacheWriter();
  void append(const Event* events, std::size_t count);
  /// Completes the header and publishes the file.
  void commit();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

/// The cache directory's bound, bytes: $ES_EVENT_CACHE_MAX_GB (GiB, a positive number), else 16 GiB
/// (a 60 s twin's cache is ~1.3 GB). Throws InputError for a value that is not a positive number.
std::uint64_t event_cache_max_bytes();

/// Removes the least recently used cache files (`*.events`, oldest modification time first; a hit
/// refreshes it) of `cache_dir` until they take at most `max_bytes`, never `keep`. Returns how many
/// it removed. Files it cannot stat or remove are left (another process may be using the cache).
std::size_t prune_event_cache(const std::filesystem::path& cache_dir, std::uint64_t max_bytes, const std::filesystem::path& keep);

/// `source` with the cache in front: the cache file's events when it is valid for `key`, else the
/// source's, written to the cache as they pass and published when the stream ends and the source
/// file (`key.source`'s file, `stat_file`) is unchanged; publishing prunes the directory to
/// event_cache_max_bytes(), read (and its InputError thrown) when the stream is opened. An empty
/// `cache_dir` is no cache.
std::unique_ptr<EventStream> cached_event_stream(const std::filesystem::path& cache_dir, const EventCacheKey& key,
                                                 const std::filesystem::path& stat_file,
                                                 const std::function<std::unique_ptr<EventStream>()>& open_source);

}  // namespace es::io
