#include "ros_messages.hpp"

#include <cstring>
#include <opencv2/imgproc.hpp>

namespace es::io::ros1 {

namespace {

constexpr const char* kHeaderText =
    "================================================================================\n"
    "MSG: std_msgs/Header\nuint32 seq\ntime stamp\nstring frame_id\n";
constexpr const char* kRule = "================================================================================\n";

std::string with_header(const std::string& body, const std::string& extra = "") {
  return body + kHeaderText + extra;
}

const std::string& event_array_text() {
  static const std::string text =
      with_header("std_msgs/Header header\nuint32 height\nuint32 width\ndvs_msgs/Event[] events\n",
                  std::string(kRule) + "MSG: dvs_msgs/Event\nuint16 x\nuint16 y\ntime ts\nbool polarity\n");
  return text;
}
const std::string& imu_text() {
  static const std::string text = with_header(
      "Header header\ngeometry_msgs/Quaternion orientation\nfloat64[9] orientation_covariance\n"
      "geometry_msgs/Vector3 angular_velocity\nfloat64[9] angular_velocity_covariance\n"
      "geometry_msgs/Vector3 linear_acceleration\nfloat64[9] linear_acceleration_covariance\n",
      std::string(kRule) + "MSG: geometry_msgs/Quaternion\nfloat64 x\nfloat64 y\nfloat64 z\nfloat64 w\n" + kRule +
          "MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n");
  return text;
}
const std::string& image_text() {
  static const std::string text = with_header(
      "Header header\nuint32 height\nuint32 width\nstring encoding\nuint8 is_bigendian\nuint32 step\nuint8[] data\n");
  return text;
}
const std::string& camera_info_text() {
  static const std::string text = with_header(
      "Header header\nuint32 height\nuint32 width\nstring distortion_model\nfloat64[] D\nfloat64[9]  K\n"
      "float64[9]  R\nfloat64[12] P\nuint32 binning_x\nuint32 binning_y\nRegionOfInterest roi\n",
      std::string(kRule) +
          "MSG: sensor_msgs/RegionOfInterest\nuint32 x_offset\nuint32 y_offset\nuint32 height\nuint32 width\nbool do_rectify\n");
  return text;
}
const std::string& pose_stamped_text() {
  static const std::string text = with_header(
      "Header header\nPose pose\n",
      std::string(kRule) + "MSG: geometry_msgs/Pose\nPoint position\nQuaternion orientation\n" + kRule +
          "MSG: geometry_msgs/Point\nfloat64 x\nfloat64 y\nfloat64 z\n" + kRule +
          "MSG: geometry_msgs/Quaternion\nfloat64 x\nfloat64 y\nfloat64 z\nfloat64 w\n");
  return text;
}

// Bounds-checked little-endian reads (x86 and every ROS target are little-endian).
class Reader {
 public:
  Reader(const std::uint8_t* data, std::size_t size, const char* type) : p_(data), end_(data + size), type_(type) {}
  template <typename T>
  T get() {
    need(sizeof(T));
    T value;
    std::memcpy(&value, p_, sizeof(T));
    p_ += sizeof(T);
    return value;
  }
  Nanoseconds time() {
    const auto sec = get<std::uint32_t>();
    const auto nsec = get<std::uint32_t>();
    return static_cast<Nanoseconds>(sec) * kNanosecondsPerSecond + static_cast<Nanoseconds>(nsec);
  }
  std::string string() {
    const auto n = get<std::uint32_t>();
    need(n);
    std::string s(reinterpret_cast<const char*>(p_), n);
    p_ += n;
    return s;
  }
  void skip(std::size_t n) {
    need(n);
    p_ += n;
  }
  /// seq, stamp, frame_id; returns the stamp.
  Nanoseconds header() {
    get<std::uint32_t>();
    const Nanoseconds stamp = time();
    const auto n = get<std::uint32_t>();
    skip(n);
    return stamp;
  }
  const std::uint8_t* here() const { return p_; }
  std::size_t left() const { return static_cast<std::size_t>(end_ - p_); }
  void need(std::size_t n) const {
    if (left() < n) throw DecodeError(std::string("a ") + type_ + " message cut short (" + std::to_string(left()) + " bytes left, " + std::to_string(n) + " needed)");
  }

