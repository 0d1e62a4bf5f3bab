#pragma once
// Synthetic trajectories for the eval tests: smooth closed-form motion sampled at given stamps.
#include <cmath>

#include "es/core/so3.hpp"
#include "es/core/types.hpp"

namespace es::eval::testing {

/// A helix with varying attitude, t in seconds from `origin`.
inline StampedPose helix_pose(Nanoseconds origin, double t) {
  StampedPose pose;
  pose.t = origin + from_seconds(t);
  pose.p = Eigen::Vector3d(std::cos(0.7 * t), std::sin(0.7 * t), 0.1 * t);
  pose.q = quat_exp(Eigen::Vector3d(0.2 * std::sin(t), 0.1 * std::cos(0.5 * t), 0.7 * t));
  return pose;
}

/// Poses at origin + k * period for k = 0..count-1.
inline Trajectory helix(Nanoseconds origin, double period_s, int count, double offset_s = 0) {
  Trajectory trajectory;
  for (int k = 0; k < count; ++k) trajectory.push_back(helix_pose(origin, offset_s + k * period_s));
  return trajectory;
}

}  // namespace es::eval::testing
