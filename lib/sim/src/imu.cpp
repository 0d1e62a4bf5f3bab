#include "es/sim/imu.hpp"

#include <cmath>

namespace es::sim {

BodyState body_state(const CameraState& camera, const Eigen::Matrix4d& body_T_cam) {
  const Eigen::Matrix3d R_bc = body_T_cam.topLeftCorner<3, 3>();
  const Eigen::Vector3d t_bc = body_T_cam.topRightCorner<3, 1>();
  // cam_T_body: rotation R_bc^T, translation -R_bc^T t_bc (the body origin in the camera frame).
  const Eigen::Matrix3d R_cb = R_bc.transpose();
  const Eigen::Vector3d p_cb = -R_cb * t_bc;
  BodyState body;
  body.R = camera.R * R_cb;
  body.p = camera.p + camera.R * p_cb;
  body.v = camera.v + camera.dR * p_cb;
  body.a = camera.a + camera.ddR * p_cb;
  body.omega = R_bc * camera.omega_cam();
  return body;
}

void ideal_imu(const BodyState& body, double g_norm, Eigen::Vector3d& acc, Eigen::Vector3d& gyr) {
  const Eigen::Vector3d gravity(0, 0, -g_norm);
  acc = body.R.transpose() * (body.a - gravity);
  gyr = body.omega;
}

ImuSamples simulate_imu(const Motion& motion, const Eigen::Matrix4d& body_T_cam, const ImuSettings& settings,
                        Nanoseconds duration, std::mt19937_64& rng) {
  ImuSamples samples;
  const double dt = 1.0 / settings.rate_hz;
  const Nanoseconds offset = from_seconds(settings.time_offset_s);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Vector3d acc_bias = settings.acc_bias, gyr_bias = settings.gyr_bias;
  // Discrete equivalents of the continuous densities.
  const double acc_sigma = settings.acc_n / std::sqrt(dt), gyr_sigma = settings.gyr_n / std::sqrt(dt);
  const double acc_walk = settings.acc_w * std::sqrt(dt), gyr_walk = settings.gyr_w * std::sqrt(dt);
  auto draw = [&]() { return Eigen::Vector3d(normal(rng), normal(rng), normal(rng)); };
  for (std::int64_t k = 0;; ++k) {
    const Nanoseconds t = from_seconds(static_cast<double>(k) * dt);
    if (t > duration) break;
    ImuSample s;
    s.t = t;
    ideal_imu(body_state(motion.state(to_seconds(t - offset)), body_T_cam), settings.g_norm, s.acc, s.gyr);
    s.acc += acc_bias;
    s.gyr += gyr_bias;
    if (settings.noise) {
      s.acc += acc_sigma * draw();
      s.gyr += gyr_sigma * draw();
      acc_bias += acc_walk * draw();
      gyr_bias += gyr_walk * draw();
    }
    samples.push_back(s);
  }
  return samples;
}

}  // namespace es::sim
