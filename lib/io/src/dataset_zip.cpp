// A sequence as a .zip of the ECD text layout, read in place with libzip: events.txt streams out of
// its entry block by block, the small tables are read whole, images decoded when asked for. A
// deflated events.txt is inflated by ISA-L (igzip, ~3x zlib's speed; libzip hands over the raw
// deflate data), by default in a reader thread (byte_blocks.cpp), its CRC-32 checked against the
// entry's at the end.
#include <isa-l/crc.h>
#include <isa-l/igzip_lib.h>
#include <zip.h>

#include <algorithm>
#include <mutex>
#include <opencv2/imgcodecs.hpp>

#include "dataset_readers.hpp"
#include "es/core/error.hpp"
#include "es/io/event_cache.hpp"
#include "es/io/tum.hpp"
#include "event_readers.hpp"

namespace es::io::detail {
namespace {

constexpr const char* kLayout[] = {"events.txt", "imu.txt", "groundtruth.txt", "images.txt", "calib.txt"};

// One open archive, shared by the dataset, its streams and its images' loaders.
struct Archive {
  std::filesystem::path path;
  zip_t* zip = nullptr;
  std::mutex mutex;  // a zip_t is not safe to use from two threads
  ~Archive() {
    if (zip != nullptr) zip_discard(zip);
  }
  std::string name_of(const std::string& entry) const { return path.string() + "/" + entry; }
};

std::string libzip_error(int code) {
  zip_error_t error;
  zip_error_init_with_code(&error, code);
  std::string text = zip_error_strerror(&error);
  zip_error_fini(&error);
  return text;
}

// An entry's bytes as they are inflated; the CRC is checked by libzip at the end.
class EntryBytes : public ByteSource {
 public:
  EntryBytes(std::shared_ptr<Archive> archive, const std::string& entry) : archive_(std::move(archive)), entry_(entry) {
    std::lock_guard<std::mutex> lock(archive_->mutex);
    zip_stat_t st;
    zip_stat_init(&st);
    if (zip_stat(archive_->zip, entry.c_str(), 0, &st) == 0 && (st.valid & ZIP_STAT_SIZE)) size_ = st.size;
    file_ = zip_fopen(archive_->zip, entry.c_str(), 0);
    if (file_ == nullptr) {
      throw InputError(archive_->name_of(entry), std::string("cannot open the zip entry: ") +
                                                     zip_strerror(archive_->zip) + " (expected a stored or deflated entry)");
    }
  }
  ~EntryBytes() override {
    std::lock_guard<std::mutex> lock(archive_->mutex);
    zip_fclose(file_);
  }
  std::size_t read(char* out, std::size_t size) override {
    std::lock_guard<std::mutex> lock(archive_->mutex);
    const zip_int64_t n = zip_fread(file_, out, size);
    if (n < 0) {
      throw InputError(archive_->name_of(entry_), std::string("corrupt zip entry: ") + zip_file_strerror(file_) +
                                                      " (expected the entry's compressed data with a matching CRC)");
    }
    return static_cast<std::size_t>(n);
  }
  std::size_t size() const override { return size_; }

 private:
  std::shared_ptr<Archive> archive_;
  std::string entry_;
  zip_file_t* file_ = nullptr;
  std::size_t size_ = 0;
};

// A deflated entry's bytes inflated by ISA-L from its raw deflate data (libzip's ZIP_FL_COMPRESSED:
// libzip checks nothing then), the size and the CRC-32 of the output checked against the
// directory's, as libzip checks them. The CRC is ISA-L's too, computed in check(), i.e. by the
// caller as it takes each block, which keeps the reader thread (the slower of the two) lighter. Stored entries
// stay with libzip: it computes their CRC whatever the flags (zlib's crc32, ~8 % of a stored read).
class IgzipEntryBytes : public ByteSource {
 public:
  IgzipEntryBytes(std::shared_ptr<Archive> archive, const std::string& entry, std::uint32_t crc, std::size_t size)
      : archive_(std::move(archive)), entry_(entry), crc_(crc), size_(size), in_(std::size_t{1} << 20) {
    std::lock_guard<std::mutex> lock(archive_->mutex);
    file_ = zip_fopen(archive_->zip, entry.c_str(), ZIP_FL_COMPRESSED);
    if (file_ == nullptr) {
      throw InputError(archive_->name_of(entry), std::string("cannot open the zip entry: ") + zip_strerror(archive_->zip));
    }
    isal_inflate_init(&state_);
    state_.crc_flag = ISAL_DEFLATE;  // raw deflate, no checksum: check() computes the CRC
  }
  ~IgzipEntryBytes() override {
    std::lock_guard<std::mutex> lock(archive_->mutex);
    zip_fclose(file_);
  }
  std::size_t size() const override { return size_; }
  bool costly() const override { return true; }

