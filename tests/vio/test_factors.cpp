// Every factor's analytic Jacobian against central differences in the tangent space, the pose
// manifold's Plus/Minus round trip, and zero residuals at the true states.
#include <cmath>

#include <gtest/gtest.h>

#include "es/core/so3.hpp"
#include "es/vio/factors.hpp"
#include "imu_test_trajectory.hpp"
#include "numeric_jacobian.hpp"

namespace es::vio {
namespace {

using testing::analytic_tangent_jacobian;
using testing::AnalyticImuTrajectory;
using testing::numeric_tangent_jacobian;

std::array<double, 7> pose_block(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  return {p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w()};
}

TEST(PoseManifold, MinusInvertsPlus) {
  const PoseManifold manifold;
  const auto x = pose_block({1, 2, 3}, Eigen::Quaterniond(0.8, 0.2, -0.4, 0.3).normalized());
  const double delta[6] = {0.1, -0.2, 0.3, 0.05, -0.07, 0.02};
  double y[7], back[6];
  manifold.Plus(x.data(), delta, y);
  manifold.Minus(y, x.data(), back);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(back[k], delta[k], 1e-12);
  // Right perturbation: q+ = q exp(dtheta).
  const Eigen::Quaterniond expected =
      Eigen::Quaterniond(x[6], x[3], x[4], x[5]) * quat_exp(Eigen::Vector3d(delta[3], delta[4], delta[5]));
  EXPECT_NEAR(std::abs(expected.dot(Eigen::Quaterniond(y[6], y[3], y[4], y[5]))), 1.0, 1e-12);
}

struct ImuFactorCase {
  AnalyticImuTrajectory traj;
  double t0 = 1.0, t1 = 1.1;
  Eigen::Vector3d ba{0.03, -0.02, 0.05}, bg{0.002, -0.003, 0.001};
  ImuPreintegration pre{traj.accel(t0) + ba, traj.gyro(t0) + bg, ba * 0.5, bg * 0.5, ImuNoiseParams{}};
  std::array<double, 7> pose_i{}, pose_j{};
  std::array<double, 9> sb_i{}, sb_j{};

  ImuFactorCase() {
    for (int k = 1; k <= 100; ++k) {
      const double t = t0 + k * 1e-3;
      pre.push_back(1e-3, traj.accel(t) + ba, traj.gyro(t) + bg);
    }
    pose_i = pose_block(traj.position(t0), traj.orientation(t0));
    pose_j = pose_block(traj.position(t1), traj.orientation(t1));
    const Eigen::Vector3d vi = traj.velocity(t0), vj = traj.velocity(t1);
    sb_i = {vi.x(), vi.y(), vi.z(), ba.x(), ba.y(), ba.z(), bg.x(), bg.y(), bg.z()};
    sb_j = {vj.x(), vj.y(), vj.z(), ba.x(), ba.y(), ba.z(), bg.x(), bg.y(), bg.z()};
  }
};

TEST(ImuFactor, JacobiansMatchNumericDifferentiation) {
  ImuFactorCase c;
  // Move away from the truth so that no Jacobian term vanishes by accident.
  c.pose_j[0] += 0.05;
  c.sb_j[1] -= 0.1;
  c.sb_i[4] += 0.01;
  c.sb_i[7] -= 0.004;
  const ImuFactor factor(&c.pre, c.traj.g_world);
  const PoseManifold manifold;
  const std::vector<double*> blocks{c.pose_i.data(), c.sb_i.data(), c.pose_j.data(), c.sb_j.data()};
  const std::vector<const ceres::Manifold*> manifolds{&manifold, nullptr, &manifold, nullptr};
  for (int b = 0; b < 4; ++b) {
    const auto analytic = analytic_tangent_jacobian(factor, blocks, manifolds, b);
    const auto numeric = numeric_tangent_jacobian(factor, blocks, manifolds, b);
    // The bias-rotation term is first order in the correction, as in VINS-Mono.
    EXPECT_LT((analytic - numeric).norm(), 1e-3 * numeric.norm() + 1e-6) << "block " << b << "\nanalytic\n"
                                                                      << analytic << "\nnumeric\n"
                                                                      << numeric;
  }
}

TEST(ImuFactor, ResidualIsSmallAtTheTrueStates) {
  ImuFactorCase c;
  const ImuFactor factor(&c.pre, c.traj.g_world);
  const double* blocks[4] = {c.pose_i.data(), c.sb_i.data(), c.pose_j.data(), c.sb_j.data()};
  Vector15d r;
  factor.Evaluate(blocks, r.data(), nullptr);
  // Whitened: small compared with one standard deviation.
  EXPECT_LT(r.norm(), 0.1);
}

TEST(ImuFactor, WhitensItsIntervalUntilTheCovarianceChanges) {
  // The estimator keeps a factor across solves while whitens() holds: a kept factor must evaluate
  // as a new one, and an interval that grew (a merge) or was re-propagated must not be whitened so.
  ImuFactorCase c;
  const ImuFactor kept(&c.pre, c.traj.g_world);
  EXPECT_TRUE(kept.whitens(&c.pre));
  ImuPreintegration other = c.pre;
  EXPECT_FALSE(kept.whitens(&other));  // the same values, another interval
  const double* blocks[4] = {c.pose_i.data(), c.sb_i.data(), c.pose_j.data(), c.sb_j.data()};
  Vector15d r_kept, r_new;
  kept.Evaluate(blocks, r_kept.data(), nullptr);
  ImuFactor(&c.pre, c.traj.g_world).Evaluate(blocks, r_new.data(), nullptr);
  EXPECT_EQ(r_kept, r_new);
  c.pre.repropagate(c.ba * 0.6, c.bg * 0.6);
  EXPECT_FALSE(kept.whitens(&c.pre));
  const ImuFactor rebuilt(&c.pre, c.traj.g_world);
  EXPECT_TRUE(rebuilt.whitens(&c.pre));
  c.pre.push_back(1e-3, c.traj.accel(c.t1 + 1e-3), c.traj.gyro(c.t1 + 1e-3));
  EXPECT_FALSE(rebuilt.whitens(&c.pre));
}

struct ReprojectionCase {
  Eigen::Matrix3d R_bc = so3_exp(Eigen::Vector3d(0.01, -0.02, 0.005));
  Eigen::Vector3d p_bc{0.005, -0.006, 0.03};
  Eigen::Vector3d Pi{0.1, 0.2, -0.1}, Pj{0.3, 0.1, 0.05};
  Eigen::Quaterniond Qi = quat_exp(Eigen::Vector3d(0.1, 0.2, -0.1)), Qj = quat_exp(Eigen::Vector3d(0.15, 0.1, 0.05));
  Eigen::Vector3d landmark{0.5, -0.3, 3.0};
  double td = 0.004;

