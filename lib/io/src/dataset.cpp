// open_dataset and the reader of the text layout in a directory.
#include "es/io/dataset.hpp"

#include <opencv2/imgcodecs.hpp>

#include "es/core/error.hpp"
#include "es/io/event_cache.hpp"
#include "es/io/tum.hpp"
#include "dataset_readers.hpp"
#include "event_readers.hpp"

namespace es::io {
namespace {

class DirectoryDataset : public Dataset {
 public:
  DirectoryDataset(std::filesystem::path dir, ReaderThread reader_thread)
      : Dataset(std::move(dir)), reader_thread_(reader_thread) {}
  DatasetFormat format() const override { return DatasetFormat::directory; }
  std::string events_name() const override { return "events.txt"; }
  std::string imu_name() const override { return "imu.txt"; }
  std::string groundtruth_name() const override { return "groundtruth.txt"; }
  std::string images_name() const override { return "images.txt"; }
  std::string calib_name() const override { return "calib.txt"; }
  bool has_events() const override { return exists("events.txt"); }
  bool has_imu() const override { return exists("imu.txt"); }
  bool has_groundtruth() const override { return exists("groundtruth.txt"); }
  bool has_images() const override { return exists("images.txt"); }
  bool has_calib() const override { return exists("calib.txt"); }

  std::unique_ptr<EventStream> events(int width, int height, const std::filesystem::path& cache_dir) const override {
    return detail::events_txt_stream(path() / "events.txt", width, height, cache_dir, reader_thread_);
  }
  ImuSamples imu() const override { return read_imu(path() / "imu.txt"); }
  Trajectory groundtruth(bool normalized = true) const override {
    return read_tum(path() / "groundtruth.txt", normalized);
  }
  std::vector<ImageEntry> images() const override { return read_images(path() / "images.txt"); }
  PinholeRadtan calib(int width, int height) const override { return read_calib(path() / "calib.txt", width, height); }

 private:
  bool exists(const char* name) const { return std::filesystem::exists(path() / name); }
  ReaderThread reader_thread_;
};

bool ends_with(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

const char* format_name(DatasetFormat format) {
  switch (format) {
    case DatasetFormat::directory: return "directory";
    case DatasetFormat::zip: return "zip";
    case DatasetFormat::bag: return "bag";
  }
  return "?";
}

DatasetFormat dataset_format(const std::filesystem::path& path) {
  if (std::filesystem::is_directory(path)) return DatasetFormat::directory;
  const std::string name = path.filename().string();
  const bool zip = ends_with(name, ".zip"), bag = ends_with(name, ".bag");
  if (!std::filesystem::exists(path)) {
    throw InputError(path.string(), zip || bag ? std::string("missing: no such ") + (zip ? "zip archive" : "ROS bag")
                                               : "not a sequence directory (missing or not a directory)");
  }
  if (zip) return DatasetFormat::zip;
  if (bag) return DatasetFormat::bag;
  throw InputError(path.string(), "not a sequence: expected a directory of the ECD layout, a .zip of one, or a ROS .bag");
}

std::unique_ptr<Dataset> open_dataset(const std::filesystem::path& path, const BagTopics& topics,
                                      ReaderThread reader_thread) {
  switch (dataset_format(path)) {
    case DatasetFormat::directory: return std::make_unique<DirectoryDataset>(path, reader_thread);
    case DatasetFormat::zip: return detail::open_zip_dataset(path, reader_thread);
    case DatasetFormat::bag: return detail::open_bag_dataset(path, topics);
  }
  return nullptr;
}

std::string Dataset::where(const std::string& stream_name) const {
  if (format() == DatasetFormat::bag) return path_.string() + ":" + stream_name;
  return (path_ / stream_name).string();
}

std::filesystem::path find_sequence(const std::filesystem::path& root, const std::string& name) {
  const std::filesystem::path dir = root / name;
  if (std::filesystem::is_directory(dir)) return dir;
  for (const char* extension : {".zip", ".bag"}) {
    const std::filesystem::path file = root / (name + extension);
    if (std::filesystem::is_regular_file(file)) return file;
  }
  return dir;
}

bool has_events_imu_groundtruth(const std::filesystem::path& path, const BagTopics& topics) {
  if (std::filesystem::is_directory(path)) {
    for (const char* name : {"events.txt", "imu.txt", "groundtruth.txt"}) {
      if (!std::filesystem::is_regular_file(path / name)) return false;
    }
    return true;
  }
  if (!std::filesystem::is_regular_file(path)) return false;
  const std::unique_ptr<Dataset> dataset = open_dataset(path, topics);
  return dataset->has_events() && dataset->has_imu() && dataset->has_groundtruth();
}

Trajectory read_trajectory(const std::filesystem::path& path, const BagTopics& topics) {
  const bool sequence = std::filesystem::is_directory(path) || path.extension() == ".zip" || path.extension() == ".bag";
  Trajectory trajectory;
  std::string name = path.string();
  if (sequence) {
    const std::unique_ptr<Dataset> dataset = open_dataset(path, topics);
    name = dataset->where(dataset->groundtruth_name());
    if (!dataset->has_groundtruth()) throw InputError(name, "missing: the sequence has no ground truth");
    trajectory = dataset->groundtruth();
  } else {
    trajectory = read_tum(path);
  }
  if (trajectory.empty()) throw InputError(name, "holds no poses; expected TUM lines 't px py pz qx qy qz qw'");
  return trajectory;
}

void load_image_gray(const ImageEntry& image, cv::Mat& gray) {
  if (image.load) {
    image.load(gray);
  } else {
    gray = cv::imread(image.path.string(), cv::IMREAD_GRAYSCALE);
  }
  if (gray.empty()) throw InputError(image.path.string(), "not a readable image");
}

}  // namespace es::io
