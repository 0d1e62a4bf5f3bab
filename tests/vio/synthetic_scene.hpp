#pragma once
// A synthetic visual-inertial scene for the estimator's tests: an analytic (C-infinity, hence C2)
// trajectory, exact 1 kHz IMU readings with optional seeded noise and biases, seeded landmarks on
// a slab of space ahead of the camera, and per 30 Hz frame the FeatureFrame a perfect front end
// would produce. Every true state is exposed so tests can assert against it.
//
// Frames (world z up, gravity (0, 0, -g)):
//   - The body (IMU) pose is the analytic one: position = p0 + v*t + sums of sinusoids, orientation
//     R_world_body = R_base * Rz(yaw) Ry(pitch) Rx(roll) with sinusoidal ZYX angles. Its angular
//     rate is computed from R and the analytic dR/dt as vee(R^T dR/dt), never from angle rates.
//   - The camera is attached through body_T_cam (sequences.yaml): world_T_cam = world_T_body *
//     body_T_cam, i.e. world_T_body = world_T_cam * inverse(body_T_cam).
//   - R_base makes the camera look along world +x with image x to world -y and image y down, so
//     the landmarks (x in [depth_min, depth_max]) are in front of it.
//
// Time offset: with td_s != 0 a frame stamped t shows the scene at t + td_s (t_imu = t_cam + td).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "es/core/camera.hpp"
#include "es/core/time.hpp"
#include "es/core/types.hpp"
#include "es/io/catalog.hpp"
#include "es/vio/feature_frame.hpp"
#include "es/vio/imu_preintegration.hpp"
#include "es/vio/vio_config.hpp"

namespace es::vio::testing {

/// The DAVIS240C facts of sequences.yaml, read once through the catalog so tests and tools agree.
inline const io::SensorInfo& davis240c() {
  static const io::SensorInfo sensor = io::Catalog::load_default().sensor("DAVIS240C");
  return sensor;
}

inline PinholeRadtan davis240c_camera() { return *davis240c().camera; }

/// The DAVIS240C body_T_cam (p_body = body_T_cam * p_cam), its rotation made exactly orthonormal
/// (the catalog has 8 digits) so the exact IMU and the exact camera poses agree to rounding.
inline Eigen::Matrix4d davis240c_body_T_cam() {
  Eigen::Matrix4d T = davis240c().body_T_cam;
  const Eigen::Quaterniond q(Eigen::Matrix3d(T.topLeftCorner<3, 3>()));
  T.topLeftCorner<3, 3>() = q.normalized().toRotationMatrix();
  return T;
}

/// The IMU noise the estimator assumes for the DAVIS240C (VINS-Mono continuous-time densities).
inline ImuNoiseParams davis240c_imu_noise() {
  const io::ImuNoise& imu = davis240c().imu;
  ImuNoiseParams n;
  n.acc_n = imu.acc_n;
  n.gyr_n = imu.gyr_n;
  n.acc_w = imu.acc_w;
  n.gyr_w = imu.gyr_w;
  return n;
}

struct SceneOptions {
  double duration_s = 4.0;
  double frame_rate_hz = 30;
  double imu_rate_hz = 1000;
  Nanoseconds start_ns = 1'000'000'000;  ///< stamp of the first IMU sample and frame
  double g_norm = davis240c().imu.g_norm;

  // Excitation. The harmonics' shapes are fixed; these scale them.
  double position_amplitude_m = 0.3;    ///< 0: no oscillating translation
  double rotation_amplitude_rad = 0.25;  ///< 0: constant orientation (R_base)
  double frequency_scale = 1.0;          ///< multiplies every harmonic's frequency
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();  ///< m/s, added drift of the body
  Eigen::Vector3d start_position = Eigen::Vector3d::Zero();

  // Camera.
  Eigen::Matrix4d body_T_cam = davis240c_body_T_cam();
  PinholeRadtan camera = davis240c_camera();
  bool distortion = true;     ///< false: the same pinhole without distortion
  double td_s = 0.0;          ///< frames stamped t show the scene at t + td_s
  double pixel_noise_px = 0;  ///< std of Gaussian noise on the raw pixels
  double image_border_px = 1.0;

  // Landmarks: uniform in a slab ahead (world x in [depth_min_m, depth_max_m] from the start),
  // laterally covering the whole path plus a margin so the view never runs empty.
  int num_landmarks = 1000;
  double depth_min_m = 1.5;
  double depth_max_m = 3.5;
  double lateral_margin_m = 3.0;

