// A sequence as a ROS 1 bag, read with the ROS bag storage library (chunks, indices, bz2/lz4) and
// decoded by the messages' published definitions (ros_messages.hpp). Events stream out message
// by message; the other topics are read whole; images are decoded when asked for.
#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <console_bridge/console.h>

#include <map>
#include <mutex>

#include "bag_records.hpp"
#include "dataset_readers.hpp"
#include "es/core/error.hpp"
#include "es/io/event_cache.hpp"
#include "event_readers.hpp"
#include "ros_messages.hpp"

namespace es::io::detail {
namespace {

struct BagFile {
  std::filesystem::path path;
  rosbag::Bag bag;
  std::mutex mutex;  // a Bag reads through one file position
  std::map<std::string, std::pair<std::string, std::string>> topics;  // topic -> (type, md5)

  std::string name_of(const std::string& topic) const { return path.string() + ":" + topic; }
};

// Runs `body`, turning the storage library's and the decoders' errors into InputErrors that name the
// bag and the topic.
template <typename Body>
auto guarded(const BagFile& file, const std::string& topic, Body body) {
  try {
    return body();
  } catch (const ros1::DecodeError& e) {
    throw InputError(file.name_of(topic), std::string("bad message: ") + e.what());
  } catch (const rosbag::BagException& e) {
    throw InputError(file.name_of(topic), std::string("cannot read the bag: ") + e.what() +
                                              " (expected a complete ROS 1 bag, v2.0, chunks uncompressed, bz2 or lz4)");
  } catch (const ros::Exception& e) {
    throw InputError(file.name_of(topic), std::string("cannot read the bag: ") + e.what());
  }
}

// Checks that `topic` carries `type`; throws InputError naming what it carries instead.
void check_type(const BagFile& file, const std::string& topic, const ros1::MessageType& type) {
  const auto it = file.topics.find(topic);
  if (it == file.topics.end()) throw InputError(file.name_of(topic), std::string("missing: the bag has no such topic (expected ") + type.name + ")");
  const auto& [name, md5] = it->second;
  if (name != type.name || (md5 != type.md5 && md5 != "*")) {
    throw InputError(file.name_of(topic), "unknown message type " + name + " (md5 " + md5 + "), expected " + type.name +
                                              " (md5 " + type.md5 + ")");
  }
}

// A message's bytes as serialized.
void message_bytes(const rosbag::MessageInstance& m, std::vector<std::uint8_t>& out) {
  out.resize(m.size());
  ros::serialization::OStream stream(out.data(), static_cast<std::uint32_t>(out.size()));
  m.write(stream);
}

// Visits every message of `topic` in bag order with its bytes.
template <typename Visit>
void for_each_message(BagFile& file, const std::string& topic, Visit visit) {
  std::lock_guard<std::mutex> lock(file.mutex);
  guarded(file, topic, [&] {
    rosbag::View view(file.bag, rosbag::TopicQuery(topic));
    std::vector<std::uint8_t> bytes;
    for (const rosbag::MessageInstance& m : view) {
      message_bytes(m, bytes);
      visit(m, bytes);
    }
  });
}

void check_order(const BagFile& file, const std::string& topic, bool has_previous, Nanoseconds previous, Nanoseconds t) {
  if (has_previous && t < previous) {
    throw InputError(file.name_of(topic), "a stamp of " + format_seconds(t) + " s after one of " + format_seconds(previous) +
                                              " s (expected stamps in time order)");
  }
}

class BagEventStream : public EventStream {
 public:
  BagEventStream(std::shared_ptr<BagFile> file, std::string topic, int width, int height)
      : file_(std::move(file)), topic_(std::move(topic)), width_(width), height_(height) {
    guarded(*file_, topic_, [&] {
      view_ = std::make_unique<rosbag::View>(file_->bag, rosbag::TopicQuery(topic_));
      it_ = view_->begin();
      return 0;
    });
  }

  bool next(Events& batch) override {
    batch.clear();
    std::lock_guard<std::mutex> lock(file_->mutex);
    guarded(*file_, topic_, [&] {
      while (batch.size() < kBatch && it_ != view_->end()) {
        message_bytes(*it_, bytes_);
        const std::size_t begin = batch.size();
        std::uint32_t width = 0, height = 0;
        ros1::decode_event_array(bytes_.data(), bytes_.size(), batch, width, height);
        if ((width != 0 || height != 0) && (static_cast<int>(width) != width_ || static_cast<int>(height) != height_)) {
          throw InputError(file_->name_of(topic_),
                           "events of a " + std::to_string(width) + "x" + std::to_string(height) + " sensor, expected " +
                               std::to_string(width_) + "x" + std::to_string(height_) +
                               " (the sequence's sensor in sequences.yaml, or --width/--height)");
        }
        check(batch, begin);
        ++it_;
      }
      return 0;
    });
    if (batch.empty()) {
      if (!any_) throw InputError(file_->name_of(topic_), "no events (expected dvs_msgs/EventArray messages with events)");
      return false;
    }
    any_ = true;
    return true;
  }