  // The camera sees the landmark at the state time; the recorded point is where it was td_rec
  // earlier along the image velocity, so that shifting it by (td - td_rec) velocity restores it.
  ReprojectionFactor::Observation observe(const Eigen::Vector3d& P, const Eigen::Quaterniond& Q,
                                          const Eigen::Vector2d& velocity, double td_rec) const {
    const Eigen::Vector3d cam = R_bc.transpose() * (Q.inverse() * (landmark - P) - p_bc);
    const Eigen::Vector3d point = cam / cam.z();
    const Eigen::Vector3d vel(velocity.x(), velocity.y(), 0);
    return {point + (td - td_rec) * vel, velocity, td_rec};
  }
  double inverse_depth_in_i() const {
    return 1.0 / (R_bc.transpose() * (Qi.inverse() * (landmark - Pi) - p_bc)).z();
  }
};

TEST(ReprojectionFactor, ZeroResidualAtTheTruthAndJacobiansMatchNumericDifferentiation) {
  const ReprojectionCase c;
  const auto obs_i = c.observe(c.Pi, c.Qi, {0.2, -0.1}, 0.001);
  const auto obs_j = c.observe(c.Pj, c.Qj, {-0.05, 0.3}, 0.002);
  const ReprojectionFactor factor(obs_i, obs_j, c.R_bc, c.p_bc, 200.0 / 1.5);
  auto pose_i = pose_block(c.Pi, c.Qi), pose_j = pose_block(c.Pj, c.Qj);
  double inv_depth = c.inverse_depth_in_i(), td = c.td;
  {
    const double* blocks[4] = {pose_i.data(), pose_j.data(), &inv_depth, &td};
    Eigen::Vector2d r;
    factor.Evaluate(blocks, r.data(), nullptr);
    EXPECT_LT(r.norm(), 1e-9);
  }
  inv_depth *= 1.1;
  td += 0.003;
  const PoseManifold manifold;
  const std::vector<double*> blocks{pose_i.data(), pose_j.data(), &inv_depth, &td};
  const std::vector<const ceres::Manifold*> manifolds{&manifold, &manifold, nullptr, nullptr};
  for (int b = 0; b < 4; ++b) {
    const auto analytic = analytic_tangent_jacobian(factor, blocks, manifolds, b);
    const auto numeric = numeric_tangent_jacobian(factor, blocks, manifolds, b);
    EXPECT_LT((analytic - numeric).norm(), 1e-6 * numeric.norm() + 1e-6) << "block " << b << "\nanalytic\n"
                                                                      << analytic << "\nnumeric\n"
                                                                      << numeric;
  }
}

TEST(ReprojectionFactor, ObservesExactlyItsTwoObservations) {
  // The estimator reuses a factor for a track's observation pair only when observes() holds.
  const ReprojectionCase c;
  const auto obs_i = c.observe(c.Pi, c.Qi, {0.2, -0.1}, 0.001);
  const auto obs_j = c.observe(c.Pj, c.Qj, {-0.05, 0.3}, 0.002);
  const ReprojectionFactor factor(obs_i, obs_j, c.R_bc, c.p_bc, 200.0 / 1.5);
  EXPECT_TRUE(factor.observes(obs_i, obs_j));
  EXPECT_FALSE(factor.observes(obs_j, obs_i));
  auto moved = obs_j;
  moved.point.x() = std::nextafter(moved.point.x(), 1.0);
  EXPECT_FALSE(factor.observes(obs_i, moved));
  moved = obs_j;
  moved.velocity.y() += 1e-12;
  EXPECT_FALSE(factor.observes(obs_i, moved));
  moved = obs_i;
  moved.td += 1e-9;
  EXPECT_FALSE(factor.observes(moved, obs_j));
}

}  // namespace
}  // namespace es::vio
