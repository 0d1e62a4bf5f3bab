// read_events: events.txt through mmap and the fast parser, with the binary cache in front.
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <iostream>
#include <string_view>

#include "es/core/error.hpp"
#include "es/core/paths.hpp"
#include "es/io/event_cache.hpp"
#include "es/io/events_text.hpp"
#include "es/io/sequence.hpp"

namespace es::io {
namespace {

// The whole file mapped read-only; unmapped on destruction.
class MappedFile {
 public:
  explicit MappedFile(const std::filesystem::path& path) {
    fd_ = ::open(path.c_str(), O_RDONLY);
    if (fd_ < 0) throw InputError(path.string(), "cannot open file (missing or unreadable)");
    struct stat st {};
    if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) throw InputError(path.string(), "not a regular file");
    size_ = static_cast<std::size_t>(st.st_size);
    if (size_ == 0) return;
    void* map = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd_, 0);
    if (map == MAP_FAILED) throw InputError(path.string(), "cannot map file into memory");
    data_ = static_cast<const char*>(map);
    ::madvise(map, size_, MADV_SEQUENTIAL);
  }
  ~MappedFile() {
    if (data_ != nullptr) ::munmap(const_cast<char*>(data_), size_);
    if (fd_ >= 0) ::close(fd_);
  }
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  std::string_view text() const { return {data_ == nullptr ? "" : data_, size_}; }

 private:
  int fd_ = -1;
  const char* data_ = nullptr;
  std::size_t size_ = 0;
};

void check_sensor_size(const std::filesystem::path& file, int width, int height) {
  if (width <= 0 || height <= 0 || width > 65535 || height > 65535) {
    throw InputError(file.string(), "sensor size " + std::to_string(width) + "x" + std::to_string(height) +
                                        " is not a size in [1, 65535]x[1, 65535]");
  }
}

}  // namespace

Events read_events(const std::filesystem::path& events_txt, const ReadOptions& options) {
  check_sensor_size(events_txt, options.width, options.height);
  if (!options.use_cache) return parse_events_text(MappedFile(events_txt).text(), events_txt.string(), options.width, options.height);

  if (!std::filesystem::exists(events_txt)) throw InputError(events_txt.string(), "cannot open file (missing or unreadable)");
  const EventCacheKey key = event_cache_key(events_txt, options.width, options.height);
  const std::filesystem::path cache_dir = options.cache_dir.empty() ? user_cache_dir() / "events" : options.cache_dir;
  const std::filesystem::path cache_file = event_cache_file(cache_dir, key);
  if (auto cached = load_event_cache(cache_file, key)) return std::move(*cached);

  Events events = parse_events_text(MappedFile(events_txt).text(), events_txt.string(), options.width, options.height);
  // A file rewritten while it was parsed must not be cached under its old key.
  const EventCacheKey after = event_cache_key(events_txt, options.width, options.height);
  if (after.size != key.size || after.mtime_ns != key.mtime_ns) return events;
  try {
    write_event_cache(cache_file, key, events);
  } catch (const std::exception& e) {
    // The events are read correctly either way; only the next read is slower.
    std::cerr << "warning: cannot write the event cache " << cache_file.string() << ": " << e.what() << "\n";
  }
  return events;
}

}  // namespace es::io
