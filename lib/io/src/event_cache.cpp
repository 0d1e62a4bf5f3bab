#include "es/io/event_cache.hpp"

#include "es/io/cache_bound.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <system_error>
#include <tuple>
#include <type_traits>
#include <vector>

#include "es/core/atomic_file.hpp"
#include "events_memory.hpp"
#include "es/core/error.hpp"

namespace es::io {
namespace {

// Bump whenever the layout below or struct Event changes.
constexpr std::uint32_t kFormatVersion = 1;
constexpr char kMagic[8] = {'E', 'S', 'E', 'V', 'C', 'A', 'C', 'H'};

static_assert(std::is_trivially_copyable_v<Event>, "the cache stores events as raw memory");
static_assert(sizeof(Event) == 16, "the cache layout assumes 16-byte events");

// The file: Header, then source_length bytes of the source path, then count Events.
struct Header {
  char magic[8];
  std::uint32_t version;
  std::uint32_t event_size;
  std::uint64_t count;
  std::uint64_t source_size;
  std::int64_t source_mtime_ns;
  std::int32_t width;
  std::int32_t height;
  std::uint64_t source_length;
  std::uint64_t checksum;  ///< FNV-1a of the header before this field and of the source path
};

std::uint64_t fnv1a(const void* data, std::size_t size, std::uint64_t hash = 1469598103934665603ull) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) hash = (hash ^ bytes[i]) * 1099511628211ull;
  return hash;
}

std::uint64_t header_checksum(const Header& header, const std::string& source) {
  return fnv1a(source.data(), source.size(), fnv1a(&header, offsetof(Header, checksum)));
}

