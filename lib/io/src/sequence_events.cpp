// read_events and the events.txt stream: block reads and the fast parser, with the binary cache in
// front.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <string_view>
#include <vector>

#include "es/core/error.hpp"
#include "es/io/event_cache.hpp"
#include "es/io/events_text.hpp"
#include "es/io/sequence.hpp"
#include "event_readers.hpp"
#include "events_memory.hpp"

namespace es::io {
namespace detail {
namespace {

class FileBytes : public ByteSource {
 public:
  explicit FileBytes(const std::filesystem::path& path) : path_(path.string()) {
    fd_ = ::open(path.c_str(), O_RDONLY);
    if (fd_ < 0) throw InputError(path_, "cannot open file (missing or unreadable)");
    struct stat st {};
    if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
      ::close(fd_);
      throw InputError(path_, "not a regular file");
    }
    size_ = static_cast<std::size_t>(st.st_size);
  }
  std::size_t size() const override { return size_; }
  ~FileBytes() override { ::close(fd_); }
  std::size_t read(char* out, std::size_t size) override {
    while (true) {
      const ssize_t n = ::read(fd_, out, size);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throw InputError(path_, std::string("cannot read file: ") + std::strerror(errno));
      return static_cast<std::size_t>(n);
    }
  }

 private:
  std::string path_;
  int fd_ = -1;
  std::size_t size_ = 0;
};

// Copying from the page cache into one reused buffer is cheaper than mapping a file page by page,
// and the buffer's memory is touched only once. Each batch is the whole lines of one block.
class TextEventStream : public EventStream {
 public:
  TextEventStream(std::unique_ptr<ByteSource> bytes, std::string name, int width, int height)
      : bytes_(std::move(bytes)), parser_(std::move(name), width, height), buffer_(kBlock) {}

  bool next(Events& batch) override {
    batch.clear();
    while (batch.empty() && !done_) {
      if (carried_ == buffer_.size()) buffer_.resize(buffer_.size() * 2);  // a line longer than the buffer
      const std::size_t n = bytes_->read(buffer_.data() + carried_, buffer_.size() - carried_);
      if (n == 0) {
        done_ = true;
        if (carried_ > 0) parser_.parse_last_line(std::string_view(buffer_.data(), carried_), batch);
        parser_.finish();
        break;
      }
      const std::size_t filled = carried_ + n;
      const char* last_newline = static_cast<const char*>(::memrchr(buffer_.data(), '\n', filled));
      if (last_newline == nullptr) {
        carried_ = filled;
        continue;
      }
      const std::size_t lines_end = static_cast<std::size_t>(last_newline - buffer_.data()) + 1;
      // ECD lines are at least 18 bytes: one event per 16 bytes rarely regrows the batch.
      batch.reserve(lines_end / 16 + 1);
      parser_.parse_lines(buffer_.data(), buffer_.data() + lines_end, batch);
      carried_ = filled - lines_end;
      std::memmove(buffer_.data(), buffer_.data() + lines_end, carried_);
    }
    return !batch.empty();
  }
  // ECD lines are at least 18 bytes ("0.000000000 x y p"); 16 leaves room for shorter ones.
  std::size_t size_hint() const override { return bytes_->size() / 16 + 1; }

 private:
  static constexpr std::size_t kBlock = std::size_t{4} << 20;
  std::unique_ptr<ByteSource> bytes_;
  EventsTextParser parser_;
  std::vector<char> buffer_;
  std::size_t carried_ = 0;  // bytes of an unfinished line at the start of the buffer
  bool done_ = false;
};

}  // namespace

std::unique_ptr<ByteSource> file_bytes(const std::filesystem::path& path) { return std::make_unique<FileBytes>(path); }

std::unique_ptr<EventStream> text_event_stream(std::unique_ptr<ByteSource> bytes, std::string name, int width,
                                               int height) {
  return std::make_unique<TextEventStream>(std::move(bytes), std::move(name), width, height);
}

std::unique_ptr<EventStream> events_txt_stream(const std::filesystem::path& file, int width, int height,
                                               const std::filesystem::path& cache_dir) {
  check_sensor_size(file, width, height);
  auto open_text = [=] { return text_event_stream(file_bytes(file), file.string(), width, height); };
  if (cache_dir.empty()) return open_text();
  if (!std::filesystem::exists(file)) throw InputError(file.string(), "cannot open file (missing or unreadable)");
  return cached_event_stream(cache_dir, event_cache_key(file, width, height), file, open_text);
}

void check_sensor_size(const std::filesystem::path& file, int width, int height) {
  if (width <= 0 || height <= 0 || width > 65535 || height > 65535) {
    throw InputError(file.string(), "sensor size " + std::to_string(width) + "x" + std::to_string(height) +
                                        " is not a size in [1, 65535]x[1, 65535]");
  }
}

}  // namespace detail

Events collect_events(EventStream& stream) {
  Events all;
  // Capacity beyond the end is never touched, so a generous hint costs address space only.
  if (const std::size_t hint = stream.size_hint()) detail::reserve_events(all, hint);
  Events batch;
  while (stream.next(batch)) {
    if (all.size() + batch.size() > all.capacity()) detail::reserve_events(all, 2 * (all.size() + batch.size()));
    all.insert(all.end(), batch.begin(), batch.end());
  }
  return all;
}

namespace {

class MemoryEventStream : public EventStream {
 public:
  MemoryEventStream(const Events& events, std::size_t batch) : events_(events), batch_(std::max<std::size_t>(batch, 1)) {}
  bool next(Events& batch) override {
    const std::size_t n = std::min(batch_, events_.size() - next_);
    batch.assign(events_.begin() + static_cast<std::ptrdiff_t>(next_),
                 events_.begin() + static_cast<std::ptrdiff_t>(next_ + n));
    next_ += n;
    return n > 0;
  }
  std::size_t size_hint() const override { return events_.size() - next_; }

 private:
  const Events& events_;
  std::size_t batch_;
  std::size_t next_ = 0;
};

}  // namespace

std::unique_ptr<EventStream> memory_event_stream(const Events& events, std::size_t batch) {
  return std::make_unique<MemoryEventStream>(events, batch);
}

Events read_events(const std::filesystem::path& events_txt, const ReadOptions& options) {
  return collect_events(*detail::events_txt_stream(events_txt, options.width, options.height, event_cache_dir(options)));
}

}  // namespace es::io