  // IMU errors, VINS-Mono densities (discrete std = density * sqrt(rate) for white noise,
  // density * sqrt(dt) per step for the random walks). All zero: exact readings.
  double acc_n = 0, gyr_n = 0, acc_w = 0, gyr_w = 0;
  Eigen::Vector3d acc_bias = Eigen::Vector3d::Zero();  ///< initial accelerometer bias
  Eigen::Vector3d gyr_bias = Eigen::Vector3d::Zero();  ///< initial gyroscope bias

  std::uint64_t seed = 42;

  /// The noise the DAVIS240C's IMU really has (sequences.yaml imu_sensor, what es-sim draws).
  SceneOptions& with_davis_imu_noise() {
    const io::ImuNoise& device = davis240c().imu_sensor;
    acc_n = device.acc_n;
    gyr_n = device.gyr_n;
    acc_w = device.acc_w;
    gyr_w = device.gyr_w;
    return *this;
  }
};

/// The true kinematic state of the body at one instant (world frame unless said otherwise).
struct BodyState {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  ///< R_world_body
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  Eigen::Vector3d a = Eigen::Vector3d::Zero();          ///< acceleration
  Eigen::Vector3d omega_body = Eigen::Vector3d::Zero();  ///< angular rate in the body frame
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d R_dot = Eigen::Matrix3d::Zero();  ///< analytic dR/dt
};

/// Camera pose and velocity (world frame).
struct CameraState {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  ///< R_world_cam
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_cam = Eigen::Vector3d::Zero();  ///< angular rate in the camera frame
};

namespace detail {

struct Harmonic {
  double amplitude;  ///< relative, multiplied by the option's amplitude
  double hz;         ///< multiplied by frequency_scale
  double phase;
};

// Several incommensurate harmonics per axis: all six degrees of freedom accelerate in every
// window of a second, so scale, gravity and biases are observable.
inline const std::array<std::array<Harmonic, 3>, 3>& position_harmonics() {
  static const std::array<std::array<Harmonic, 3>, 3> h = {{
      {{{0.6, 0.50, 0.3}, {0.30, 1.10, 1.7}, {0.15, 1.90, 4.1}}},  // x (towards the landmarks)
      {{{1.0, 0.35, 1.1}, {0.30, 0.90, 2.9}, {0.10, 2.30, 0.6}}},  // y
      {{{0.6, 0.45, 2.2}, {0.25, 1.30, 0.2}, {0.10, 2.10, 5.3}}},  // z
  }};
  return h;
}

inline const std::array<std::array<Harmonic, 3>, 3>& angle_harmonics() {
  static const std::array<std::array<Harmonic, 3>, 3> h = {{
      {{{1.0, 0.30, 0.4}, {0.30, 1.20, 2.0}, {0.10, 1.90, 3.3}}},  // yaw
      {{{0.7, 0.40, 1.5}, {0.30, 1.50, 0.9}, {0.10, 2.20, 4.4}}},  // pitch
      {{{0.5, 0.25, 2.6}, {0.30, 1.70, 5.0}, {0.10, 2.60, 1.2}}},  // roll
  }};
  return h;
}

/// Value, first and second derivative of sum_k s * a_k sin(2 pi f f_k t + phi_k).
inline Eigen::Vector3d harmonic_sum(const std::array<Harmonic, 3>& hs, double scale, double freq_scale, double t) {
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  for (const Harmonic& h : hs) {
    const double w = 2 * M_PI * h.hz * freq_scale;
    const double a = scale * h.amplitude;
    out[0] += a * std::sin(w * t + h.phase);
    out[1] += a * w * std::cos(w * t + h.phase);
    out[2] += -a * w * w * std::sin(w * t + h.phase);
  }
  return out;
}

inline Eigen::Matrix3d rot_x(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix(); }
inline Eigen::Matrix3d rot_y(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix(); }
inline Eigen::Matrix3d rot_z(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

/// d/da of the elementary rotations: R'(a) = R(a) [e]x.
inline Eigen::Matrix3d hat(const Eigen::Vector3d& w) {
  Eigen::Matrix3d m;
  m << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return m;
}

inline Eigen::Vector3d vee(const Eigen::Matrix3d& m) {
  // The average of the two copies of each entry: exact for a skew matrix, robust to rounding.
  return Eigen::Vector3d(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1)) * 0.5;
}

/// Camera z to world +x, camera x to world -y, camera y to world -z.
inline Eigen::Matrix3d camera_looks_along_x() {
  Eigen::Matrix3d R;
  R.col(0) = -Eigen::Vector3d::UnitY();
  R.col(1) = -Eigen::Vector3d::UnitZ();
  R.col(2) = Eigen::Vector3d::UnitX();
  return R;
}

}  // namespace detail

class SyntheticScene {
 public:
  explicit SyntheticScene(const SceneOptions& options = SceneOptions()) : options_(options) {
    camera_ = options_.camera;
    if (!options_.distortion) camera_.k1 = camera_.k2 = camera_.p1 = camera_.p2 = camera_.k3 = 0;
    R_body_cam_ = options_.body_T_cam.topLeftCorner<3, 3>();
    p_body_cam_ = options_.body_T_cam.topRightCorner<3, 1>();
    // The base orientation is that of the body whose camera looks along +x.
    R_base_ = detail::camera_looks_along_x() * R_body_cam_.transpose();
    make_landmarks();
    make_imu();
    make_frames();
  }