bool read_exact(int fd, void* data, std::size_t size) {
  char* bytes = static_cast<char*>(data);
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::read(fd, bytes + done, size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

struct FileDescriptor {
  int fd;
  ~FileDescriptor() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

namespace {

// The header of a cache file for `key`, if it has one that matches; leaves fd after the source path.
std::optional<Header> read_valid_header(int fd, const EventCacheKey& key) {
  struct stat st {};
  Header header{};
  if (::fstat(fd, &st) != 0 || !read_exact(fd, &header, sizeof header)) return std::nullopt;
  if (std::memcmp(header.magic, kMagic, sizeof kMagic) != 0 || header.version != kFormatVersion ||
      header.event_size != sizeof(Event) || header.source_length != key.source.size() ||
      header.source_size != key.size || header.source_mtime_ns != key.mtime_ns || header.width != key.width ||
      header.height != key.height) {
    return std::nullopt;
  }
  std::string source(key.source.size(), '\0');
  if (!read_exact(fd, source.data(), source.size()) || source != key.source) return std::nullopt;
  if (header.checksum != header_checksum(header, source)) return std::nullopt;
  // A short or overlong file is damaged; the size check also bounds the allocation of a load.
  const std::uint64_t expected_size = sizeof header + header.source_length + header.count * sizeof(Event);
  if (header.count == 0 || header.count > static_cast<std::uint64_t>(st.st_size) / sizeof(Event) ||
      static_cast<std::uint64_t>(st.st_size) != expected_size) {
    return std::nullopt;
  }
  return header;
}

Header make_header(const EventCacheKey& key, std::uint64_t count) {
  Header header{};
  std::memcpy(header.magic, kMagic, sizeof kMagic);
  header.version = kFormatVersion;
  header.event_size = sizeof(Event);
  header.count = count;
  header.source_size = key.size;
  header.source_mtime_ns = key.mtime_ns;
  header.width = key.width;
  header.height = key.height;
  header.source_length = key.source.size();
  header.checksum = header_checksum(header, key.source);
  return header;
}

constexpr std::size_t kCacheBatch = std::size_t{1} << 18;

class CacheStream : public EventStream {
 public:
  CacheStream(int fd, std::uint64_t count) : file_{fd}, left_(count) {}
  bool next(Events& batch) override {
    const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(left_, kCacheBatch));
    batch.resize(n);
    if (n == 0) return false;
    // The size was checked when the header was: a short read now means the file changed under us.
    if (!read_exact(file_.fd, batch.data(), n * sizeof(Event))) {
      throw InputError("event cache", "the cache file shrank while it was read");
    }
    left_ -= n;
    return true;
  }
  std::size_t size_hint() const override { return static_cast<std::size_t>(left_); }

 private:
  FileDescriptor file_;
  std::uint64_t left_;
};

// The source's batches, copied to the cache as they pass; published at the end of the stream.
class TeeStream : public EventStream {
 public:
  TeeStream(std::unique_ptr<EventStream> source, std::filesystem::path cache_file, EventCacheKey key,
            std::filesystem::path stat_file, std::uint64_t max_cache_bytes)
      : source_(std::move(source)),
        cache_file_(std::move(cache_file)),
        key_(std::move(key)),
        stat_file_(std::move(stat_file)),
        max_cache_bytes_(max_cache_bytes) {
    try {
      writer_ = std::make_unique<EventCacheWriter>(cache_file_, key_);
    } catch (const std::exception& e) {
      warn(e.what());
    }
  }
  bool next(Events& batch) override {
    if (!source_->next(batch)) {
      finish();
      return false;
    }
    if (writer_) {
      try {
        writer_->append(batch.data(), batch.size());
      } catch (const std::exception& e) {
        warn(e.what());
        writer_.reset();
      }
    }
    return true;
  }
  std::size_t size_hint() const override { return source_->size_hint(); }

 private:
  void warn(const char* what) const {
    // The events are read correctly either way; only the next read is slower.
    std::fprintf(stderr, "warning: cannot write the event cache %s: %s\n", cache_file_.c_str(), what);
  }
  void finish() {
    if (!writer_) return;
    std::unique_ptr<EventCacheWriter> writer = std::move(writer_);
    // A file rewritten while it was read must not be cached under its old key.
    const EventCacheKey after = event_cache_key(stat_file_, "", key_.width, key_.height);
    if (after.size != key_.size || after.mtime_ns != key_.mtime_ns) return;
    try {
      writer->commit();
      prune_event_cache(cache_file_.parent_path(), max_cache_bytes_, cache_file_);
    } catch (const std::exception& e) {
      warn(e.what());
    }
  }

  std::unique_ptr<EventStream> source_;
  std::filesystem::path cache_file_;
  EventCacheKey key_;
  std::filesystem::path stat_file_;
  std::uint64_t max_cache_bytes_;
  std::unique_ptr<EventCacheWriter> writer_;
};

}  // namespace

EventCacheKey event_cache_key(const std::filesystem::path& events_txt, int width, int height) {
  return event_cache_key(events_txt, "", width, height);
}

EventCacheKey event_cache_key(const std::filesystem::path& file, const std::string& inside, int width, int height) {
  EventCacheKey key;
  const std::string path = std::filesystem::absolute(file).lexically_normal().string();
  key.source = inside.empty() ? path : path + "#" + inside;
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw InputError(file.string(), "cannot stat file");
  key.size = static_cast<std::uint64_t>(st.st_size);
  key.mtime_ns = static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1'000'000'000 + st.st_mtim.tv_nsec;
  key.width = width;
  key.height = height;
  return key;
}

std::filesystem::path event_cache_file(const std::filesystem::path& cache_dir, const EventCacheKey& key) {
  const std::string id = key.source + "|" + std::to_string(key.width) + "x" + std::to_string(key.height);
  char name[40];
  std::snprintf(name, sizeof name, "%016llx.events", static_cast<unsigned long long>(fnv1a(id.data(), id.size())));
  return cache_dir / name;
}

std::optional<Events> load_event_cache(const std::filesystem::path& cache_file, const EventCacheKey& key) {
  FileDescriptor file{::open(cache_file.c_str(), O_RDONLY)};
  if (file.fd < 0) return std::nullopt;
  const std::optional<Header> header = read_valid_header(file.fd, key);
  if (!header) return std::nullopt;
  Events events;
  detail::reserve_events(events, header->count);
  events.resize(header->count);
  if (!read_exact(file.fd, events.data(), header->count * sizeof(Event))) return std::nullopt;
  return events;
}

std::unique_ptr<EventStream> open_event_cache(const std::filesystem::path& cache_file, const EventCacheKey& key) {
  FileDescriptor file{::open(cache_file.c_str(), O_RDONLY)};
  if (file.fd < 0) return nullptr;
  const std::optional<Header> header = read_valid_header(file.fd, key);
  if (!header) return nullptr;
  auto stream = std::make_unique<CacheStream>(file.fd, header->count);
  file.fd = -1;
  return stream;
}

struct EventCacheWriter::State {
  es::AtomicFile out;
  EventCacheKey key;
  std::uint64_t count = 0;
  std::vector<Event> chunk;
};

EventCacheWriter::EventCacheWriter(const std::filesystem::path& cache_file, EventCacheKey key)
    : state_(new State{es::AtomicFile(cache_file), std::move(key), 0, {}}) {
  const Header placeholder = make_header(state_->key, 0);
  state_->out.write(&placeholder, sizeof placeholder);
  state_->out.write(state_->key.source);
}

EventCacheWriter::~EventCacheWriter() = default;

void EventCacheWriter::append(const Event* events, std::size_t count) {
  // Copy through a zeroed buffer so that struct padding is written as zeros, not as stack garbage.
  constexpr std::size_t kChunk = 1 << 16;
  std::vector<Event>& chunk = state_->chunk;
  if (chunk.empty()) {
    chunk.resize(kChunk);
    std::memset(static_cast<void*>(chunk.data()), 0, kChunk * sizeof(Event));
  }
  for (std::size_t begin = 0; begin < count; begin += kChunk) {
    const std::size_t n = std::min(kChunk, count - begin);
    for (std::size_t i = 0; i < n; ++i) {
      chunk[i].t = events[begin + i].t;
      chunk[i].x = events[begin + i].x;
      chunk[i].y = events[begin + i].y;
      chunk[i].polarity = events[begin + i].polarity;
    }
    state_->out.write(chunk.data(), n * sizeof(Event));
  }
  state_->count += count;
}

void EventCacheWriter::commit() {
  if (state_->count == 0) return;  // an empty cache is never valid: publish nothing
  const Header header = make_header(state_->key, state_->count);
  state_->out.write_at(0, &header, sizeof header);
  state_->out.commit();
}

void write_event_cache(const std::filesystem::path& cache_file, const EventCacheKey& key, const Events& events) {
  EventCacheWriter writer(cache_file, key);
  writer.append(events.data(), events.size());
  writer.commit();
}

std::uint64_t event_cache_max_bytes() { return cache_max_bytes_from_environment("ES_EVENT_CACHE_MAX_GB", 16); }

std::size_t prune_event_cache(const std::filesystem::path& cache_dir, std::uint64_t max_bytes, const std::filesystem::path& keep) {
  std::vector<CacheEntry> entries;
  std::error_code error;
  for (std::filesystem::directory_iterator it(cache_dir, error), end; !error && it != end; it.increment(error)) {
    const std::filesystem::path& file = it->path();
    if (file.extension() != ".events") continue;
    std::error_code stat_error;
    const std::uint64_t size = std::filesystem::file_size(file, stat_error);
    if (stat_error) continue;
    const auto time = std::filesystem::last_write_time(file, stat_error);
    if (stat_error) continue;
    entries.push_back({file, time, size});
  }
  return prune_least_recently_used(std::move(entries), max_bytes, keep, [](const CacheEntry& e) {
    std::error_code remove_error;
    return std::filesystem::remove(e.path, remove_error);
  });
}

std::unique_ptr<EventStream> cached_event_stream(const std::filesystem::path& cache_dir, const EventCacheKey& key,
                                                 const std::filesystem::path& stat_file,
                                                 const std::function<std::unique_ptr<EventStream>()>& open_source) {
  if (cache_dir.empty()) return open_source();
  // Read first, so that a bad bound is an input error (exit 2) whether or not the cache is hit.
  const std::uint64_t max_cache_bytes = event_cache_max_bytes();
  const std::filesystem::path cache_file = event_cache_file(cache_dir, key);
  if (auto cached = open_event_cache(cache_file, key)) {
    // A hit makes the file the most recently used (prune_event_cache removes the oldest first).
    std::error_code ignored;
    std::filesystem::last_write_time(cache_file, std::filesystem::file_time_type::clock::now(), ignored);
    return cached;
  }
  return std::make_unique<TeeStream>(open_source(), cache_file, key, stat_file, max_cache_bytes);
}

}  // namespace es::io
