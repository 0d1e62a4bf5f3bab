#pragma once
// An analytic body trajectory with closed-form IMU readings, for the back end's tests: position a
// sum of sines, orientation Rz(a) Ry(b) Rx(c) with sinusoidal angles, so the body rate and the
// specific force are exact.
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace es::vio::testing {

struct AnalyticImuTrajectory {
  Eigen::Vector3d g_world{0, 0, -9.81};

  Eigen::Vector3d position(double t) const { return {std::sin(t), std::cos(1.3 * t), 0.5 * std::sin(0.7 * t)}; }
  Eigen::Vector3d velocity(double t) const {
    return {std::cos(t), -1.3 * std::sin(1.3 * t), 0.35 * std::cos(0.7 * t)};
  }
  Eigen::Vector3d acceleration(double t) const {
    return {-std::sin(t), -1.69 * std::cos(1.3 * t), -0.245 * std::sin(0.7 * t)};
  }
  // Euler angles and their rates.
  Eigen::Vector3d angles(double t) const {
    return {0.5 * std::sin(0.5 * t), 0.2 * std::cos(0.8 * t), 0.3 * std::sin(t)};
  }
  Eigen::Vector3d angle_rates(double t) const {
    return {0.25 * std::cos(0.5 * t), -0.16 * std::sin(0.8 * t), 0.3 * std::cos(t)};
  }
  Eigen::Quaterniond orientation(double t) const {
    const Eigen::Vector3d e = angles(t);
    return Eigen::Quaterniond(Eigen::AngleAxisd(e.x(), Eigen::Vector3d::UnitZ()) *
                              Eigen::AngleAxisd(e.y(), Eigen::Vector3d::UnitY()) *
                              Eigen::AngleAxisd(e.z(), Eigen::Vector3d::UnitX()));
  }
  /// Body-frame angular rate of R = Rz(a) Ry(b) Rx(c).
  Eigen::Vector3d gyro(double t) const {
    const Eigen::Vector3d e = angles(t), r = angle_rates(t);
    const Eigen::Matrix3d Ry = Eigen::AngleAxisd(e.y(), Eigen::Vector3d::UnitY()).toRotationMatrix();
    const Eigen::Matrix3d Rx = Eigen::AngleAxisd(e.z(), Eigen::Vector3d::UnitX()).toRotationMatrix();
    return Rx.transpose() * Ry.transpose() * Eigen::Vector3d(0, 0, r.x()) +
           Rx.transpose() * Eigen::Vector3d(0, r.y(), 0) + Eigen::Vector3d(r.z(), 0, 0);
  }
  /// Specific force in the body frame.
  Eigen::Vector3d accel(double t) const {
    return orientation(t).toRotationMatrix().transpose() * (acceleration(t) - g_world);
  }
};

}  // namespace es::vio::testing
