#pragma once
// Visual-inertial alignment, the second step of VINS-Mono's initialization: the gyroscope bias
// from the SfM rotations against the pre-integrated ones, then scale, gravity and velocities by
// linear least squares, and gravity refined on its tangent sphere to the known norm.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "es/core/time.hpp"
#include "es/vio/imu_preintegration.hpp"

namespace es::vio {

struct AlignmentFrame {
  Nanoseconds t = 0;
  Eigen::Matrix3d R_c0_body = Eigen::Matrix3d::Identity();  ///< body orientation in the SfM frame c0
  Eigen::Vector3d p_c0_cam = Eigen::Vector3d::Zero();       ///< camera position in c0, up to scale
  /// Pre-integration from the previous frame to this one; nullptr for the first frame.
  const ImuPreintegration* preintegration = nullptr;
};

/// The gyroscope bias correction that best explains the SfM rotations (a 3x3 normal equation on
/// the pre-integrations' d(rotation)/d(bg)); the caller adds it and repropagates.
Eigen::Vector3d estimate_gyro_bias_correction(const std::vector<AlignmentFrame>& frames);

struct AlignmentResult {
  bool success = false;
  std::string failure;
  double scale = 0;                           ///< metric = scale * SfM
  Eigen::Vector3d gravity_c0 = Eigen::Vector3d::Zero();  ///< gravity vector in c0, |g| = g_norm
  std::vector<Eigen::Vector3d> velocities_c0;  ///< body velocity per frame, in c0, metric
};

/// `p_body_cam`: translation of body_T_cam (camera centre in the body frame).
AlignmentResult align_visual_inertial(const std::vector<AlignmentFrame>& frames, const Eigen::Vector3d& p_body_cam,
                                      const Eigen::Matrix3d& R_body_cam, double g_norm);

}  // namespace es::vio
