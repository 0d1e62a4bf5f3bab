#pragma once
// Rotation compensation of event slices by the gyroscope (as Rebecq et al., BMVC 2017, and
// Ultimate SLAM draw their event frames): a slice of N events spans 7.6-140 ms on the poster_6dof
// twin, over which the camera's turn smears an edge by 2-13 px. Each event is moved along the
// turn to where the same ray would fall at the slice's reference time, so the frame pictures the
// edges at that instant. Translation is left as it is (it needs depths); the gyroscope's bias is
// not taken out (the front end runs before the estimator, and 0.01 rad/s over 0.1 s is 0.2 px).
#include <vector>

#include <Eigen/Core>

#include "es/core/camera.hpp"
#include "es/core/types.hpp"

namespace es::vio {

class RotationCompensation {
 public:
  /// `imu` (time order) must outlive this. td: t_imu = t_cam + td, seconds.
  RotationCompensation(const PinholeRadtan& camera, const Eigen::Matrix3d& R_body_cam, const ImuSamples& imu,
                       double td);

  /// accumulator::FrameGenerator::SliceWarp: events [begin, end) (time order) moved to where the
  /// camera's turn puts them at t_ref, rounded to the nearest pixel; those that leave the sensor are
  /// dropped. A slice the gyroscope does not cover (with t_ref) is copied as it is.
  void warp(const Event* begin, const Event* end, Nanoseconds t_ref, Events& out);

 private:
  PinholeRadtan camera_;
  Eigen::Matrix3d R_cam_body_;
  const ImuSamples& imu_;
  Nanoseconds td_;
  /// Per pixel (row-major): its undistorted ray's x and y at z = 1. Two doubles, not three: the
  /// table (691 KB at 240 x 180) then stays in a 1 MB L2 cache beside the frame, where the lookups
  /// of scattered events were the warp's main cost (half its time waited on this load).
  std::vector<Eigen::Vector2d> bearing_;
  /// For the slice being warped, per reading from the last one at or before its first event: the
  /// camera rotation from the reading's time to the camera at t_ref, and its rate in the camera frame.
  std::vector<Eigen::Matrix3d> R_ref_;
  std::vector<Eigen::Vector3d> rate_;
};

}  // namespace es::vio