  std::size_t read(char* out, std::size_t size) override {
    while (!finished_) {
      if (state_.avail_in == 0 && !input_done_) {
        std::lock_guard<std::mutex> lock(archive_->mutex);
        const zip_int64_t n = zip_fread(file_, in_.data(), in_.size());
        if (n < 0) fail(std::string("cannot read its data: ") + zip_file_strerror(file_));
        input_done_ = n == 0;
        state_.next_in = in_.data();
        state_.avail_in = static_cast<std::uint32_t>(n);
      }
      state_.next_out = reinterpret_cast<std::uint8_t*>(out);
      state_.avail_out = static_cast<std::uint32_t>(std::min<std::size_t>(size, std::uint32_t{1} << 30));
      const std::uint32_t room = state_.avail_out;
      const int status = isal_inflate(&state_);
      if (status != ISAL_DECOMP_OK) fail("inflate error " + std::to_string(status));
      const std::size_t produced = room - state_.avail_out;
      total_ += produced;
      if (state_.block_state == ISAL_BLOCK_FINISH) {
        finished_ = true;
        if (total_ != size_) fail("its size differs from the directory's");
      } else if (produced == 0 && input_done_ && state_.avail_in == 0) {
        fail("its deflate data ends early");
      }
      if (produced > 0) return produced;
    }
    return 0;
  }

  // The bytes come here in order, all of them (read() makes exactly size_ or fails); the CRC of
  // the whole is compared once the last byte has passed.
  void check(std::string_view block) override {
    checked_crc_ = crc32_gzip_refl(checked_crc_, reinterpret_cast<const unsigned char*>(block.data()), block.size());
    checked_ += block.size();
    if (checked_ == size_ && checked_crc_ != crc_) fail("CRC mismatch");
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(archive_->name_of(entry_),
                     "corrupt zip entry: " + what + " (expected the entry's compressed data with a matching CRC)");
  }
  std::shared_ptr<Archive> archive_;
  std::string entry_;
  std::uint32_t crc_;
  std::size_t size_;
  zip_file_t* file_ = nullptr;
  inflate_state state_{};
  std::vector<std::uint8_t> in_;
  bool input_done_ = false, finished_ = false;
  std::size_t total_ = 0;             // made by read() (the reader thread's)
  std::size_t checked_ = 0;           // seen by check() (the caller's)
  std::uint32_t checked_crc_ = 0;
};

// The bytes of an entry: ISA-L for deflated ones (whose CRC the directory gives), libzip otherwise.
std::unique_ptr<ByteSource> entry_bytes(const std::shared_ptr<Archive>& archive, const std::string& entry) {
  zip_stat_t st;
  zip_stat_init(&st);
  {
    std::lock_guard<std::mutex> lock(archive->mutex);
    if (zip_stat(archive->zip, entry.c_str(), 0, &st) != 0) st.valid = 0;
  }
  constexpr zip_uint64_t kNeeded = ZIP_STAT_COMP_METHOD | ZIP_STAT_CRC | ZIP_STAT_SIZE | ZIP_STAT_ENCRYPTION_METHOD;
  if ((st.valid & kNeeded) == kNeeded && st.comp_method == ZIP_CM_DEFLATE && st.encryption_method == ZIP_EM_NONE) {
    return std::make_unique<IgzipEntryBytes>(archive, entry, st.crc, static_cast<std::size_t>(st.size));
  }
  return std::make_unique<EntryBytes>(archive, entry);
}

std::string read_entry(const std::shared_ptr<Archive>& archive, const std::string& entry) {
  EntryBytes bytes(archive, entry);
  std::string text;
  char block[1 << 16];
  while (const std::size_t n = bytes.read(block, sizeof block)) text.append(block, n);
  return text;
}

class ZipDataset : public Dataset {
 public:
  ZipDataset(std::filesystem::path path, std::shared_ptr<Archive> archive, std::string prefix,
             ReaderThread reader_thread)
      : Dataset(std::move(path)), archive_(std::move(archive)), prefix_(std::move(prefix)),
        reader_thread_(reader_thread) {}
  DatasetFormat format() const override { return DatasetFormat::zip; }
  std::string events_name() const override { return prefix_ + "events.txt"; }
  std::string imu_name() const override { return prefix_ + "imu.txt"; }
  std::string groundtruth_name() const override { return prefix_ + "groundtruth.txt"; }
  std::string images_name() const override { return prefix_ + "images.txt"; }
  std::string calib_name() const override { return prefix_ + "calib.txt"; }
  bool has_events() const override { return has(events_name()); }
  bool has_imu() const override { return has(imu_name()); }
  bool has_groundtruth() const override { return has(groundtruth_name()); }
  bool has_images() const override { return has(images_name()); }
  bool has_calib() const override { return has(calib_name()); }

