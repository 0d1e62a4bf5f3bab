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
/// the pre-integrations' d(rotation)/d(bg)); the caller adds it and repropagates. It is relative to
/// the pre-integrations' linearized_bg (the first one's, should they differ). Zero when fewer than
/// two frames or when the rotations leave the bias unobservable.
Eigen::Vector3d estimate_gyro_bias_correction(const std::vector<AlignmentFrame>& frames);

struct AlignmentOptions {
  /// The unconstrained gravity's norm may differ from g_norm by this much (m/s^2) before it is
  /// refined; more means the alignment is wrong.
  double max_gravity_norm_error = 1.0;
  int gravity_refinement_iterations = 4;
  /// The scale's standard deviation (from the least-squares residual), relative to the scale, above
  /// which the motion is taken as not exciting enough to observe it.
  double max_scale_relative_std = 0.2;
};

struct AlignmentResult {
  bool success = false;
  std::string failure;
  double scale = 0;                           ///< metric = scale * SfM
  /// The gravity acceleration in c0 (pointing down, as g_world = (0, 0, -g) of the pre-integration
  /// residual), |g| = g_norm.
  Eigen::Vector3d gravity_c0 = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> velocities_c0;  ///< body velocity per frame, in c0, metric
  double scale_relative_std = 0;               ///< of the final solve, for diagnostics
  double unrefined_gravity_norm = 0;           ///< |g| of the unconstrained linear solve
  /// The scale of the unconstrained linear solve, before the refinement on |g| = g_norm re-solves
  /// it (VINS-Mono's RefineGravity). Diagnostic: es-probe-vio-init prints both.
  double unrefined_scale = 0;
};

/// Scale, gravity and body velocities in c0 from the pre-integrated position and velocity deltas
/// (accelerometer bias taken as the pre-integrations' linearization). Needs at least 4 frames.
/// `p_body_cam`: translation of body_T_cam (camera centre in the body frame). `R_body_cam` is
/// already inside the frames' R_c0_body and is not used again.
AlignmentResult align_visual_inertial(const std::vector<AlignmentFrame>& frames, const Eigen::Vector3d& p_body_cam,
                                      const Eigen::Matrix3d& R_body_cam, double g_norm,
                                      const AlignmentOptions& options = AlignmentOptions());

/// The window's states in a gravity-aligned world, as the estimator starts from them: z up
/// (gravity (0, 0, -g_norm)), yaw zero for the first body, the first body at the origin; metric
/// positions P_k = R_world_c0 (s p_c0_cam_k - R_c0_body_k p_body_cam - P_0 in c0).
struct AlignedStates {
  Eigen::Matrix3d R_world_c0 = Eigen::Matrix3d::Identity();
  std::vector<Eigen::Matrix3d> R_world_body;
  std::vector<Eigen::Vector3d> p_world_body;
  std::vector<Eigen::Vector3d> v_world_body;
};

/// `alignment` must be a successful result for the same `frames`.
AlignedStates gravity_aligned_states(const std::vector<AlignmentFrame>& frames, const AlignmentResult& alignment,
                                     const Eigen::Vector3d& p_body_cam);

}  // namespace es::vio