  const SceneOptions& options() const { return options_; }
  const PinholeRadtan& camera() const { return camera_; }
  const Eigen::Matrix4d& body_T_cam() const { return options_.body_T_cam; }
  Eigen::Matrix3d R_body_cam() const { return R_body_cam_; }
  Eigen::Vector3d p_body_cam() const { return p_body_cam_; }
  Eigen::Vector3d gravity() const { return Eigen::Vector3d(0, 0, -options_.g_norm); }

  const std::vector<Eigen::Vector3d>& landmarks() const { return landmarks_; }
  const ImuSamples& imu() const { return imu_; }
  /// One FeatureFrame per frame stamp, sorted by id (= landmark index).
  const std::vector<FeatureFrame>& frames() const { return frames_; }
  /// The instant frame k shows: its stamp plus td.
  Nanoseconds exposure_time(std::size_t k) const { return frames_[k].t + from_seconds(options_.td_s); }

  /// The true body state at IMU time t (analytic, any t).
  BodyState body_state(Nanoseconds t) const {
    const double s = to_seconds(t - options_.start_ns);
    const double fs = options_.frequency_scale;
    BodyState b;
    for (int axis = 0; axis < 3; ++axis) {
      const Eigen::Vector3d h =
          detail::harmonic_sum(detail::position_harmonics()[axis], options_.position_amplitude_m, fs, s);
      b.p[axis] = options_.start_position[axis] + options_.linear_velocity[axis] * s + h[0];
      b.v[axis] = options_.linear_velocity[axis] + h[1];
      b.a[axis] = h[2];
    }
    Eigen::Vector3d ang[3];  // yaw, pitch, roll: value, rate, acceleration
    for (int axis = 0; axis < 3; ++axis)
      ang[axis] = detail::harmonic_sum(detail::angle_harmonics()[axis], options_.rotation_amplitude_rad, fs, s);
    const Eigen::Matrix3d Rz = detail::rot_z(ang[0][0]), Ry = detail::rot_y(ang[1][0]), Rx = detail::rot_x(ang[2][0]);
    const Eigen::Matrix3d dRz = Rz * detail::hat(Eigen::Vector3d::UnitZ()) * ang[0][1];
    const Eigen::Matrix3d dRy = Ry * detail::hat(Eigen::Vector3d::UnitY()) * ang[1][1];
    const Eigen::Matrix3d dRx = Rx * detail::hat(Eigen::Vector3d::UnitX()) * ang[2][1];
    b.R = R_base_ * Rz * Ry * Rx;
    b.R_dot = R_base_ * (dRz * Ry * Rx + Rz * dRy * Rx + Rz * Ry * dRx);
    b.omega_body = detail::vee(b.R.transpose() * b.R_dot);
    b.q = Eigen::Quaterniond(b.R).normalized();
    return b;
  }

  /// The true camera state at IMU time t.
  CameraState camera_state(Nanoseconds t) const {
    const BodyState b = body_state(t);
    CameraState c;
    c.q = Eigen::Quaterniond(b.R * R_body_cam_).normalized();
    c.p = b.p + b.R * p_body_cam_;
    c.v = b.v + b.R_dot * p_body_cam_;
    c.omega_cam = R_body_cam_.transpose() * b.omega_body;
    return c;
  }

