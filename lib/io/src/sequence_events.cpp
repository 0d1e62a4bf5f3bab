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

// Each batch is the lines that end in one block, parsed where the block lies (no copy between the
// reader and the parser); a line cut by the block's end is carried to the next.
class TextEventStream : public EventStream {
 public:
  TextEventStream(std::unique_ptr<ByteBlocks> blocks, std::string name, int width, int height)
      : blocks_(std::move(blocks)), parser_(std::move(name), width, height) {}

  bool next(Events& batch) override {
    batch.clear();
    while (batch.empty() && !done_) {
      const std::string_view block = blocks_->next();
      if (block.empty()) {
        done_ = true;
        if (!carried_.empty()) parser_.parse_last_line(carried_, batch);
        parser_.finish();
        break;
      }
      const char* p = block.data();
      const char* const end = p + block.size();
      if (!carried_.empty()) {
        const char* newline = static_cast<const char*>(std::memchr(p, '\n', block.size()));
        if (newline == nullptr) {
          carried_.append(p, block.size());
          continue;
        }
        carried_.append(p, static_cast<std::size_t>(newline + 1 - p));
        parser_.parse_lines(carried_.data(), carried_.data() + carried_.size(), batch);
        carried_.clear();
        p = newline + 1;
      }
      // ECD lines are at least 18 bytes: one event per 16 bytes rarely regrows the batch.
      batch.reserve(batch.size() + static_cast<std::size_t>(end - p) / 16 + 1);
      if (const auto* last_newline = static_cast<const char*>(::memrchr(p, '\n', static_cast<std::size_t>(end - p)))) {
        parser_.parse_lines(p, last_newline + 1, batch);
        p = last_newline + 1;
      }
      carried_.assign(p, end);
    }
    return !batch.empty();
  }
  // ECD lines are at least 18 bytes ("0.000000000 x y p"); 16 leaves room for shorter ones.
  std::size_t size_hint() const override { return blocks_->size() / 16 + 1; }

 private:
  std::unique_ptr<ByteBlocks> blocks_;
  EventsTextParser parser_;
  std::string carried_;  // an unfinished line from the end of the previous block
  bool done_ = false;
};

}  // namespace

std::unique_ptr<ByteSource> file_bytes(const std::filesystem::path& path) { return std::make_unique<FileBytes>(path); }

std::unique_ptr<EventStream> text_event_stream(std::unique_ptr<ByteSource> bytes, ReaderThread thread,
                                               std::string name, int width, int height) {
  const bool threaded = use_reader_thread(thread, *bytes);
  return std::make_unique<TextEventStream>(byte_blocks(std::move(bytes), threaded), std::move(name), width, height);
}

std::unique_ptr<EventStream> events_txt_stream(const std::filesystem::path& file, int width, int height,
                                               const std::filesystem::path& cache_dir, ReaderThread thread) {
  check_sensor_size(file, width, height);
  auto open_text = [=] { return text_event_stream(file_bytes(file), thread, file.string(), width, height); };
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
  return collect_events(*detail::events_txt_stream(events_txt, options.width, options.height, event_cache_dir(options),
                                                   options.reader_thread));
}

}  // namespace es::io
