#pragma once
// One dataset interface, one reader per format (as Basalt has): an ECD sequence is a directory of
// the text layout (sequence.hpp), a .zip of that layout (entries read in place, never unpacked), or
// a ROS 1 bag (dvs_msgs/EventArray, sensor_msgs/Imu, sensor_msgs/Image, sensor_msgs/CameraInfo,
// geometry_msgs/PoseStamped, decoded by their published definitions). Events stream out in batches
// in bounded memory; the small streams (IMU, poses, image stamps, calibration) are read whole.
#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "es/core/camera.hpp"
#include "es/core/types.hpp"
#include "es/io/event_stream.hpp"
#include "es/io/sequence.hpp"

namespace es::io {

enum class DatasetFormat { directory, zip, bag };

/// "directory", "zip" or "bag".
const char* format_name(DatasetFormat format);

/// The format of `path`: a directory; a file ending in .zip; a file ending in .bag. Throws
/// InputError for anything else (naming what was expected).
DatasetFormat dataset_format(const std::filesystem::path& path);

class Dataset {
 public:
  virtual ~Dataset() = default;
  virtual DatasetFormat format() const = 0;
  const std::filesystem::path& path() const { return path_; }
  /// A stream's name for messages: "DIR/events.txt", "ARCHIVE.zip/events.txt", "BAG.bag:/dvs/events".
  std::string where(const std::string& stream_name) const;

  /// The stream names of this form, for reports and errors ("events.txt" or "/dvs/events").
  virtual std::string events_name() const = 0;
  virtual std::string imu_name() const = 0;
  virtual std::string groundtruth_name() const = 0;
  virtual std::string images_name() const = 0;
  virtual std::string calib_name() const = 0;

  virtual bool has_events() const = 0;
  virtual bool has_imu() const = 0;
  virtual bool has_groundtruth() const = 0;
  virtual bool has_images() const = 0;
  virtual bool has_calib() const = 0;

  /// The event stream for a sensor of width x height (events outside it are errors). With
  /// `cache_dir` non-empty, the binary event cache there is read when valid and written as the
  /// stream is read to its end.
  virtual std::unique_ptr<EventStream> events(int width, int height, const std::filesystem::path& cache_dir) const = 0;
  virtual ImuSamples imu() const = 0;
  /// Poses with unit quaternions; `normalized` false keeps the numbers as stored (conversions).
  virtual Trajectory groundtruth(bool normalized = true) const = 0;
  /// Image stamps with their loaders (load_image_gray); pixels are read only when asked for.
  virtual std::vector<ImageEntry> images() const = 0;
  virtual PinholeRadtan calib(int width, int height) const = 0;

 protected:
  explicit Dataset(std::filesystem::path path) : path_(std::move(path)) {}

 private:
  std::filesystem::path path_;
};

/// The sequence `name` under a data root in any form: ROOT/NAME (a directory), else ROOT/NAME.zip,
/// else ROOT/NAME.bag; ROOT/NAME when none exists (for the caller's error message).
std::filesystem::path find_sequence(const std::filesystem::path& root, const std::string& name);

/// Whether `path` is a sequence with events, IMU and ground truth (a run of the paper's protocol
/// needs all three): files of the layout, entries of a zip, topics of a bag.
bool has_events_imu_groundtruth(const std::filesystem::path& path, const BagTopics& topics = {});

/// A trajectory from a TUM file, or the ground truth of a sequence in any form (es-eval
/// --groundtruth SEQ). Throws InputError when it holds no pose.
Trajectory read_trajectory(const std::filesystem::path& path, const BagTopics& topics = {});

/// Opens a sequence in any of the three forms. Throws InputError when it is none of them, or when
/// the archive or bag is unreadable (corrupt zip, truncated bag, unsupported chunk codec).
/// `reader_thread` applies to the text forms' event streams (events.txt, a zip's entry).
std::unique_ptr<Dataset> open_dataset(const std::filesystem::path& path, const BagTopics& topics = {},
                                      ReaderThread reader_thread = ReaderThread::automatic);

}  // namespace es::io