  StampedPose body_pose(Nanoseconds t) const {
    const BodyState b = body_state(t);
    return {t, b.p, b.q};
  }
  StampedPose camera_pose(Nanoseconds t) const {
    const CameraState c = camera_state(t);
    return {t, c.p, c.q};
  }

  /// The exact (noise- and bias-free) IMU reading at time t.
  ImuSample ideal_imu(Nanoseconds t) const {
    const BodyState b = body_state(t);
    return {t, b.R.transpose() * (b.a - gravity()), b.omega_body};
  }

  /// True biases at IMU time t (those of the last IMU sample at or before t).
  Eigen::Vector3d acc_bias(Nanoseconds t) const { return acc_bias_[imu_index(t)]; }
  Eigen::Vector3d gyr_bias(Nanoseconds t) const { return gyr_bias_[imu_index(t)]; }

  /// Readings with stamps in [t0, t1] (both inclusive).
  ImuSamples imu_between(Nanoseconds t0, Nanoseconds t1) const {
    ImuSamples out;
    for (const ImuSample& s : imu_)
      if (s.t >= t0 && s.t <= t1) out.push_back(s);
    return out;
  }

  /// What a pre-integration from t0 to t1 consumes (as VINS-Mono feeds it): a reading at t0 and one
  /// at t1, linearly interpolated between the neighbouring samples, and every sample strictly
  /// between. t0 < t1, both inside the IMU span.
  ImuSamples imu_for_interval(Nanoseconds t0, Nanoseconds t1) const {
    ImuSamples out{interpolated_imu(t0)};
    for (const ImuSample& s : imu_)
      if (s.t > t0 && s.t < t1) out.push_back(s);
    out.push_back(interpolated_imu(t1));
    return out;
  }

  /// The stored readings linearly interpolated at t (clamped to the span).
  ImuSample interpolated_imu(Nanoseconds t) const {
    const std::size_t i = imu_index(t);
    if (i + 1 >= imu_.size() || imu_[i].t >= t) return {t, imu_[i].acc, imu_[i].gyr};
    const double w = static_cast<double>(t - imu_[i].t) / static_cast<double>(imu_[i + 1].t - imu_[i].t);
    return {t, (1 - w) * imu_[i].acc + w * imu_[i + 1].acc, (1 - w) * imu_[i].gyr + w * imu_[i + 1].gyr};
  }

 private:
  std::size_t imu_index(Nanoseconds t) const {
    const auto it = std::upper_bound(imu_.begin(), imu_.end(), t,
                                     [](Nanoseconds value, const ImuSample& s) { return value < s.t; });
    if (it == imu_.begin()) return 0;
    return static_cast<std::size_t>(it - imu_.begin()) - 1;
  }

  Nanoseconds stamp(std::size_t i, double rate_hz) const {
    return options_.start_ns + static_cast<Nanoseconds>(std::llround(static_cast<double>(i) * 1e9 / rate_hz));
  }

