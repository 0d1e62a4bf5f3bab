// Any form of a sequence to a ROS 1 bag, written with the ROS bag storage library: messages are
// serialized by ros_messages.cpp and handed to rosbag::Bag as raw bytes with their type's name,
// md5 and definition (what topic_tools' ShapeShifter does), so no ROS message classes are needed.
#include <rosbag/bag.h>

#include <opencv2/core.hpp>

#include "es/core/error.hpp"
#include "es/io/convert.hpp"
#include "ros_messages.hpp"

namespace es::io::detail {

struct RawMessage {
  const ros1::MessageType* type;
  std::vector<std::uint8_t> bytes;
};

}  // namespace es::io::detail

namespace ros {
namespace message_traits {
template <>
struct MD5Sum<es::io::detail::RawMessage> {
  static const char* value(const es::io::detail::RawMessage& m) { return m.type->md5; }
  static const char* value() { return "*"; }
};
template <>
struct DataType<es::io::detail::RawMessage> {
  static const char* value(const es::io::detail::RawMessage& m) { return m.type->name; }
  static const char* value() { return "*"; }
};
template <>
struct Definition<es::io::detail::RawMessage> {
  static const char* value(const es::io::detail::RawMessage& m) { return m.type->definition; }
  static const char* value() { return ""; }
};
}  // namespace message_traits
namespace serialization {
template <>
struct Serializer<es::io::detail::RawMessage> {
  template <typename Stream>
  static void write(Stream& stream, const es::io::detail::RawMessage& m) {
    std::memcpy(stream.advance(static_cast<std::uint32_t>(m.bytes.size())), m.bytes.data(), m.bytes.size());
  }
  static std::uint32_t serializedLength(const es::io::detail::RawMessage& m) {
    return static_cast<std::uint32_t>(m.bytes.size());
  }
};
}  // namespace serialization
}  // namespace ros

namespace es::io {
namespace {

// A bag cannot index a message recorded at time 0: such records get 1 ns (the stamps stay exact).
ros::Time record_time(Nanoseconds t) {
  std::uint32_t sec, nsec;
  ros1::split_stamp(t, sec, nsec);
  const ros::Time time(sec, nsec);
  return time < ros::TIME_MIN ? ros::TIME_MIN : time;
}

rosbag::CompressionType compression_of(const std::string& name) {
  if (name == "none") return rosbag::compression::Uncompressed;
  if (name == "bz2") return rosbag::compression::BZ2;
  if (name == "lz4") return rosbag::compression::LZ4;
  throw InputError("--compression", "expected none, bz2 or lz4, got '" + name + "'");
}

}  // namespace

void write_bag(const Dataset& in, int width, int height, const std::filesystem::path& bag_path,
               const BagWriteOptions& options) {
  const rosbag::CompressionType compression = compression_of(options.compression);
  const std::filesystem::path tmp = bag_path.string() + ".tmp";
  try {
    rosbag::Bag bag;
    bag.open(tmp.string(), rosbag::bagmode::Write);
    bag.setCompression(compression);
    detail::RawMessage message{nullptr, {}};
    auto put = [&](const std::string& topic, const ros1::MessageType& type, Nanoseconds t, std::vector<std::uint8_t> bytes) {
      message.type = &type;
      message.bytes = std::move(bytes);
      bag.write(topic, record_time(t), message);
    };
    const BagTopics& topics = options.topics;
    std::uint32_t seq = 0;
    if (in.has_calib()) {
      const PinholeRadtan camera = in.calib(width, height);
      const Nanoseconds t = in.has_imu() ? in.imu().front().t : 0;
      put(topics.camera_info, ros1::kCameraInfo, t, ros1::encode_camera_info(0, t, camera));
    }
    if (in.has_imu()) {
      seq = 0;
      for (const ImuSample& s : in.imu()) put(topics.imu, ros1::kImu, s.t, ros1::encode_imu(seq++, s));
    }
    if (in.has_groundtruth()) {
      seq = 0;
      for (const StampedPose& p : in.groundtruth(false)) put(topics.pose, ros1::kPoseStamped, p.t, ros1::encode_pose_stamped(seq++, p));
    }
    if (in.has_images()) {
      seq = 0;
      cv::Mat gray;
      for (const ImageEntry& image : in.images()) {
        load_image_gray(image, gray);
        put(topics.image, ros1::kImage, image.t, ros1::encode_image_mono8(seq++, image.t, gray));
      }
    }
    if (in.has_events()) {
      // One EventArray per span of time (or count), stamped with its last event as rpg_dvs_ros does.
      const std::unique_ptr<EventStream> events = in.events(width, height, {});
      Events batch, pending;
      seq = 0;
      auto flush = [&] {
        if (pending.empty()) return;
        const Nanoseconds stamp = pending.back().t;
        put(topics.events, ros1::kEventArray, stamp,
            ros1::encode_event_array(seq++, stamp, width, height, pending.data(), pending.size()));
        pending.clear();
      };
      while (events->next(batch)) {
        for (const Event& e : batch) {
          if (!pending.empty() && (e.t - pending.front().t >= options.event_message_span ||
                                   pending.size() >= options.max_events_per_message)) {
            flush();
          }
          pending.push_back(e);
        }
      }
      flush();
    }
    bag.close();
  } catch (const ros1::DecodeError& e) {
    std::filesystem::remove(tmp);
    throw InputError(in.path().string(), std::string("cannot be written as a ROS bag: ") + e.what());
  } catch (const rosbag::BagException& e) {
    std::filesystem::remove(tmp);
    throw std::runtime_error("cannot write " + bag_path.string() + ": " + e.what());
  } catch (...) {
    std::filesystem::remove(tmp);
    throw;
  }
  std::filesystem::rename(tmp, bag_path);
}

}  // namespace es::io
