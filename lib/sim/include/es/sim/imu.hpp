#pragma once
// The IMU of a simulation: gyroscope = body angular rate, accelerometer = specific force in the
// body frame, both from the camera motion's analytic derivatives through body_T_cam, plus white
// noise and bias random walks (continuous-time densities as in VINS / Kalibr configurations).
#include <random>

#include <Eigen/Core>

#include "es/core/types.hpp"
#include "es/sim/motion.hpp"

namespace es::sim {

struct ImuSettings {
  double rate_hz = 1000;
  double acc_n = 0.1, gyr_n = 0.05;     ///< white noise densities, m/s^2/sqrt(Hz) and rad/s/sqrt(Hz)
  double acc_w = 0.002, gyr_w = 4e-5;   ///< bias random-walk densities
  double g_norm = 9.81007;              ///< gravity is (0, 0, -g_norm) in the world
  bool noise = true;                    ///< false: exact measurements with constant initial biases
  Eigen::Vector3d acc_bias = Eigen::Vector3d::Zero();  ///< biases at t = 0
  Eigen::Vector3d gyr_bias = Eigen::Vector3d::Zero();
  double time_offset_s = 0;             ///< t_imu = t_cam + offset
};

/// Body (IMU) state derived from the camera state: world_T_body = world_T_cam * inverse(body_T_cam).
struct BodyState {
  Eigen::Matrix3d R;        ///< world_R_body
  Eigen::Vector3d p, v, a;  ///< body origin in the world and its derivatives
  Eigen::Vector3d omega;    ///< angular rate in the body frame
};

BodyState body_state(const CameraState& camera, const Eigen::Matrix4d& body_T_cam);

/// Exact specific force and angular rate in the body frame.
void ideal_imu(const BodyState& body, double g_norm, Eigen::Vector3d& acc, Eigen::Vector3d& gyr);

/// Samples at k / rate_hz for k = 0 .. while <= duration (IMU clock); each measures the motion at
/// camera time t_imu - time_offset_s.
ImuSamples simulate_imu(const Motion& motion, const Eigen::Matrix4d& body_T_cam, const ImuSettings& settings,
                        Nanoseconds duration, std::mt19937_64& rng);

}  // namespace es::sim