  void make_landmarks() {
    // Lateral extent of the whole path, sampled at 10 Hz.
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = Eigen::Vector3d::Constant(-1e9);
    for (double s = 0; s <= options_.duration_s + 1e-9; s += 0.1) {
      const Eigen::Vector3d p = camera_state(options_.start_ns + from_seconds(s)).p;
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    std::mt19937_64 rng(options_.seed);
    std::uniform_real_distribution<double> depth(options_.depth_min_m, options_.depth_max_m);
    std::uniform_real_distribution<double> lateral_y(lo.y() - options_.lateral_margin_m, hi.y() + options_.lateral_margin_m);
    std::uniform_real_distribution<double> lateral_z(lo.z() - options_.lateral_margin_m, hi.z() + options_.lateral_margin_m);
    landmarks_.reserve(options_.num_landmarks);
    for (int i = 0; i < options_.num_landmarks; ++i) {
      const double x = options_.start_position.x() + depth(rng);
      const double y = lateral_y(rng);
      const double z = lateral_z(rng);
      landmarks_.emplace_back(x, y, z);
    }
  }

  void make_imu() {
    std::mt19937_64 rng(options_.seed + 1);
    std::normal_distribution<double> unit(0.0, 1.0);
    auto gaussian3 = [&]() { return Eigen::Vector3d(unit(rng), unit(rng), unit(rng)); };
    const double dt = 1.0 / options_.imu_rate_hz;
    const std::size_t n = static_cast<std::size_t>(std::floor(options_.duration_s * options_.imu_rate_hz + 1e-9)) + 1;
    Eigen::Vector3d ba = options_.acc_bias, bg = options_.gyr_bias;
    for (std::size_t i = 0; i < n; ++i) {
      if (i > 0) {
        ba += options_.acc_w * std::sqrt(dt) * gaussian3();
        bg += options_.gyr_w * std::sqrt(dt) * gaussian3();
      }
      ImuSample s = ideal_imu(stamp(i, options_.imu_rate_hz));
      s.acc += ba + options_.acc_n / std::sqrt(dt) * gaussian3();
      s.gyr += bg + options_.gyr_n / std::sqrt(dt) * gaussian3();
      imu_.push_back(s);
      acc_bias_.push_back(ba);
      gyr_bias_.push_back(bg);
    }
  }

  void make_frames() {
    std::mt19937_64 rng(options_.seed + 2);
    std::normal_distribution<double> pixel_noise(0.0, options_.pixel_noise_px);
    const std::size_t n = static_cast<std::size_t>(std::floor(options_.duration_s * options_.frame_rate_hz + 1e-9)) + 1;
    std::vector<int> track_length(landmarks_.size(), 0);
    for (std::size_t k = 0; k < n; ++k) {
      FeatureFrame frame;
      frame.t = stamp(k, options_.frame_rate_hz);
      const CameraState c = camera_state(frame.t + from_seconds(options_.td_s));
      const Eigen::Matrix3d R_cw = c.q.toRotationMatrix().transpose();
      for (std::size_t j = 0; j < landmarks_.size(); ++j) {
        const Eigen::Vector3d P = R_cw * (landmarks_[j] - c.p);
        if (!visible(P)) {
          track_length[j] = 0;
          continue;
        }
        FeatureObservation o;
        o.id = static_cast<int>(j);
        o.pixel = camera_.project(P);
        if (options_.pixel_noise_px > 0) o.pixel += Eigen::Vector2d(pixel_noise(rng), pixel_noise(rng));
        o.point = options_.pixel_noise_px > 0 ? camera_.pixel_to_normalized(o.pixel).homogeneous()
                                              : Eigen::Vector3d(P.x() / P.z(), P.y() / P.z(), 1.0);
        // d/dt of (X/Z, Y/Z) with dP/dt = -omega x P - R_cw v (the landmark is static).
        const Eigen::Vector3d dP = -c.omega_cam.cross(P) - R_cw * c.v;
        o.velocity = Eigen::Vector2d((dP.x() * P.z() - P.x() * dP.z()) / (P.z() * P.z()),
                                     (dP.y() * P.z() - P.y() * dP.z()) / (P.z() * P.z()));
        o.track_length = ++track_length[j];
        frame.features.push_back(o);
      }
      frames_.push_back(std::move(frame));
    }
  }

  /// In front, inside the image, and in the part of the plane where the distortion is one-to-one
  /// (the strong DAVIS barrel folds far-out points back into the image).
  bool visible(const Eigen::Vector3d& P) const {
    if (P.z() < 0.1) return false;
    const Eigen::Vector2d xy(P.x() / P.z(), P.y() / P.z());
    const Eigen::Vector2d pixel = camera_.project(P);
    if (!camera_.in_image(pixel, options_.image_border_px)) return false;
    return (camera_.pixel_to_normalized(pixel) - xy).norm() < 1e-6;
  }

  SceneOptions options_;
  PinholeRadtan camera_;
  Eigen::Matrix3d R_body_cam_, R_base_;
  Eigen::Vector3d p_body_cam_;
  std::vector<Eigen::Vector3d> landmarks_;
  ImuSamples imu_;
  std::vector<Eigen::Vector3d> acc_bias_, gyr_bias_;
  std::vector<FeatureFrame> frames_;
};

/// The estimator's settings for `scene`: its camera, extrinsic and gravity, its td (not estimated).
inline VioConfig config_for(const SyntheticScene& scene) {
  VioConfig c;
  c.camera = scene.camera();
  c.body_T_cam = scene.body_T_cam();
  c.estimate_td = false;
  c.td = scene.options().td_s;
  c.imu.g_norm = scene.options().g_norm;
  return c;
}

}  // namespace es::vio::testing
