#pragma once
// The estimator's Ceres pieces: the SE3 pose manifold, the 15-dimensional IMU factor and the
// reprojection factor with inverse depth and the camera-IMU time offset. Jacobians are analytic.
//
// Pose blocks hold 7 doubles [p (3), q (x, y, z, w)]; their tangent is [dp, dtheta] with
// q+ = q * exp(dtheta) (a right perturbation). Factors return their Jacobian in the tangent in the
// first 6 columns of the 7-column block and zero in the last; PoseManifold::PlusJacobian is the
// matching lift [I6; 0], so the product Ceres forms is the exact tangent Jacobian (VINS-Mono's
// arrangement, cheaper than chaining through the quaternion).
// Speed-bias blocks hold 9 doubles [v, ba, bg].
#include <ceres/ceres.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "es/vio/imu_preintegration.hpp"

namespace es::vio {

constexpr int kPoseSize = 7;
constexpr int kPoseTangentSize = 6;
constexpr int kSpeedBiasSize = 9;

class PoseManifold : public ceres::Manifold {
 public:
  int AmbientSize() const override { return kPoseSize; }
  int TangentSize() const override { return kPoseTangentSize; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  /// [p_y - p_x, log(q_x^-1 q_y)].
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;
};

/// IMU residual between frames i and j, whitened by the pre-integration's covariance.
/// Parameters: pose_i, speed_bias_i, pose_j, speed_bias_j.
class ImuFactor : public ceres::SizedCostFunction<15, kPoseSize, kSpeedBiasSize, kPoseSize, kSpeedBiasSize> {
 public:
  /// `preintegration` must outlive the factor and not be re-propagated while the factor is used
  /// (the whitening is computed here, once, rather than at every evaluation).
  ImuFactor(const ImuPreintegration* preintegration, const Eigen::Vector3d& g_world);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  /// Whether this factor still whitens `p` as a new one would: the same interval, with the
  /// covariance it was built from (a re-propagation or a merge changes it).
  bool whitens(const ImuPreintegration* p) const { return pre_ == p && covariance_ == p->covariance; }

 private:
  const ImuPreintegration* pre_;
  Eigen::Vector3d g_world_;
  Matrix15d covariance_;  ///< the pre-integration's when the factor was built
  Matrix15d sqrt_info_;   ///< L^T of the information's Cholesky factor L
};

/// Reprojection of a feature anchored in frame i (inverse depth along its normalized ray) into
/// frame j, on the normalized plane, with the observations shifted along their image velocities
/// by the change of the time offset since they were recorded (VINS-Mono's td model).
/// Parameters: pose_i, pose_j, inverse_depth (1), td (1).
class ReprojectionFactor : public ceres::SizedCostFunction<2, kPoseSize, kPoseSize, 1, 1> {
 public:
  struct Observation {
    Eigen::Vector3d point;     ///< normalized (x, y, 1)
    Eigen::Vector2d velocity;  ///< on the normalized plane, 1/s
    double td;                 ///< time offset the frame's state was stamped with
    /// Exactly the same values (a factor built from equal observations evaluates bit for bit alike).
    bool operator==(const Observation& o) const { return point == o.point && velocity == o.velocity && td == o.td; }
  };
  /// `sqrt_information`: scalar weight, focal length / pixel noise.
  ReprojectionFactor(const Observation& i, const Observation& j, const Eigen::Matrix3d& R_body_cam,
                     const Eigen::Vector3d& p_body_cam, double sqrt_information);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  /// Whether this factor is the one of observations (i, j): it depends on nothing else that varies.
  bool observes(const Observation& i, const Observation& j) const { return i_ == i && j_ == j; }

 private:
  Observation i_, j_;
  Eigen::Matrix3d R_bc_;
  Eigen::Vector3d p_bc_;
  double sqrt_info_;
};

}  // namespace es::vio
