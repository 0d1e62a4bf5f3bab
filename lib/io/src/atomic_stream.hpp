#pragma once
// A file written in pieces but published whole: bytes go to a temporary file beside the target,
// which replaces the target only on commit() (fsync, rename). Used where the content is too large
// to build in memory first (events.txt of 10^8 events, the binary event cache).
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

namespace es::io::detail {

class AtomicStream {
 public:
  /// Creates the directory and the temporary file; throws std::runtime_error.
  explicit AtomicStream(std::filesystem::path target);
  ~AtomicStream();  ///< removes the temporary file unless committed
  AtomicStream(const AtomicStream&) = delete;
  AtomicStream& operator=(const AtomicStream&) = delete;

  void write(const void* data, std::size_t size);
  void write(std::string_view text) { write(text.data(), text.size()); }
  /// Overwrites bytes already written (a header completed at the end).
  void write_at(std::size_t offset, const void* data, std::size_t size);
  /// Flushes to disk and renames over the target.
  void commit();

 private:
  std::filesystem::path target_;
  std::string tmp_;
  int fd_ = -1;
};

}  // namespace es::io::detail
