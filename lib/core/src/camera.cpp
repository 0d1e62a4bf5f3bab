#include "es/core/camera.hpp"

#include <Eigen/LU>

namespace es {

Eigen::Vector2d PinholeRadtan::distort(const Eigen::Vector2d& u) const {
  const double x = u.x(), y = u.y();
  const double r2 = x * x + y * y;
  const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
  return {x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x), y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y};
}

Eigen::Matrix2d PinholeRadtan::distort_jacobian(const Eigen::Vector2d& u) const {
  const double x = u.x(), y = u.y();
  const double r2 = x * x + y * y;
  const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
  const double dradial_dr2 = k1 + r2 * (2 * k2 + 3 * r2 * k3);
  Eigen::Matrix2d J;
  J(0, 0) = radial + x * dradial_dr2 * 2 * x + 2 * p1 * y + p2 * 6 * x;
  J(0, 1) = x * dradial_dr2 * 2 * y + 2 * p1 * x + p2 * 2 * y;
  J(1, 0) = y * dradial_dr2 * 2 * x + p1 * 2 * x + 2 * p2 * y;
  J(1, 1) = radial + y * dradial_dr2 * 2 * y + p1 * 6 * y + 2 * p2 * x;
  return J;
}

Eigen::Vector2d PinholeRadtan::undistort(const Eigen::Vector2d& d) const {
  Eigen::Vector2d u = d;
  for (int i = 0; i < 30; ++i) {
    const Eigen::Vector2d residual = distort(u) - d;
    if (residual.squaredNorm() < 1e-28) break;
    u -= distort_jacobian(u).inverse() * residual;
  }
  return u;
}

Eigen::Vector2d PinholeRadtan::project(const Eigen::Vector3d& p) const {
  const Eigen::Vector2d d = distort(Eigen::Vector2d(p.x() / p.z(), p.y() / p.z()));
  return {fx * d.x() + cx, fy * d.y() + cy};
}

Eigen::Vector2d PinholeRadtan::pixel_to_normalized(const Eigen::Vector2d& pixel) const {
  return undistort(Eigen::Vector2d((pixel.x() - cx) / fx, (pixel.y() - cy) / fy));
}

Eigen::Vector2d PinholeRadtan::normalized_to_ideal_pixel(const Eigen::Vector2d& n) const {
  return {fx * n.x() + cx, fy * n.y() + cy};
}

bool PinholeRadtan::in_image(const Eigen::Vector2d& pixel, double border) const {
  return pixel.x() >= border && pixel.y() >= border && pixel.x() <= width - 1 - border &&
         pixel.y() <= height - 1 - border;
}

}  // namespace es