 private:
  void check(const Events& batch, std::size_t begin) {
    for (std::size_t i = begin; i < batch.size(); ++i) {
      const Event& e = batch[i];
      if (e.x >= width_ || e.y >= height_) {
        throw InputError(file_->name_of(topic_), "an event at (" + std::to_string(e.x) + ", " + std::to_string(e.y) +
                                                     ") at " + format_seconds(e.t) + " s, outside the " +
                                                     std::to_string(width_) + "x" + std::to_string(height_) + " sensor");
      }
      check_order(*file_, topic_, has_previous_, previous_, e.t);
      previous_ = e.t;
      has_previous_ = true;
    }
  }

  static constexpr std::size_t kBatch = std::size_t{1} << 18;
  std::shared_ptr<BagFile> file_;
  std::string topic_;
  int width_, height_;
  std::unique_ptr<rosbag::View> view_;
  rosbag::View::iterator it_;
  std::vector<std::uint8_t> bytes_;
  Nanoseconds previous_ = 0;
  bool has_previous_ = false;
  bool any_ = false;
};

class BagDataset : public Dataset {
 public:
  BagDataset(std::filesystem::path path, std::shared_ptr<BagFile> file, BagTopics topics)
      : Dataset(std::move(path)), file_(std::move(file)), topics_(std::move(topics)) {}
  DatasetFormat format() const override { return DatasetFormat::bag; }
  std::string events_name() const override { return topics_.events; }
  std::string imu_name() const override { return topics_.imu; }
  std::string groundtruth_name() const override { return topics_.pose; }
  std::string images_name() const override { return topics_.image; }
  std::string calib_name() const override { return topics_.camera_info; }
  bool has_events() const override { return has(topics_.events); }
  bool has_imu() const override { return has(topics_.imu); }
  bool has_groundtruth() const override { return has(topics_.pose); }
  bool has_images() const override { return has(topics_.image); }
  bool has_calib() const override { return has(topics_.camera_info); }

  std::unique_ptr<EventStream> events(int width, int height, const std::filesystem::path& cache_dir) const override {
    const std::string& topic = topics_.events;
    check_sensor_size(file_->name_of(topic), width, height);
    check_type(*file_, topic, ros1::kEventArray);
    std::shared_ptr<BagFile> file = file_;
    auto open = [file, topic, width, height]() -> std::unique_ptr<EventStream> {
      return std::make_unique<BagEventStream>(file, topic, width, height);
    };
    if (cache_dir.empty()) return open();
    return cached_event_stream(cache_dir, event_cache_key(path(), topic, width, height), path(), open);
  }

  ImuSamples imu() const override {
    check_type(*file_, topics_.imu, ros1::kImu);
    ImuSamples samples;
    for_each_message(*file_, topics_.imu, [&](const rosbag::MessageInstance&, const std::vector<std::uint8_t>& b) {
      const ImuSample s = ros1::decode_imu(b.data(), b.size());
      check_order(*file_, topics_.imu, !samples.empty(), samples.empty() ? 0 : samples.back().t, s.t);
      samples.push_back(s);
    });
    if (samples.empty()) throw InputError(file_->name_of(topics_.imu), "no messages (expected sensor_msgs/Imu)");
    return samples;
  }

  Trajectory groundtruth(bool normalized = true) const override {
    check_type(*file_, topics_.pose, ros1::kPoseStamped);
    Trajectory poses;
    for_each_message(*file_, topics_.pose, [&](const rosbag::MessageInstance&, const std::vector<std::uint8_t>& b) {
      StampedPose pose = ros1::decode_pose_stamped(b.data(), b.size());
      check_order(*file_, topics_.pose, !poses.empty(), poses.empty() ? 0 : poses.back().t, pose.t);
      // As read_tum does for groundtruth.txt: a unit quaternion within 1e-2, then normalized.
      const double norm = pose.q.norm();
      if (std::abs(norm - 1.0) > 1e-2) {
        throw InputError(file_->name_of(topics_.pose), "a pose at " + format_seconds(pose.t) +
                                                           " s whose orientation is not a unit quaternion (norm " +
                                                           std::to_string(norm) + ")");
      }
      if (normalized) pose.q.normalize();
      poses.push_back(pose);
    });
    return poses;
  }

