#pragma once
// The readers behind the event streams of each form: the events.txt parser over any byte source
// (a file, a zip entry), read in large blocks into one reused buffer.
#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>

#include "es/io/event_stream.hpp"

namespace es::io::detail {

/// The bytes of a file or an archive entry, in order.
class ByteSource {
 public:
  virtual ~ByteSource() = default;
  /// Up to `size` bytes into `out`; 0 at the end. Throws InputError when the bytes cannot be read.
  virtual std::size_t read(char* out, std::size_t size) = 0;
  /// The number of bytes in all, 0 if unknown.
  virtual std::size_t size() const { return 0; }
};

/// events.txt as a file; throws InputError when it cannot be opened or is not a regular file.
std::unique_ptr<ByteSource> file_bytes(const std::filesystem::path& path);

/// Events parsed from events.txt text, batch by batch; `name` names the file in errors.
std::unique_ptr<EventStream> text_event_stream(std::unique_ptr<ByteSource> bytes, std::string name, int width,
                                               int height);

/// events.txt as a file, behind the binary cache in `cache_dir` (none if empty).
std::unique_ptr<EventStream> events_txt_stream(const std::filesystem::path& file, int width, int height,
                                               const std::filesystem::path& cache_dir);

/// Throws InputError naming `file` unless the size is in [1, 65535]^2.
void check_sensor_size(const std::filesystem::path& file, int width, int height);

}  // namespace es::io::detail
