// Pre-integration against the analytic trajectory (dense truth) and its bias Jacobians against
// re-integration at perturbed biases (central differences).
#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "es/core/so3.hpp"
#include "es/vio/imu_preintegration.hpp"
#include "imu_test_trajectory.hpp"

namespace es::vio {
namespace {

using testing::AnalyticImuTrajectory;

ImuPreintegration integrate(const AnalyticImuTrajectory& traj, double t0, double t1, double dt,
                            const Eigen::Vector3d& ba, const Eigen::Vector3d& bg,
                            const Eigen::Vector3d& true_ba = Eigen::Vector3d::Zero(),
                            const Eigen::Vector3d& true_bg = Eigen::Vector3d::Zero()) {
  ImuPreintegration pre(traj.accel(t0) + true_ba, traj.gyro(t0) + true_bg, ba, bg, ImuNoiseParams{});
  const int n = static_cast<int>(std::lround((t1 - t0) / dt));
  for (int k = 1; k <= n; ++k) {
    const double t = t0 + k * dt;
    pre.push_back(dt, traj.accel(t) + true_ba, traj.gyro(t) + true_bg);
  }
  return pre;
}

TEST(ImuPreintegration, GyroRateMatchesNumericDerivativeOfOrientation) {
  const AnalyticImuTrajectory traj;
  const double t = 1.234, h = 1e-5;
  const Eigen::Matrix3d dR = traj.orientation(t - h).toRotationMatrix().transpose() *
                             traj.orientation(t + h).toRotationMatrix();
  EXPECT_LT((so3_log(dR) / (2 * h) - traj.gyro(t)).norm(), 1e-8);
}

TEST(ImuPreintegration, DeltasMatchTheTrueMotion) {
  const AnalyticImuTrajectory traj;
  const double t0 = 2.0, t1 = 2.034;
  const ImuPreintegration pre = integrate(traj, t0, t1, 1e-3, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  EXPECT_NEAR(pre.sum_dt, t1 - t0, 1e-12);
  const Vector15d r = pre.evaluate(traj.position(t0), traj.orientation(t0), traj.velocity(t0), Eigen::Vector3d::Zero(),
                                   Eigen::Vector3d::Zero(), traj.position(t1), traj.orientation(t1),
                                   traj.velocity(t1), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                   traj.g_world);
  EXPECT_LT(r.segment<3>(kP).norm(), 1e-7);
  EXPECT_LT(r.segment<3>(kR).norm(), 1e-7);
  EXPECT_LT(r.segment<3>(kV).norm(), 1e-6);
  // A finer step converges: the midpoint rule is second order.
  const ImuPreintegration fine = integrate(traj, t0, t1, 1e-4, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  const Vector15d rf = fine.evaluate(traj.position(t0), traj.orientation(t0), traj.velocity(t0),
                                     Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), traj.position(t1),
                                     traj.orientation(t1), traj.velocity(t1), Eigen::Vector3d::Zero(),
                                     Eigen::Vector3d::Zero(), traj.g_world);
  EXPECT_LT(rf.norm(), 0.05 * r.norm() + 1e-12);
}

TEST(ImuPreintegration, BiasJacobiansMatchReintegration) {
  const AnalyticImuTrajectory traj;
  const Eigen::Vector3d ba(0.05, -0.03, 0.02), bg(0.004, -0.006, 0.003);
  ImuPreintegration pre = integrate(traj, 1.0, 1.1, 1e-3, ba, bg);
  const double h = 1e-5;
  for (int axis = 0; axis < 6; ++axis) {
    Eigen::Matrix<double, 6, 1> d = Eigen::Matrix<double, 6, 1>::Zero();
    d(axis) = h;
    ImuPreintegration plus = pre, minus = pre;
    plus.repropagate(ba + d.head<3>(), bg + d.tail<3>());
    minus.repropagate(ba - d.head<3>(), bg - d.tail<3>());
    const int col = axis < 3 ? kBa + axis : kBg + axis - 3;
    const Eigen::Vector3d dp = (plus.delta_p - minus.delta_p) / (2 * h);
    const Eigen::Vector3d dv = (plus.delta_v - minus.delta_v) / (2 * h);
    const Eigen::Vector3d dq = so3_log((minus.delta_q.inverse() * plus.delta_q).toRotationMatrix()) / (2 * h);
    EXPECT_LT((pre.jacobian.block<3, 1>(kP, col) - dp).norm(), 1e-6) << "axis " << axis;
    EXPECT_LT((pre.jacobian.block<3, 1>(kV, col) - dv).norm(), 1e-5) << "axis " << axis;
    // The rotation block is first order in the per-step rotation (-I dt for -Jr dt), as in VINS.
    EXPECT_LT((pre.jacobian.block<3, 1>(kR, col) - dq).norm(), 3e-5) << "axis " << axis;
  }
}

TEST(ImuPreintegration, FirstOrderCorrectionApproximatesReintegration) {
  const AnalyticImuTrajectory traj;
  const Eigen::Vector3d ba(0.02, 0.01, -0.02), bg(0.001, 0.002, -0.001);
  const Eigen::Vector3d dba(0.01, -0.02, 0.01), dbg(0.002, -0.001, 0.001);
  const ImuPreintegration pre = integrate(traj, 0.5, 0.534, 1e-3, ba, bg);
  ImuPreintegration re = pre;
  re.repropagate(ba + dba, bg + dbg);
  EXPECT_LT((pre.corrected_delta_p(ba + dba, bg + dbg) - re.delta_p).norm(), 1e-7);
  EXPECT_LT((pre.corrected_delta_v(ba + dba, bg + dbg) - re.delta_v).norm(), 1e-6);
  EXPECT_LT(rotation_angle((pre.corrected_delta_q(bg + dbg).inverse() * re.delta_q).toRotationMatrix()), 1e-7);
}

TEST(ImuPreintegration, TrueBiasesGiveZeroResidualWhenPassedAsLinearizationPoint) {
  const AnalyticImuTrajectory traj;
  const Eigen::Vector3d ba(0.1, -0.05, 0.08), bg(0.01, -0.02, 0.015);
  const double t0 = 3.0, t1 = 3.034;
  const ImuPreintegration pre = integrate(traj, t0, t1, 1e-3, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), ba, bg);
  const Vector15d r = pre.evaluate(traj.position(t0), traj.orientation(t0), traj.velocity(t0), ba, bg,
                                   traj.position(t1), traj.orientation(t1), traj.velocity(t1), ba, bg, traj.g_world);
  EXPECT_LT(r.head<9>().norm(), 1e-5);
}

TEST(ImuPreintegration, PredictionIsTheTrueMotionAndZeroesTheResidual) {
  // Biased readings, integrated about other biases: the prediction with the true biases (first-
  // order corrected) lands on the analytic trajectory and gives evaluate() a zero p, q, v residual.
  const AnalyticImuTrajectory traj;
  const Eigen::Vector3d ba(0.05, -0.03, 0.04), bg(0.004, -0.006, 0.005);
  const double t0 = 1.5, t1 = 1.534;
  const ImuPreintegration pre = integrate(traj, t0, t1, 1e-3, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), ba, bg);
  const ImuPreintegration::Prediction next =
      pre.predict(traj.orientation(t0), traj.position(t0), traj.velocity(t0), ba, bg, traj.g_world);
  EXPECT_LT((next.p - traj.position(t1)).norm(), 1e-5);
  EXPECT_LT((next.v - traj.velocity(t1)).norm(), 1e-4);
  EXPECT_LT(rotation_angle((next.q.inverse() * traj.orientation(t1)).toRotationMatrix()), 1e-5);
  const Vector15d r = pre.evaluate(traj.position(t0), traj.orientation(t0), traj.velocity(t0), ba, bg, next.p, next.q,
                                   next.v, ba, bg, traj.g_world);
  EXPECT_LT(r.head<9>().norm(), 1e-12);
}

TEST(ImuPreintegration, CovarianceIsSymmetricPositiveAndGrowsWithTime) {
  const AnalyticImuTrajectory traj;
  const ImuPreintegration short_pre = integrate(traj, 0, 0.02, 1e-3, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  const ImuPreintegration long_pre = integrate(traj, 0, 0.2, 1e-3, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  EXPECT_LT((long_pre.covariance - long_pre.covariance.transpose()).norm(), 1e-15);
  Eigen::SelfAdjointEigenSolver<Matrix15d> eig(long_pre.covariance);
  EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
  EXPECT_GT(long_pre.covariance.trace(), short_pre.covariance.trace());
}

TEST(ImuPreintegration, JacobianAndCovarianceMatchTheDenseFirstOrderPropagation) {
  // The library forms F X block by block; here F and V are the dense 15x15 and 15x18 matrices of
  // VINS-Mono's midpoint propagation, multiplied out in full, over 40 readings with biases.
  const AnalyticImuTrajectory traj;
  const Eigen::Vector3d ba(0.05, -0.02, 0.03), bg(0.004, 0.002, -0.003);
  const ImuNoiseParams noise{0.02, 0.002, 0.002, 4e-5};
  const double t0 = 1.3, dt = 1e-3;
  ImuPreintegration pre(traj.accel(t0), traj.gyro(t0), ba, bg, noise);
  Eigen::Matrix<double, 18, 18> N = Eigen::Matrix<double, 18, 18>::Zero();
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  for (int b = 0; b < 4; ++b) N.block<3, 3>(3 * b, 3 * b) = 2.0 * std::pow(b % 2 == 0 ? noise.acc_n : noise.gyr_n, 2) * I;
  N.block<3, 3>(12, 12) = noise.acc_w * noise.acc_w * I;
  N.block<3, 3>(15, 15) = noise.gyr_w * noise.gyr_w * I;
  Matrix15d J = Matrix15d::Identity(), P = Matrix15d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Eigen::Vector3d acc0 = traj.accel(t0), gyr0 = traj.gyro(t0);
  for (int k = 1; k <= 40; ++k) {
    const Eigen::Vector3d acc1 = traj.accel(t0 + k * dt), gyr1 = traj.gyro(t0 + k * dt);
    pre.push_back(dt, acc1, gyr1);
    const Eigen::Vector3d a0 = acc0 - ba, a1 = acc1 - ba, w = 0.5 * (gyr0 + gyr1) - bg;
    const Eigen::Matrix3d R0 = q.toRotationMatrix();
    q = (q * quat_exp(w * dt)).normalized();
    const Eigen::Matrix3d R1 = q.toRotationMatrix(), Ww = skew(w), A0 = skew(a0), A1 = skew(a1);
    const Eigen::Matrix3d IW = I - Ww * dt;
    Matrix15d F = Matrix15d::Identity();
    F.block<3, 3>(0, 3) = -0.25 * R0 * A0 * dt * dt - 0.25 * R1 * A1 * IW * dt * dt;
    F.block<3, 3>(0, 6) = I * dt;
    F.block<3, 3>(0, 9) = -0.25 * (R0 + R1) * dt * dt;
    F.block<3, 3>(0, 12) = 0.25 * R1 * A1 * dt * dt * dt;
    F.block<3, 3>(3, 3) = IW;
    F.block<3, 3>(3, 12) = -I * dt;
    F.block<3, 3>(6, 3) = -0.5 * R0 * A0 * dt - 0.5 * R1 * A1 * IW * dt;
    F.block<3, 3>(6, 9) = -0.5 * (R0 + R1) * dt;
    F.block<3, 3>(6, 12) = 0.5 * R1 * A1 * dt * dt;
    Eigen::Matrix<double, 15, 18> V = Eigen::Matrix<double, 15, 18>::Zero();
    V.block<3, 3>(0, 0) = 0.25 * R0 * dt * dt;
    V.block<3, 3>(0, 3) = V.block<3, 3>(0, 9) = -0.125 * R1 * A1 * dt * dt * dt;
    V.block<3, 3>(0, 6) = 0.25 * R1 * dt * dt;
    V.block<3, 3>(3, 3) = V.block<3, 3>(3, 9) = 0.5 * I * dt;
    V.block<3, 3>(6, 0) = 0.5 * R0 * dt;
    V.block<3, 3>(6, 3) = V.block<3, 3>(6, 9) = -0.25 * R1 * A1 * dt * dt;
    V.block<3, 3>(6, 6) = 0.5 * R1 * dt;
    V.block<3, 3>(9, 12) = V.block<3, 3>(12, 15) = I * dt;
    J = F * J;
    P = F * P * F.transpose() + V * (N / dt) * V.transpose();
    acc0 = acc1;
    gyr0 = gyr1;
  }
  EXPECT_LT((pre.jacobian - J).norm(), 1e-13 * J.norm());
  EXPECT_LT((pre.covariance - P).norm(), 1e-13 * P.norm());
  EXPECT_GT(P.norm(), 0.0);
}

}  // namespace
}  // namespace es::vio

namespace es::vio {
namespace {

// Readings at 1 kHz of an acceleration linear in time (no turn, zero biases): the interval between
// two off-grid times, its ends interpolated, against the closed forms. The velocity is exact under
// the midpoint rule; its position step v dt + (a + a1 dt / 2) dt^2 / 2 exceeds the exact one by
// a1 dt^3 / 12, summed over the steps (two of 0.7 ms at the ends, 249 of 1 ms between).
TEST(PreintegrateBetween, OffGridIntervalOfALinearAccelerationMatchesTheClosedForm) {
  const Eigen::Vector3d a0(0.3, -1.2, 9.8), a1(2.0, 0.5, -1.0);
  ImuSamples imu;
  for (int k = 0; k <= 1000; ++k) {
    const double t = 1e-3 * k;
    imu.push_back({from_seconds(t), a0 + a1 * t, Eigen::Vector3d::Zero()});
  }
  const double t0 = 0.2003, t1 = 0.4507, T = t1 - t0;
  const ImuPreintegration pre = preintegrate_between(imu, from_seconds(t0), from_seconds(t1), Eigen::Vector3d::Zero(),
                                                     Eigen::Vector3d::Zero(), ImuNoiseParams{});
  EXPECT_NEAR(pre.sum_dt, T, 1e-12);
  EXPECT_EQ(pre.readings().size(), 252u);  // both ends and the 250 readings 0.201 ... 0.450 s
  EXPECT_LT((pre.delta_v - (a0 * T + a1 * (t1 * t1 - t0 * t0) / 2)).norm(), 1e-12);
  // p(t1) = a0 T^2 / 2 + a1 (t1^3 / 6 - t0^2 t1 / 2 + t0^3 / 3), from rest at t0.
  const Eigen::Vector3d p = a0 * T * T / 2 + a1 * (t1 * t1 * t1 / 6 - t0 * t0 * t1 / 2 + t0 * t0 * t0 / 3);
  const double sum_dt3 = 2 * std::pow(0.7e-3, 3) + 249 * std::pow(1e-3, 3);
  EXPECT_LT((pre.delta_p - p - a1 * sum_dt3 / 12).norm(), 1e-12);
  EXPECT_TRUE(pre.delta_q.coeffs().isApprox(Eigen::Quaterniond::Identity().coeffs(), 1e-15));
}

TEST(PreintegrateBetween, AnIntervalTheReadingsDoNotCoverIsACallerError) {
  ImuSamples imu;
  for (int k = 0; k <= 10; ++k) imu.push_back({from_seconds(1e-3 * k), Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero()});
  const Eigen::Vector3d z = Eigen::Vector3d::Zero();
  EXPECT_THROW(preintegrate_between(imu, from_seconds(-1e-4), from_seconds(5e-3), z, z, {}), std::invalid_argument);
  EXPECT_THROW(preintegrate_between(imu, from_seconds(1e-3), from_seconds(10.5e-3), z, z, {}), std::invalid_argument);
  EXPECT_THROW(preintegrate_between(imu, from_seconds(5e-3), from_seconds(5e-3), z, z, {}), std::invalid_argument);
  EXPECT_THROW(preintegrate_between({}, 0, 1, z, z, {}), std::invalid_argument);
  EXPECT_NO_THROW(preintegrate_between(imu, 0, from_seconds(10e-3), z, z, {}));  // the span itself
}

TEST(InterpolateReading, LinearBetweenTheReadingsAndTheFirstWhenTheyCoincide) {
  const ImuSample a{0, Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0.1, 0, 0)};
  const ImuSample b{4'000'000, Eigen::Vector3d(5, 2, -1), Eigen::Vector3d(0.3, 0, 0)};
  const ImuSample m = interpolate_reading(a, b, 1'000'000);
  EXPECT_EQ(m.t, 1'000'000);
  EXPECT_LT((m.acc - Eigen::Vector3d(2, 2, 2)).norm(), 1e-15);
  EXPECT_NEAR(m.gyr.x(), 0.15, 1e-15);
  EXPECT_EQ(interpolate_reading(a, a, 0).acc, a.acc);
}

}  // namespace
}  // namespace es::vio
