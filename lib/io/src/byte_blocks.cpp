// A byte source cut into fixed-size blocks for the text parser: read by the caller into one buffer,
// or filled by a reader thread into a small ring of buffers while the caller parses the previous
// block (inflating a deflated zip entry costs more than parsing it; the two then overlap). The
// thread only makes bytes: what it hands over, and where it fails, is what the caller would have
// read itself.
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "event_readers.hpp"

namespace es::io::detail {
namespace {

// Fills `out` from `source` up to `size` bytes; fewer only at the end of the source.
std::size_t fill(ByteSource& source, char* out, std::size_t size) {
  std::size_t filled = 0;
  while (filled < size) {
    const std::size_t n = source.read(out + filled, size - filled);
    if (n == 0) break;
    filled += n;
  }
  return filled;
}

class DirectBlocks : public ByteBlocks {
 public:
  DirectBlocks(std::unique_ptr<ByteSource> source, std::size_t block_size)
      : source_(std::move(source)), buffer_(block_size) {}
  std::string_view next() override {
    if (done_) return {};
    const std::size_t n = fill(*source_, buffer_.data(), buffer_.size());
    done_ = n < buffer_.size();
    const std::string_view block(buffer_.data(), n);
    source_->check(block);
    return block;
  }
  std::size_t size() const override { return source_->size(); }

 private:
  std::unique_ptr<ByteSource> source_;
  std::vector<char> buffer_;
  bool done_ = false;
};

// Block i goes to slot i % ring. The reader may fill block i once the caller has released block
// i - ring; the caller holds one block (the last it was given) until its next call.
class ThreadedBlocks : public ByteBlocks {
 public:
  ThreadedBlocks(std::unique_ptr<ByteSource> source, std::size_t block_size, std::size_t ring)
      : source_(std::move(source)), size_(source_->size()), block_size_(block_size),
        slots_(std::max<std::size_t>(ring, 2)), filled_(slots_.size(), 0) {
    for (std::vector<char>& slot : slots_) slot.resize(block_size_);
    reader_ = std::thread([this] { produce(); });
  }
  ~ThreadedBlocks() override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    room_.notify_all();
    reader_.join();
  }

  std::string_view next() override {
    std::unique_lock<std::mutex> lock(mutex_);
    if (holding_) {
      holding_ = false;
      ++released_;
      room_.notify_one();
    }
    ready_.wait(lock, [this] { return produced_ > released_ || finished_; });
    if (produced_ > released_) {
      holding_ = true;
      const std::size_t slot = released_ % slots_.size();
      const std::string_view block(slots_[slot].data(), filled_[slot]);
      lock.unlock();
      source_->check(block);  // touches only what the reader never does
      return block;
    }
    if (error_) std::rethrow_exception(error_);
    lock.unlock();
    source_->check({});  // the end, as the caller's reads see it: an empty block
    return {};
  }
  std::size_t size() const override { return size_; }

 private:
  void produce() {
    try {
      for (std::size_t block = 0;; ++block) {
        {
          std::unique_lock<std::mutex> lock(mutex_);
          room_.wait(lock, [&] { return stop_ || block - released_ < slots_.size(); });
          if (stop_) return;
        }
        // The slot is the reader's alone until it is published below.
        const std::size_t slot = block % slots_.size();
        const std::size_t n = fill(*source_, slots_[slot].data(), block_size_);
        std::lock_guard<std::mutex> lock(mutex_);
        filled_[slot] = n;
        if (n > 0) ++produced_;
        if (n < block_size_) {
          finished_ = true;
          ready_.notify_one();
          return;
        }
        ready_.notify_one();
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      error_ = std::current_exception();
      finished_ = true;
      ready_.notify_one();
    }
  }

  std::unique_ptr<ByteSource> source_;
  const std::size_t size_;
  const std::size_t block_size_;
  std::vector<std::vector<char>> slots_;
  std::vector<std::size_t> filled_;
  std::mutex mutex_;
  std::condition_variable ready_;  // the caller waits for a block
  std::condition_variable room_;   // the reader waits for a free slot
  std::size_t produced_ = 0;       // blocks published by the reader
  std::size_t released_ = 0;       // blocks the caller is done with
  bool holding_ = false;           // the caller holds block released_
  bool finished_ = false;          // the reader is done: at the end, or failed (error_)
  bool stop_ = false;
  std::exception_ptr error_;
  std::thread reader_;  // last: started once everything above is in place
};

}  // namespace

std::unique_ptr<ByteBlocks> byte_blocks(std::unique_ptr<ByteSource> source, bool thread, std::size_t block_size,
                                        std::size_t ring) {
  if (thread) return std::make_unique<ThreadedBlocks>(std::move(source), block_size, ring);
  return std::make_unique<DirectBlocks>(std::move(source), block_size);
}

bool use_reader_thread(ReaderThread option, const ByteSource& source) {
  switch (option) {
    case ReaderThread::automatic: return source.costly();
    case ReaderThread::off: return false;
    case ReaderThread::on: return true;
  }
  return false;
}

}  // namespace es::io::detail
