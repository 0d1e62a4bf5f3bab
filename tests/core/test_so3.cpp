#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "es/core/so3.hpp"

TEST(So3, ExpMatchesEigenAngleAxis) {
  const Eigen::Vector3d w(0.3, -1.1, 0.7);
  const Eigen::Matrix3d expected = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  EXPECT_LT((es::so3_exp(w) - expected).norm(), 1e-12);
  EXPECT_LT((es::quat_exp(w).toRotationMatrix() - expected).norm(), 1e-12);
}

TEST(So3, LogInvertsExpIncludingNearZeroAndNearPi) {
  const std::vector<Eigen::Vector3d> cases = {Eigen::Vector3d(1e-9, -2e-9, 0), Eigen::Vector3d(0.4, 0.2, -0.1),
                                              Eigen::Vector3d(0, 0, M_PI - 1e-7),
                                              Eigen::Vector3d(Eigen::Vector3d(2.0, -1.0, 1.5).normalized() * 3.0)};
  for (const Eigen::Vector3d& w : cases) {
    EXPECT_LT((es::so3_log(es::so3_exp(w)) - w).norm(), 1e-9) << w.transpose();
  }
}

TEST(So3, RightJacobianMatchesNumericDifferentiation) {
  const Eigen::Vector3d w(0.5, -0.3, 0.8);
  const Eigen::Matrix3d Jr = es::so3_right_jacobian(w);
  const double h = 1e-6;
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d dw = Eigen::Vector3d::Zero();
    dw[i] = h;
    // exp(w + dw) = exp(w) exp(Jr dw)  =>  Jr dw = log(exp(w)^T exp(w + dw))
    const Eigen::Vector3d column = es::so3_log(es::so3_exp(w).transpose() * es::so3_exp(w + dw)) / h;
    EXPECT_LT((column - Jr.col(i)).norm(), 1e-5);
  }
}

TEST(So3, YawIsZyxAtan2) {
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(-0.3, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  EXPECT_NEAR(es::yaw_zyx(R), 0.7, 1e-12);
  EXPECT_NEAR(es::rotation_angle(es::so3_exp(Eigen::Vector3d(0, 0.25, 0))), 0.25, 1e-12);
}
