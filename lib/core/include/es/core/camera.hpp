#pragma once
// The DAVIS240C camera model: pinhole with radial-tangential (plumb bob) distortion, as calib.txt
// gives it (fx fy cx cy k1 k2 p1 p2 k3). Frames stay raw; the estimator undistorts points.
#include <Eigen/Core>

namespace es {

struct PinholeRadtan {
  int width = 240;
  int height = 180;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;

  /// Applies the distortion to a point on the normalized image plane (z = 1).
  Eigen::Vector2d distort(const Eigen::Vector2d& undistorted) const;
  /// d distort / d undistorted, analytic.
  Eigen::Matrix2d distort_jacobian(const Eigen::Vector2d& undistorted) const;
  /// Inverts distort() by Gauss-Newton; exact to ~1e-12 inside the image.
  Eigen::Vector2d undistort(const Eigen::Vector2d& distorted) const;

  /// A camera-frame point to its raw (distorted) pixel. Requires p.z() > 0.
  Eigen::Vector2d project(const Eigen::Vector3d& p_cam) const;
  /// A raw pixel to the undistorted normalized point (x, y) with z = 1.
  Eigen::Vector2d pixel_to_normalized(const Eigen::Vector2d& pixel) const;
  /// An undistorted normalized point to the pixel an ideal (distortion-free) camera would see.
  Eigen::Vector2d normalized_to_ideal_pixel(const Eigen::Vector2d& normalized) const;

  bool in_image(const Eigen::Vector2d& pixel, double border = 0.0) const;
};

}  // namespace es
