#pragma once
// The ECD text layout of a sequence (a directory, or the same files in a .zip; a ROS bag carries the
// same streams: dataset.hpp has one interface over the three forms):
//   events.txt       t x y p               (t seconds, up to 9 decimals; x in [0,W), y in [0,H); p 0/1)
//   imu.txt          t ax ay az gx gy gz   (m/s^2, rad/s)
//   groundtruth.txt  t px py pz qx qy qz qw
//   images.txt       t images/frame_00000000.png
//   calib.txt        fx fy cx cy k1 k2 p1 p2 k3
// Every file is optional to the reader; a tool that needs one asks for it in ReadOptions and gets an
// InputError when it is missing. Bad lines are InputErrors naming file, line, text and expectation.
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "es/core/camera.hpp"
#include "es/core/types.hpp"

namespace cv {
class Mat;
}

namespace es {
class AtomicFile;
}

namespace es::io {

class Dataset;


struct ImageEntry {
  ImageEntry() = default;
  ImageEntry(Nanoseconds t_, std::filesystem::path path_) : t(t_), path(std::move(path_)) {}
  Nanoseconds t = 0;
  std::filesystem::path path;  ///< absolute (resolved against the sequence directory); for an image
                               ///< in a zip or bag, "ARCHIVE/ENTRY" or "BAG:TOPIC@STAMP", for messages
  /// Set for an image inside a zip or bag: its 8-bit gray pixels. Empty: the file `path`.
  std::function<void(cv::Mat&)> load;
};

/// The image as 8-bit gray (CV_8UC1): the file, or the zip entry or bag message it stands for.
/// Throws InputError naming it when it cannot be read or decoded.
void load_image_gray(const ImageEntry& image, cv::Mat& gray);

/// The bag topics of each stream: the ECD's by default; sequences.yaml may set them per sensor.
struct BagTopics {
  std::string events = "/dvs/events";
  std::string imu = "/dvs/imu";
  std::string image = "/dvs/image_raw";
  std::string camera_info = "/dvs/camera_info";
  std::string pose = "/optitrack/davis";
};

/// Whether events.txt's bytes are made (read, inflated) in a reader thread, a few blocks ahead of
/// the caller, who parses them: I/O only, the parse and all numerics stay in the caller's thread,
/// and the events, their batches and every error are the same either way.
enum class ReaderThread {
  automatic,  ///< only where making the bytes costs more than parsing them: a deflated zip entry
  off,
  on,  ///< every text source (a file, a stored entry too)
};

struct ReadOptions {
  int width = 240;   ///< sensor size; events outside it are errors
  int height = 180;
  bool load_events = true;
  bool use_cache = true;              ///< read/write the binary event cache
  std::filesystem::path cache_dir;    ///< empty: user_cache_dir()/events
  bool require_events = false;
  bool require_imu = false;
  bool require_groundtruth = false;
  bool require_images = false;
  bool require_calib = false;
  BagTopics topics;  ///< of a bag (the sensor's in sequences.yaml)
  ReaderThread reader_thread = ReaderThread::automatic;
};

struct Sequence {
  std::filesystem::path dir;  ///< the directory, .zip or .bag read
  int width = 0;
  int height = 0;
  Events events;
  ImuSamples imu;
  Trajectory groundtruth;
  std::vector<ImageEntry> images;
  std::optional<PinholeRadtan> calib;
  bool has_events = false, has_imu = false, has_groundtruth = false, has_images = false;
  std::vector<std::string> missing_files;  ///< files (or bag topics) that are absent, for reporting
};

/// Reads a sequence: an ECD-layout directory, a .zip of one, or a ROS bag (open_dataset). Throws
/// InputError on bad or missing-but-required input.
Sequence read_sequence(const std::filesystem::path& dir, const ReadOptions& options = {});
/// The same from a dataset already open (options.topics are the dataset's).
Sequence read_sequence(const Dataset& dataset, const ReadOptions& options = {});

/// Where the options put the event cache: empty for no cache, else cache_dir or user_cache_dir()/events.
std::filesystem::path event_cache_dir(const ReadOptions& options);

/// Reads events.txt (or its cache). Sensor size bounds x and y.
Events read_events(const std::filesystem::path& events_txt, const ReadOptions& options);
ImuSamples read_imu(const std::filesystem::path& imu_txt);
std::vector<ImageEntry> read_images(const std::filesystem::path& images_txt);
PinholeRadtan read_calib(const std::filesystem::path& calib_txt, int width, int height);
/// The same tables from text in memory (an archive entry); `name` stands for the file in errors.
ImuSamples parse_imu_text(std::string name, std::string text);
/// Image paths stay as written (relative to the sequence); no loaders are set.
std::vector<ImageEntry> parse_images_text(std::string name, std::string text);
PinholeRadtan parse_calib_text(std::string name, std::string text, int width, int height);
/// groundtruth.txt is TUM layout: see tum.hpp (read_tum).

/// Writers of the same layout (es-sim). Each writes atomically and fast enough for 10^8 events.
void write_events(const std::filesystem::path& events_txt, const Events& events);
/// events.txt written piece by piece (es-sim streams its chunks so that memory stays bounded):
/// lines go to a temporary file beside the target, which replaces it on commit(); destroyed
/// uncommitted, the target is left as it was.
class EventsWriter {
 public:
  explicit EventsWriter(const std::filesystem::path& events_txt);
  ~EventsWriter();
  EventsWriter(const EventsWriter&) = delete;
  EventsWriter& operator=(const EventsWriter&) = delete;
  /// Appends events (time-ordered across calls); buffered.
  void append(const Event* events, std::size_t count);
  /// Writes what is buffered, flushes to disk and renames over the target.
  void commit();
  std::size_t count() const { return count_; }

 private:
  void flush();
  std::unique_ptr<es::AtomicFile> out_;
  std::string buffer_;
  std::size_t count_ = 0;
};
void write_imu(const std::filesystem::path& imu_txt, const ImuSamples& imu);
void write_images_txt(const std::filesystem::path& images_txt, const std::vector<ImageEntry>& images,
                      const std::filesystem::path& sequence_dir);
void write_calib(const std::filesystem::path& calib_txt, const PinholeRadtan& camera);

}  // namespace es::io
