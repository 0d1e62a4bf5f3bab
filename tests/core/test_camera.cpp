#include <gtest/gtest.h>

#include "es/core/camera.hpp"

namespace {

es::PinholeRadtan davis240c() {
  es::PinholeRadtan c;
  c.fx = 200.9354865692783;
  c.fy = 200.89946616435034;
  c.cx = 133.58676606909603;
  c.cy = 112.08505671136956;
  c.k1 = -0.38640748987579837;
  c.k2 = 0.20391235914789577;
  c.p1 = 0.0012730390721902355;
  c.p2 = -0.00032779390763385696;
  return c;
}

}  // namespace

TEST(PinholeRadtan, UndistortInvertsDistortOverTheWholeImage) {
  const auto cam = davis240c();
  for (int v = 0; v < cam.height; v += 15) {
    for (int u = 0; u < cam.width; u += 15) {
      const Eigen::Vector2d pixel(u, v);
      const Eigen::Vector2d n = cam.pixel_to_normalized(pixel);
      EXPECT_LT((cam.project(Eigen::Vector3d(n.x(), n.y(), 1.0)) - pixel).norm(), 1e-9) << u << "," << v;
    }
  }
}

TEST(PinholeRadtan, DistortJacobianMatchesNumericDifferentiation) {
  const auto cam = davis240c();
  const Eigen::Vector2d x(0.31, -0.22);
  const Eigen::Matrix2d J = cam.distort_jacobian(x);
  const double h = 1e-7;
  for (int i = 0; i < 2; ++i) {
    Eigen::Vector2d d = Eigen::Vector2d::Zero();
    d[i] = h;
    const Eigen::Vector2d numeric = (cam.distort(x + d) - cam.distort(x - d)) / (2 * h);
    EXPECT_LT((numeric - J.col(i)).norm(), 1e-7);
  }
}

TEST(PinholeRadtan, ClosedFormOfPureRadialDistortion) {
  es::PinholeRadtan cam;
  cam.fx = cam.fy = 100;
  cam.cx = cam.cy = 50;
  cam.k1 = 0.1;
  // r^2 = 0.25: the radial factor is 1.025.
  const Eigen::Vector2d p = cam.project(Eigen::Vector3d(0.5, 0.0, 1.0));
  EXPECT_NEAR(p.x(), 50 + 100 * 0.5 * 1.025, 1e-12);
  EXPECT_NEAR(p.y(), 50, 1e-12);
}
