#include "es/io/event_cache.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <type_traits>
#include <vector>

#include "atomic_stream.hpp"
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

EventCacheKey event_cache_key(const std::filesystem::path& events_txt, int width, int height) {
  EventCacheKey key;
  key.source = std::filesystem::absolute(events_txt).lexically_normal().string();
  struct stat st {};
  if (::stat(key.source.c_str(), &st) != 0) throw InputError(events_txt.string(), "cannot stat file");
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
  struct stat st {};
  Header header{};
  if (::fstat(file.fd, &st) != 0 || !read_exact(file.fd, &header, sizeof header)) return std::nullopt;
  if (std::memcmp(header.magic, kMagic, sizeof kMagic) != 0 || header.version != kFormatVersion ||
      header.event_size != sizeof(Event) || header.source_length != key.source.size() ||
      header.source_size != key.size || header.source_mtime_ns != key.mtime_ns || header.width != key.width ||
      header.height != key.height) {
    return std::nullopt;
  }
  std::string source(key.source.size(), '\0');
  if (!read_exact(file.fd, source.data(), source.size()) || source != key.source) return std::nullopt;
  if (header.checksum != header_checksum(header, source)) return std::nullopt;
  // A short or overlong file is damaged; the size check also bounds the allocation below.
  const std::uint64_t expected_size = sizeof header + header.source_length + header.count * sizeof(Event);
  if (header.count == 0 || header.count > static_cast<std::uint64_t>(st.st_size) / sizeof(Event) ||
      static_cast<std::uint64_t>(st.st_size) != expected_size) {
    return std::nullopt;
  }
  Events events;
  detail::reserve_events(events, header.count);
  events.resize(header.count);
  if (!read_exact(file.fd, events.data(), header.count * sizeof(Event))) return std::nullopt;
  return events;
}

void write_event_cache(const std::filesystem::path& cache_file, const EventCacheKey& key, const Events& events) {
  Header header{};
  std::memcpy(header.magic, kMagic, sizeof kMagic);
  header.version = kFormatVersion;
  header.event_size = sizeof(Event);
  header.count = events.size();
  header.source_size = key.size;
  header.source_mtime_ns = key.mtime_ns;
  header.width = key.width;
  header.height = key.height;
  header.source_length = key.source.size();
  header.checksum = header_checksum(header, key.source);
  detail::AtomicStream out(cache_file);
  out.write(&header, sizeof header);
  out.write(key.source);
  // Copy through a zeroed buffer so that struct padding is written as zeros, not as stack garbage.
  constexpr std::size_t kChunk = 1 << 16;
  std::vector<Event> chunk(kChunk);
  std::memset(static_cast<void*>(chunk.data()), 0, kChunk * sizeof(Event));
  for (std::size_t begin = 0; begin < events.size(); begin += kChunk) {
    const std::size_t n = std::min(kChunk, events.size() - begin);
    for (std::size_t i = 0; i < n; ++i) {
      chunk[i].t = events[begin + i].t;
      chunk[i].x = events[begin + i].x;
      chunk[i].y = events[begin + i].y;
      chunk[i].polarity = events[begin + i].polarity;
    }
    out.write(chunk.data(), n * sizeof(Event));
  }
  out.commit();
}

}  // namespace es::io
