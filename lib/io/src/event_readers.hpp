#pragma once
// The readers behind the event streams of each form: the events.txt parser over any byte source
// (a file, a zip entry), read block by block (byte_blocks.cpp), parsed where the block lies.
#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include "es/io/dataset.hpp"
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
  /// Whether making the bytes costs more than parsing them (inflating), so that ReaderThread::automatic
  /// makes them in a reader thread.
  virtual bool costly() const { return false; }
  /// Called with every block of bytes read, in order, in the caller's thread before the block is
  /// parsed: a check of the bytes (a deflated entry's CRC-32) done there rather than by a busier
  /// reader thread. Throws InputError when the bytes are found wrong.
  virtual void check(std::string_view /*block*/) {}
};

/// Bytes parsed into events go in blocks of this size: a block and the batch of events parsed from
/// it stay in a core's 2 MB L2 (the text stream writes, then reads each block once).
constexpr std::size_t kTextBlockBytes = std::size_t{512} << 10;

/// A byte source cut into blocks, parsed in place. Every block but the last holds exactly
/// `block_size` bytes, whoever fills it, so that the blocks (and the batches parsed from them) are
/// the same with and without a reader thread.
class ByteBlocks {
 public:
  virtual ~ByteBlocks() = default;
  /// The next block, valid until the next call; empty at the end. Throws what the source threw
  /// (with a reader thread: here, in the caller, after the blocks before the failure).
  virtual std::string_view next() = 0;
  /// The source's size() (0 if unknown).
  virtual std::size_t size() const = 0;
};

/// Blocks read from `source` by the caller, or (`thread`) filled ahead by a reader thread into a
/// ring of `ring` buffers while the caller parses. Destroying the blocks stops and joins the
/// thread, whatever it was doing.
std::unique_ptr<ByteBlocks> byte_blocks(std::unique_ptr<ByteSource> source, bool thread,
                                        std::size_t block_size = kTextBlockBytes, std::size_t ring = 4);

/// Whether `option` puts `source` in a reader thread.
bool use_reader_thread(ReaderThread option, const ByteSource& source);

/// events.txt as a file; throws InputError when it cannot be opened or is not a regular file.
std::unique_ptr<ByteSource> file_bytes(const std::filesystem::path& path);

/// Events parsed from events.txt text, batch by batch (one block's lines each), its bytes made in a
/// reader thread where `thread` says so (use_reader_thread); `name` names the file in errors.
std::unique_ptr<EventStream> text_event_stream(std::unique_ptr<ByteSource> bytes, ReaderThread thread,
                                               std::string name, int width, int height);

/// events.txt as a file, behind the binary cache in `cache_dir` (none if empty).
std::unique_ptr<EventStream> events_txt_stream(const std::filesystem::path& file, int width, int height,
                                               const std::filesystem::path& cache_dir, ReaderThread thread);

/// Throws InputError naming `file` unless the size is in [1, 65535]^2.
void check_sensor_size(const std::filesystem::path& file, int width, int height);

}  // namespace es::io::detail