  std::unique_ptr<EventStream> events(int width, int height, const std::filesystem::path& cache_dir) const override {
    const std::string entry = events_name();
    check_sensor_size(archive_->name_of(entry), width, height);
    if (!has(entry)) throw InputError(archive_->name_of(entry), "missing: the archive has no such entry");
    std::shared_ptr<Archive> archive = archive_;
    auto open_text = [archive, entry, width, height, thread = reader_thread_] {
      return text_event_stream(entry_bytes(archive, entry), thread, archive->name_of(entry), width, height);
    };
    if (cache_dir.empty()) return open_text();
    return cached_event_stream(cache_dir, event_cache_key(path(), entry, width, height), path(), open_text);
  }
  ImuSamples imu() const override { return parse_imu_text(archive_->name_of(imu_name()), read_entry(archive_, imu_name())); }
  Trajectory groundtruth(bool normalized = true) const override {
    return parse_tum_text(archive_->name_of(groundtruth_name()), read_entry(archive_, groundtruth_name()), normalized);
  }
  std::vector<ImageEntry> images() const override {
    std::vector<ImageEntry> images = parse_images_text(archive_->name_of(images_name()), read_entry(archive_, images_name()));
    for (ImageEntry& image : images) {
      const std::string entry = (std::filesystem::path(prefix_) / image.path).lexically_normal().generic_string();
      image.path = archive_->name_of(entry);
      std::shared_ptr<Archive> archive = archive_;
      image.load = [archive, entry](cv::Mat& gray) {
        const std::string bytes = read_entry(archive, entry);
        gray = cv::imdecode(cv::Mat(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<char*>(bytes.data())),
                            cv::IMREAD_GRAYSCALE);
      };
    }
    return images;
  }
  PinholeRadtan calib(int width, int height) const override {
    return parse_calib_text(archive_->name_of(calib_name()), read_entry(archive_, calib_name()), width, height);
  }

 private:
  bool has(const std::string& entry) const {
    std::lock_guard<std::mutex> lock(archive_->mutex);
    return zip_name_locate(archive_->zip, entry.c_str(), 0) >= 0;
  }
  std::shared_ptr<Archive> archive_;
  std::string prefix_;
  ReaderThread reader_thread_;
};

}  // namespace

std::unique_ptr<Dataset> open_zip_dataset(const std::filesystem::path& path, ReaderThread reader_thread) {
  auto archive = std::make_shared<Archive>();
  archive->path = path;
  int code = 0;
  archive->zip = zip_open(path.c_str(), ZIP_RDONLY | ZIP_CHECKCONS, &code);
  if (archive->zip == nullptr) {
    throw InputError(path.string(), "not a readable zip archive: " + libzip_error(code) +
                                        " (expected a zip of the ECD layout: events.txt, imu.txt, groundtruth.txt, ...)");
  }
  // The layout's files at the top or in one folder ("boxes_6dof/events.txt"): the shallowest wins.
  std::string prefix;
  std::size_t best_depth = std::string::npos;
  const zip_int64_t entries = zip_get_num_entries(archive->zip, 0);
  for (zip_int64_t i = 0; i < entries; ++i) {
    const char* raw = zip_get_name(archive->zip, static_cast<zip_uint64_t>(i), 0);
    if (raw == nullptr) continue;
    const std::string name = raw;
    const std::size_t slash = name.rfind('/');
    const std::string base = slash == std::string::npos ? name : name.substr(slash + 1);
    bool layout = false;
    for (const char* file : kLayout) layout = layout || base == file;
    if (!layout) continue;
    const std::size_t depth = static_cast<std::size_t>(std::count(name.begin(), name.end(), '/'));
    if (depth < best_depth) {
      best_depth = depth;
      prefix = slash == std::string::npos ? "" : name.substr(0, slash + 1);
    }
  }
  if (best_depth == std::string::npos) {
    throw InputError(path.string(), "no sequence in the zip archive: expected events.txt, imu.txt, groundtruth.txt, "
                                    "images.txt or calib.txt at its top level or in one folder");
  }
  return std::make_unique<ZipDataset>(path, std::move(archive), std::move(prefix), reader_thread);
}

}  // namespace es::io::detail
