#pragma once
// Results are written whole or not at all: to a temporary file beside the target, flushed to disk,
// renamed over it, and the directory flushed so that the rename itself is durable. A killed
// process leaves either the old file or the new one, never half. The one implementation: whole
// contents (write_file_atomic) and files written in pieces (AtomicFile: events.txt of 10^8 events,
// the binary event cache) both go through AtomicFile.
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

namespace es {

/// A file written in pieces but published whole on commit().
class AtomicFile {
 public:
  /// Creates the directory and the temporary file; throws std::runtime_error.
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();  ///< removes the temporary file unless committed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(const void* data, std::size_t size);
  void write(std::string_view text) { write(text.data(), text.size()); }
  /// Overwrites bytes already written (a header completed at the end).
  void write_at(std::size_t offset, const void* data, std::size_t size);
  /// Flushes to disk, renames over the target and flushes the directory.
  void commit();

 private:
  std::filesystem::path target_;
  std::string tmp_;
  int fd_ = -1;
};

/// Writes `content` to `path` atomically (AtomicFile). Throws std::runtime_error.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

}  // namespace es
