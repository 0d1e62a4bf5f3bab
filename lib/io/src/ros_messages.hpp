#pragma once
// The ROS 1 messages a DAVIS recording carries, encoded and decoded by their published definitions
// (ROS serialization: little-endian, uint32 lengths before strings and variable arrays, time as
// uint32 sec + uint32 nsec). ROS itself is not needed.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "es/core/camera.hpp"
#include "es/core/types.hpp"

namespace cv {
class Mat;
}

namespace es::io::ros1 {

struct MessageType {
  const char* name;        ///< "dvs_msgs/EventArray"
  const char* md5;         ///< of the definition, as ROS computes it
  const char* definition;  ///< the full text (with its dependencies), as a bag stores it
};

extern const MessageType kEventArray;
extern const MessageType kImu;
extern const MessageType kImage;
extern const MessageType kCameraInfo;
extern const MessageType kPoseStamped;

/// Thrown by the decoders for bytes that do not hold the message: the caller adds file and topic.
struct DecodeError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Appends a dvs_msgs/EventArray's events to `out`. Sets width and height to the message's.
void decode_event_array(const std::uint8_t* data, std::size_t size, Events& out, std::uint32_t& width,
                        std::uint32_t& height);
ImuSample decode_imu(const std::uint8_t* data, std::size_t size);
StampedPose decode_pose_stamped(const std::uint8_t* data, std::size_t size);
/// The header stamp of any message that starts with a std_msgs/Header.
Nanoseconds decode_header_stamp(const std::uint8_t* data, std::size_t size);
/// A sensor_msgs/Image as 8-bit gray (mono8 as is; rgb8, bgr8, rgba8, bgra8, mono16 converted).
void decode_image_gray(const std::uint8_t* data, std::size_t size, cv::Mat& gray);
/// A sensor_msgs/CameraInfo with a plumb_bob (radial-tangential) model, and its image size.
PinholeRadtan decode_camera_info(const std::uint8_t* data, std::size_t size);

/// ROS time of a stamp; throws DecodeError for a negative one (ROS 1 time is unsigned).
void split_stamp(Nanoseconds t, std::uint32_t& sec, std::uint32_t& nsec);

std::vector<std::uint8_t> encode_event_array(std::uint32_t seq, Nanoseconds stamp, int width, int height,
                                             const Event* events, std::size_t count);
std::vector<std::uint8_t> encode_imu(std::uint32_t seq, const ImuSample& sample);
std::vector<std::uint8_t> encode_pose_stamped(std::uint32_t seq, const StampedPose& pose);
std::vector<std::uint8_t> encode_image_mono8(std::uint32_t seq, Nanoseconds stamp, const cv::Mat& gray);
std::vector<std::uint8_t> encode_camera_info(std::uint32_t seq, Nanoseconds stamp, const PinholeRadtan& camera);

}  // namespace es::io::ros1