 private:
  const std::uint8_t* p_;
  const std::uint8_t* end_;
  const char* type_;
};

class Writer {
 public:
  template <typename T>
  void put(T value) {
    const auto* b = reinterpret_cast<const std::uint8_t*>(&value);
    bytes.insert(bytes.end(), b, b + sizeof(T));
  }
  void time(Nanoseconds t) {
    std::uint32_t sec, nsec;
    split_stamp(t, sec, nsec);
    put(sec);
    put(nsec);
  }
  void string(const std::string& s) {
    put(static_cast<std::uint32_t>(s.size()));
    bytes.insert(bytes.end(), s.begin(), s.end());
  }
  void header(std::uint32_t seq, Nanoseconds stamp, const std::string& frame_id) {
    put(seq);
    time(stamp);
    string(frame_id);
  }
  void zeros(int doubles) {
    for (int i = 0; i < doubles; ++i) put(0.0);
  }
  std::vector<std::uint8_t> bytes;
};

}  // namespace

const MessageType kEventArray{"dvs_msgs/EventArray", "5e8beee5a6c107e504c2e78903c224b8", event_array_text().c_str()};
const MessageType kImu{"sensor_msgs/Imu", "6a62c6daae103f4ff57a132d6f95cec2", imu_text().c_str()};
const MessageType kImage{"sensor_msgs/Image", "060021388200f6f0f447d0fcd9c64743", image_text().c_str()};
const MessageType kCameraInfo{"sensor_msgs/CameraInfo", "c9a58c1b0b154e0e6da7578cb991d214", camera_info_text().c_str()};
const MessageType kPoseStamped{"geometry_msgs/PoseStamped", "d3812c3cbc69362b77dc0b19b345f8f5",
                               pose_stamped_text().c_str()};

void split_stamp(Nanoseconds t, std::uint32_t& sec, std::uint32_t& nsec) {
  if (t < 0 || t / kNanosecondsPerSecond > 0xFFFFFFFFll) {
    throw DecodeError("a stamp of " + format_seconds(t) + " s, outside ROS 1 time (0 .. 2^32 s)");
  }
  sec = static_cast<std::uint32_t>(t / kNanosecondsPerSecond);
  nsec = static_cast<std::uint32_t>(t % kNanosecondsPerSecond);
}

void decode_event_array(const std::uint8_t* data, std::size_t size, Events& out, std::uint32_t& width,
                        std::uint32_t& height) {
  Reader r(data, size, kEventArray.name);
  r.header();
  height = r.get<std::uint32_t>();
  width = r.get<std::uint32_t>();
  const auto n = r.get<std::uint32_t>();
  // Each event is x, y (uint16), ts (uint32 sec, uint32 nsec), polarity (uint8): 13 bytes, packed.
  constexpr std::size_t kEventBytes = 13;
  r.need(static_cast<std::size_t>(n) * kEventBytes);
  const std::uint8_t* p = r.here();
  const std::size_t begin = out.size();
  out.resize(begin + n);
  Event* e = out.data() + begin;
  for (std::uint32_t i = 0; i < n; ++i, p += kEventBytes, ++e) {
    std::uint16_t x, y;
    std::uint32_t sec, nsec;
    std::memcpy(&x, p, 2);
    std::memcpy(&y, p + 2, 2);
    std::memcpy(&sec, p + 4, 4);
    std::memcpy(&nsec, p + 8, 4);
    e->t = static_cast<Nanoseconds>(sec) * kNanosecondsPerSecond + static_cast<Nanoseconds>(nsec);
    e->x = x;
    e->y = y;
    e->polarity = p[12] != 0 ? 1 : 0;
  }
}

Nanoseconds decode_header_stamp(const std::uint8_t* data, std::size_t size) {
  Reader r(data, size, "std_msgs/Header");
  return r.header();
}

ImuSample decode_imu(const std::uint8_t* data, std::size_t size) {
  Reader r(data, size, kImu.name);
  ImuSample s;
  s.t = r.header();
  r.skip(4 * 8 + 9 * 8);  // orientation, its covariance
  for (int i = 0; i < 3; ++i) s.gyr[i] = r.get<double>();
  r.skip(9 * 8);
  for (int i = 0; i < 3; ++i) s.acc[i] = r.get<double>();
  r.skip(9 * 8);
  return s;
}

StampedPose decode_pose_stamped(const std::uint8_t* data, std::size_t size) {
  Reader r(data, size, kPoseStamped.name);
  StampedPose pose;
  pose.t = r.header();
  double v[7];
  for (double& x : v) x = r.get<double>();
  pose.p = Eigen::Vector3d(v[0], v[1], v[2]);
  pose.q = Eigen::Quaterniond(v[6], v[3], v[4], v[5]);
  return pose;
}

void decode_image_gray(const std::uint8_t* data, std::size_t size, cv::Mat& gray) {
  Reader r(data, size, kImage.name);
  r.header();
  const auto height = r.get<std::uint32_t>();
  const auto width = r.get<std::uint32_t>();
  const std::string encoding = r.string();
  const auto big_endian = r.get<std::uint8_t>();
  const auto step = r.get<std::uint32_t>();
  const auto n = r.get<std::uint32_t>();
  r.need(n);
  if (width == 0 || height == 0 || width > 65535 || height > 65535 || static_cast<std::uint64_t>(step) * height > n) {
    throw DecodeError("an image of " + std::to_string(width) + "x" + std::to_string(height) + " with step " +
                      std::to_string(step) + " and " + std::to_string(n) + " data bytes (expected step * height bytes)");
  }
  const int w = static_cast<int>(width), h = static_cast<int>(height);
  auto* pixels = const_cast<std::uint8_t*>(r.here());
  if (encoding == "mono8" || encoding == "8UC1") {
    cv::Mat(h, w, CV_8UC1, pixels, step).copyTo(gray);
  } else if (encoding == "rgb8" || encoding == "bgr8") {
    cv::cvtColor(cv::Mat(h, w, CV_8UC3, pixels, step), gray, encoding == "rgb8" ? cv::COLOR_RGB2GRAY : cv::COLOR_BGR2GRAY);
  } else if (encoding == "rgba8" || encoding == "bgra8") {
    cv::cvtColor(cv::Mat(h, w, CV_8UC4, pixels, step), gray, encoding == "rgba8" ? cv::COLOR_RGBA2GRAY : cv::COLOR_BGRA2GRAY);
  } else if ((encoding == "mono16" || encoding == "16UC1") && big_endian == 0) {
    cv::Mat(h, w, CV_16UC1, pixels, step).convertTo(gray, CV_8UC1, 1.0 / 256.0);
  } else {
    throw DecodeError("an image encoded as '" + encoding + "'" + (big_endian ? " (big-endian)" : "") +
                      " (expected mono8, rgb8, bgr8, rgba8, bgra8 or little-endian mono16)");
  }
}

PinholeRadtan decode_camera_info(const std::uint8_t* data, std::size_t size) {
  Reader r(data, size, kCameraInfo.name);
  r.header();
  PinholeRadtan c;
  c.height = static_cast<int>(r.get<std::uint32_t>());
  c.width = static_cast<int>(r.get<std::uint32_t>());
  const std::string model = r.string();
  const auto nd = r.get<std::uint32_t>();
  r.need(static_cast<std::size_t>(nd) * 8);
  std::vector<double> d(nd);
  for (double& x : d) x = r.get<double>();
  double k[9];
  for (double& x : k) x = r.get<double>();
  if (model != "plumb_bob" && model != "radtan" && !(model.empty() && nd == 0)) {
    throw DecodeError("distortion model '" + model + "' (expected plumb_bob: k1 k2 p1 p2 [k3])");
  }
  if (nd != 0 && nd != 4 && nd != 5) {
    throw DecodeError(std::to_string(nd) + " distortion coefficients (expected 4 or 5: k1 k2 p1 p2 [k3])");
  }
  if (!(k[0] > 0) || !(k[4] > 0)) throw DecodeError("a camera matrix K without positive focal lengths");
  c.fx = k[0], c.cx = k[2], c.fy = k[4], c.cy = k[5];
  if (nd >= 4) c.k1 = d[0], c.k2 = d[1], c.p1 = d[2], c.p2 = d[3];
  if (nd == 5) c.k3 = d[4];
  return c;
}

std::vector<std::uint8_t> encode_event_array(std::uint32_t seq, Nanoseconds stamp, int width, int height,
                                             const Event* events, std::size_t count) {
  Writer w;
  w.bytes.reserve(40 + count * 13);
  w.header(seq, stamp, "");
  w.put(static_cast<std::uint32_t>(height));
  w.put(static_cast<std::uint32_t>(width));
  w.put(static_cast<std::uint32_t>(count));
  for (std::size_t i = 0; i < count; ++i) {
    w.put(events[i].x);
    w.put(events[i].y);
    w.time(events[i].t);
    w.put(static_cast<std::uint8_t>(events[i].polarity));
  }
  return std::move(w.bytes);
}

std::vector<std::uint8_t> encode_imu(std::uint32_t seq, const ImuSample& s) {
  Writer w;
  w.header(seq, s.t, "");
  w.zeros(4);  // orientation unknown: covariance[0] = -1 says so
  w.put(-1.0);
  w.zeros(8);
  for (int i = 0; i < 3; ++i) w.put(s.gyr[i]);
  w.zeros(9);
  for (int i = 0; i < 3; ++i) w.put(s.acc[i]);
  w.zeros(9);
  return std::move(w.bytes);
}

std::vector<std::uint8_t> encode_pose_stamped(std::uint32_t seq, const StampedPose& pose) {
  Writer w;
  w.header(seq, pose.t, "");
  for (int i = 0; i < 3; ++i) w.put(pose.p[i]);
  w.put(pose.q.x());
  w.put(pose.q.y());
  w.put(pose.q.z());
  w.put(pose.q.w());
  return std::move(w.bytes);
}

std::vector<std::uint8_t> encode_image_mono8(std::uint32_t seq, Nanoseconds stamp, const cv::Mat& gray) {
  Writer w;
  w.header(seq, stamp, "");
  w.put(static_cast<std::uint32_t>(gray.rows));
  w.put(static_cast<std::uint32_t>(gray.cols));
  w.string("mono8");
  w.put(static_cast<std::uint8_t>(0));
  w.put(static_cast<std::uint32_t>(gray.cols));
  w.put(static_cast<std::uint32_t>(gray.rows * gray.cols));
  for (int r = 0; r < gray.rows; ++r) w.bytes.insert(w.bytes.end(), gray.ptr<std::uint8_t>(r), gray.ptr<std::uint8_t>(r) + gray.cols);
  return std::move(w.bytes);
}

std::vector<std::uint8_t> encode_camera_info(std::uint32_t seq, Nanoseconds stamp, const PinholeRadtan& c) {
  Writer w;
  w.header(seq, stamp, "");
  w.put(static_cast<std::uint32_t>(c.height));
  w.put(static_cast<std::uint32_t>(c.width));
  w.string("plumb_bob");
  w.put(std::uint32_t{5});
  for (double d : {c.k1, c.k2, c.p1, c.p2, c.k3}) w.put(d);
  for (double k : {c.fx, 0.0, c.cx, 0.0, c.fy, c.cy, 0.0, 0.0, 1.0}) w.put(k);
  for (double r : {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0}) w.put(r);
  for (double p : {c.fx, 0.0, c.cx, 0.0, 0.0, c.fy, c.cy, 0.0, 0.0, 0.0, 1.0, 0.0}) w.put(p);
  w.put(std::uint32_t{0});
  w.put(std::uint32_t{0});
  for (int i = 0; i < 4; ++i) w.put(std::uint32_t{0});
  w.put(static_cast<std::uint8_t>(0));
  return std::move(w.bytes);
}

}  // namespace es::io::ros1