  std::vector<ImageEntry> images() const override {
    check_type(*file_, topics_.image, ros1::kImage);
    std::vector<ImageEntry> images;
    ros::Time last_record;
    std::size_t same_time = 0;  // images before this one recorded at the same time
    for_each_message(*file_, topics_.image, [&](const rosbag::MessageInstance& m, const std::vector<std::uint8_t>& b) {
      ImageEntry image;
      image.t = ros1::decode_header_stamp(b.data(), b.size());
      check_order(*file_, topics_.image, !images.empty(), images.empty() ? 0 : images.back().t, image.t);
      image.path = file_->name_of(topics_.image) + "@" + format_seconds(image.t);
      // The message is found again by its record time (an index lookup) and its position among
      // the messages of that time.
      const ros::Time record = m.getTime();
      same_time = !images.empty() && record == last_record ? same_time + 1 : 0;
      last_record = record;
      std::shared_ptr<BagFile> file = file_;
      const std::string topic = topics_.image;
      image.load = [file, topic, record, same_time](cv::Mat& gray) {
        std::lock_guard<std::mutex> lock(file->mutex);
        guarded(*file, topic, [&] {
          rosbag::View view(file->bag, rosbag::TopicQuery(topic), record, record);
          std::size_t k = 0;
          std::vector<std::uint8_t> bytes;
          for (const rosbag::MessageInstance& msg : view) {
            if (k++ != same_time) continue;
            message_bytes(msg, bytes);
            ros1::decode_image_gray(bytes.data(), bytes.size(), gray);
            break;
          }
          return 0;
        });
      };
      images.push_back(std::move(image));
    });
    return images;
  }

  PinholeRadtan calib(int width, int height) const override {
    check_type(*file_, topics_.camera_info, ros1::kCameraInfo);
    std::optional<PinholeRadtan> camera;
    for_each_message(*file_, topics_.camera_info, [&](const rosbag::MessageInstance&, const std::vector<std::uint8_t>& b) {
      if (!camera) camera = ros1::decode_camera_info(b.data(), b.size());
    });
    if (!camera) throw InputError(file_->name_of(topics_.camera_info), "no messages (expected sensor_msgs/CameraInfo)");
    if ((camera->width != 0 || camera->height != 0) && (camera->width != width || camera->height != height)) {
      throw InputError(file_->name_of(topics_.camera_info),
                       "a camera of " + std::to_string(camera->width) + "x" + std::to_string(camera->height) +
                           ", expected the sensor's " + std::to_string(width) + "x" + std::to_string(height) +
                           " (the sequence's sensor in sequences.yaml, or --width/--height)");
    }
    camera->width = width;
    camera->height = height;
    return *camera;
  }

 private:
  bool has(const std::string& topic) const { return file_->topics.count(topic) != 0; }
  std::shared_ptr<BagFile> file_;
  BagTopics topics_;
};

// The storage library reports some damage only as a log line and carries on without the data (an
// index entry it cannot use: "This message will not be loaded"). While a bag is opened its error
// lines are collected instead of printed, and any of them fails the read.
class CollectErrors : public console_bridge::OutputHandler {
 public:
  CollectErrors() : previous_(console_bridge::getOutputHandler()) { console_bridge::useOutputHandler(this); }
  ~CollectErrors() override { console_bridge::useOutputHandler(previous_); }
  void log(const std::string& text, console_bridge::LogLevel level, const char* filename, int line) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      if (first_.empty()) first_ = text;
    } else if (previous_ != nullptr) {
      previous_->log(text, level, filename, line);
    }
  }
  const std::string& first() const { return first_; }

 private:
  console_bridge::OutputHandler* previous_;
  std::string first_;
};

}  // namespace

std::unique_ptr<Dataset> open_bag_dataset(const std::filesystem::path& path, const BagTopics& topics) {
  auto file = std::make_shared<BagFile>();
  file->path = path;
  check_bag_records(path);
  try {
    CollectErrors errors;
    file->bag.open(path.string(), rosbag::bagmode::Read);
    rosbag::View all(file->bag);
    for (const rosbag::ConnectionInfo* c : all.getConnections()) file->topics[c->topic] = {c->datatype, c->md5sum};
    if (!errors.first().empty()) {
      throw InputError(path.string(), "the ROS bag library drops data: " + errors.first() +
                                          " (expected every message with a record time after 0)");
    }
  } catch (const rosbag::BagException& e) {
    throw InputError(path.string(), std::string("not a readable ROS bag: ") + e.what() +
                                        " (expected a complete, indexed ROS 1 bag, v2.0; a bag cut short needs 'rosbag reindex')");
  }
  return std::make_unique<BagDataset>(path, std::move(file), topics);
}

}  // namespace es::io::detail
