// read_events: events.txt through block reads and the fast parser, with the binary cache in front.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <iostream>
#include <vector>
#include <string_view>

#include "es/core/error.hpp"
#include "es/core/paths.hpp"
#include "es/io/event_cache.hpp"
#include "es/io/events_text.hpp"
#include "es/io/sequence.hpp"
#include "events_memory.hpp"

namespace es::io {
namespace {

// events.txt read in large blocks into one reused buffer: copying from the page cache is cheaper
// than mapping the file page by page, and the buffer's memory is touched only once.
Events parse_events_file(const std::filesystem::path& path, int width, int height) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) throw InputError(path.string(), "cannot open file (missing or unreadable)");
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) throw InputError(path.string(), "not a regular file");
  Events events;
  // ECD lines are at least 18 bytes ("0.000000000 x y p"); guessing 16 rarely regrows, and capacity
  // beyond the end is never touched, so it costs address space only.
  detail::reserve_events(events, static_cast<std::size_t>(st.st_size) / 16 + 1);
  EventsTextParser parser(path.string(), width, height, events);
  std::vector<char> buffer(std::size_t{8} << 20);
  std::size_t carried = 0;  // bytes of an unfinished line at the start of the buffer
  while (true) {
    if (carried == buffer.size()) buffer.resize(buffer.size() * 2);  // a line longer than the buffer
    const ssize_t n = ::read(fd, buffer.data() + carried, buffer.size() - carried);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(path.string(), std::string("cannot read file: ") + std::strerror(errno));
    if (n == 0) break;
    const std::size_t filled = carried + static_cast<std::size_t>(n);
    const char* last_newline = static_cast<const char*>(::memrchr(buffer.data(), '\n', filled));
    if (last_newline == nullptr) {
      carried = filled;
      continue;
    }
    const std::size_t lines_end = static_cast<std::size_t>(last_newline - buffer.data()) + 1;
    parser.parse_lines(buffer.data(), buffer.data() + lines_end);
    carried = filled - lines_end;
    std::memmove(buffer.data(), buffer.data() + lines_end, carried);
  }
  if (carried > 0) parser.parse_last_line(std::string_view(buffer.data(), carried));
  parser.finish();
  return events;
}

void check_sensor_size(const std::filesystem::path& file, int width, int height) {
  if (width <= 0 || height <= 0 || width > 65535 || height > 65535) {
    throw InputError(file.string(), "sensor size " + std::to_string(width) + "x" + std::to_string(height) +
                                        " is not a size in [1, 65535]x[1, 65535]");
  }
}

}  // namespace

Events read_events(const std::filesystem::path& events_txt, const ReadOptions& options) {
  check_sensor_size(events_txt, options.width, options.height);
  if (!options.use_cache) return parse_events_file(events_txt, options.width, options.height);

  if (!std::filesystem::exists(events_txt)) throw InputError(events_txt.string(), "cannot open file (missing or unreadable)");
  const EventCacheKey key = event_cache_key(events_txt, options.width, options.height);
  const std::filesystem::path cache_dir = options.cache_dir.empty() ? user_cache_dir() / "events" : options.cache_dir;
  const std::filesystem::path cache_file = event_cache_file(cache_dir, key);
  if (auto cached = load_event_cache(cache_file, key)) return std::move(*cached);

  Events events = parse_events_file(events_txt, options.width, options.height);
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
