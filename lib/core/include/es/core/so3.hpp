#pragma once
// Rotation helpers on SO(3): the hat map, the exponential and logarithm, and ZYX yaw.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace es {

/// [w]x: the skew-symmetric matrix with [w]x v = w x v.
Eigen::Matrix3d skew(const Eigen::Vector3d& w);

/// exp([w]x) by Rodrigues' formula, accurate down to |w| = 0.
Eigen::Matrix3d so3_exp(const Eigen::Vector3d& w);
Eigen::Quaterniond quat_exp(const Eigen::Vector3d& w);

/// The rotation vector w with exp([w]x) = R, |w| in [0, pi].
Eigen::Vector3d so3_log(const Eigen::Matrix3d& R);

/// Right Jacobian of SO(3): exp(w + dw) ~= exp(w) exp(Jr(w) dw).
Eigen::Matrix3d so3_right_jacobian(const Eigen::Vector3d& w);

/// Yaw of R in ZYX Euler angles: atan2(R10, R00), radians.
double yaw_zyx(const Eigen::Matrix3d& R);

/// Rotation angle of R in radians, in [0, pi].
double rotation_angle(const Eigen::Matrix3d& R);

}  // namespace es
