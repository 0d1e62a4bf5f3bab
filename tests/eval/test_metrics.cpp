#include <gtest/gtest.h>

#include <cmath>

#include "es/core/so3.hpp"
#include "es/eval/metrics.hpp"

namespace {

es::StampedPose pose(double t, const Eigen::Vector3d& p, const Eigen::Vector3d& rotation_vector = Eigen::Vector3d::Zero()) {
  return {es::from_seconds(t), p, es::quat_exp(rotation_vector)};
}

constexpr double kDeg = M_PI / 180.0;

}  // namespace

TEST(PathLength, RegularPolygonClosedForm) {
  // n chords of a circle of radius r: n * 2 r sin(pi / n).
  const int n = 12;
  const double r = 2.0;
  es::Trajectory t;
  for (int k = 0; k <= n; ++k) {
    const double a = 2 * M_PI * k / n;
    t.push_back(pose(k, {r * std::cos(a), r * std::sin(a), 5.0}));
  }
  EXPECT_NEAR(es::eval::path_length(t), n * 2 * r * std::sin(M_PI / n), 1e-12);
  EXPECT_EQ(es::eval::path_length({}), 0.0);
  EXPECT_EQ(es::eval::path_length({t[0]}), 0.0);
}

TEST(PairError, HandComputedPositionYawAndRotation) {
  es::eval::Alignment identity;
  // Estimate 3-4-0 away and yawed 10 degrees: position 5 m, yaw 10, rotation 10.
  auto e = es::eval::pair_error(pose(0, {3, 4, 0}), pose(0, {0, 0, 0}, {0, 0, 10 * kDeg}), identity);
  EXPECT_NEAR(e.position_m, 5.0, 1e-12);
  EXPECT_NEAR(e.yaw_deg, 10.0, 1e-10);
  EXPECT_NEAR(e.rotation_deg, 10.0, 1e-10);

  // A pure 20 degree roll error: no yaw, rotation 20; negative yaw counts by magnitude.
  e = es::eval::pair_error(pose(0, {0, 0, 0}), pose(0, {0, 0, 0}, {20 * kDeg, 0, 0}), identity);
  EXPECT_NEAR(e.yaw_deg, 0.0, 1e-10);
  EXPECT_NEAR(e.rotation_deg, 20.0, 1e-10);
  e = es::eval::pair_error(pose(0, {0, 0, 0}, {0, 0, 0.5}), pose(0, {0, 0, 0}, {0, 0, 0.5 - 7 * kDeg}), identity);
  EXPECT_NEAR(e.yaw_deg, 7.0, 1e-10);
}

TEST(PairError, ComposesAlignmentOnTheLeft) {
  // Alignment R = Rz(90deg), t = (1,0,0), s = 2: estimate p = (1,0,0) maps to (1,2,0).
  es::eval::Alignment a;
  a.R = es::so3_exp(Eigen::Vector3d(0, 0, M_PI / 2));
  a.t = Eigen::Vector3d(1, 0, 0);
  a.s = 2.0;
  // Ground truth yawed 90 + 5 degrees, estimate unrotated: error R R_est R_gt^T = Rz(-5 deg).
  const auto e = es::eval::pair_error(pose(0, {1, 2, 1}, {0, 0, 95 * kDeg}), pose(0, {1, 0, 0}), a);
  EXPECT_NEAR(e.position_m, 1.0, 1e-12);
  EXPECT_NEAR(e.yaw_deg, 5.0, 1e-10);
}

TEST(RelativeError, ScaleErrorGivesProportionalTranslationError) {
  // Straight line at 1 m steps; the estimate travels 1.1 m per step: error 0.1 m per metre.
  es::Trajectory gt, est;
  for (int k = 0; k <= 10; ++k) {
    gt.push_back(pose(k, {double(k), 0, 0}));
    est.push_back(pose(k, {1.1 * k, 0, 0}));
  }
  const auto s = es::eval::relative_error(gt, est, 1.0, 2.0);
  EXPECT_EQ(s.count, 9);  // starts 0..8 reach 2 m within the 11 poses
  EXPECT_NEAR(s.mean_translation_m, 0.2, 1e-12);
  EXPECT_NEAR(s.median_translation_m, 0.2, 1e-12);
  EXPECT_NEAR(s.mean_translation_pct, 10.0, 1e-10);
  EXPECT_NEAR(s.mean_yaw_deg, 0.0, 1e-12);
  // The alignment's scale is applied to the estimate: 1/1.1 removes the error.
  EXPECT_NEAR(es::eval::relative_error(gt, est, 1 / 1.1, 2.0).mean_translation_m, 0.0, 1e-12);
}

TEST(RelativeError, YawDriftAndRigidInvariance) {
  // The estimate's heading drifts by d per pose; over 3 poses the relative yaw error is 3d. The
  // translation error of pair (i, i+3) is |Rz(-i d) v - v| = 2 |v| sin(i d / 2), v = (3, 0, 0).
  const double d = 0.01;
  es::Trajectory gt, est;
  for (int k = 0; k <= 20; ++k) {
    gt.push_back(pose(k, {double(k), 0, 0}));
    est.push_back(pose(k, {double(k), 0, 0}, {0, 0, k * d}));
  }
  const auto s = es::eval::relative_error(gt, est, 1.0, 3.0);
  ASSERT_EQ(s.count, 18);
  EXPECT_NEAR(s.mean_yaw_deg, 3 * d / kDeg, 1e-9);
  EXPECT_NEAR(s.mean_rotation_deg, 3 * d / kDeg, 1e-9);
  double expected = 0;
  for (int i = 0; i < 18; ++i) expected += 2 * 3.0 * std::sin(i * d / 2);
  EXPECT_NEAR(s.mean_translation_m, expected / 18, 1e-12);
  // The box plots' samples: 3d at every start, and the i-th translation error in start order.
  const auto samples = es::eval::relative_error_samples(gt, est, 1.0, 3.0);
  ASSERT_EQ(samples.yaw_deg.size(), 18u);
  for (int i = 0; i < 18; ++i) {
    EXPECT_NEAR(samples.yaw_deg[i], 3 * d / kDeg, 1e-9);
    EXPECT_NEAR(samples.translation_m[i], 2 * 3.0 * std::sin(i * d / 2), 1e-12);
    EXPECT_NEAR(samples.translation_pct[i], 100.0 * samples.translation_m[i] / 3.0, 1e-10);
  }

  // A rigid motion of the whole estimate changes nothing.
  const Eigen::Quaterniond q = es::quat_exp(Eigen::Vector3d(0.4, -0.2, 1.0));
  es::Trajectory moved = est;
  for (auto& p : moved) {
    p.p = q * p.p + Eigen::Vector3d(5, 6, 7);
    p.q = q * p.q;
  }
  const auto m = es::eval::relative_error(gt, moved, 1.0, 3.0);
  EXPECT_NEAR(m.mean_translation_m, s.mean_translation_m, 1e-12);
  EXPECT_NEAR(m.mean_yaw_deg, s.mean_yaw_deg, 1e-9);
}

TEST(RelativeError, LongerThanTheTrajectoryCountsNothing) {
  es::Trajectory gt = {pose(0, {0, 0, 0}), pose(1, {1, 0, 0})};
  const auto s = es::eval::relative_error(gt, gt, 1.0, 5.0);
  EXPECT_EQ(s.count, 0);
  EXPECT_EQ(s.mean_translation_m, 0.0);
}

TEST(RelativeError, MeanAndMedianOfUnequalErrors) {
  // Consecutive 1 m steps; the estimate's steps are 1.0, 1.1, 1.3, 1.6 m: errors 0, 0.1, 0.3, 0.6.
  const double steps[] = {1.0, 1.1, 1.3, 1.6};
  es::Trajectory gt = {pose(0, {0, 0, 0})}, est = {pose(0, {0, 0, 0})};
  for (int k = 0; k < 4; ++k) {
    gt.push_back(pose(k + 1, {k + 1.0, 0, 0}));
    est.push_back(pose(k + 1, est.back().p + Eigen::Vector3d(steps[k], 0, 0)));
  }
  const auto s = es::eval::relative_error(gt, est, 1.0, 1.0);
  ASSERT_EQ(s.count, 4);
  EXPECT_NEAR(s.mean_translation_m, 0.25, 1e-12);
  EXPECT_NEAR(s.median_translation_m, 0.2, 1e-12);  // the mean of the middle two
  est.pop_back();
  gt.pop_back();
  EXPECT_NEAR(es::eval::relative_error(gt, est, 1.0, 1.0).median_translation_m, 0.1, 1e-12);
}

TEST(RelativeErrorSamples, EverySegmentOfAScaledEstimate) {
  // A straight line of 0.5 m steps and an estimate 4 % too long: every segment of L metres is
  // 0.04 L too long, 4 % of its length, whatever L and wherever it starts.
  es::Trajectory gt, est;
  for (int k = 0; k <= 40; ++k) {
    gt.push_back(pose(k, {0.5 * k, 0, 0}));
    est.push_back(pose(k, {0.52 * k, 0, 0}));
  }
  for (double length : {1.0, 2.5, 10.0}) {
    const auto s = es::eval::relative_error_samples(gt, est, 1.0, length);
    const int steps = static_cast<int>(std::ceil(length / 0.5 - 1e-9));
    ASSERT_EQ(s.translation_pct.size(), static_cast<std::size_t>(41 - steps)) << length;
    for (std::size_t i = 0; i < s.translation_pct.size(); ++i) {
      EXPECT_NEAR(s.translation_m[i], 0.02 * steps, 1e-12);
      EXPECT_NEAR(s.translation_pct[i], 100.0 * 0.02 * steps / length, 1e-10);
      EXPECT_NEAR(s.yaw_deg[i], 0.0, 1e-12);
    }
  }
}

TEST(ErrorsByTime, BinsOfAScaledEstimateUnderNoAlignment) {
  // The truth at 1 m/s along x, poses every 0.1 s from t = 0; the estimate 10 % long and turned 2
  // deg in yaw, scored without alignment: the position error is 0.1 x, so a 2 s bin [a, a + 2)
  // averages 0.1 (a + 0.95); the yaw error is 2 deg everywhere; every displacement of the estimate
  // is 1.1 times the truth's, so each bin's speed ratio is 1.1 (the last bin's too: its pairs up to
  // 9.4 s have a pair 0.5 s later).
  es::Trajectory gt, est;
  std::vector<es::eval::PairError> errors;
  const es::eval::Alignment none;
  for (int k = 0; k < 100; ++k) {
    const double t = 0.1 * k;
    gt.push_back(pose(t, {t, 0, 0}));
    est.push_back(pose(t, {1.1 * t, 0, 0}, {0, 0, 2 * kDeg}));
    errors.push_back(es::eval::pair_error(gt.back(), est.back(), none));
  }
  const auto bins = es::eval::errors_by_time(gt, est, errors, gt.front().t, 2.0);
  ASSERT_EQ(bins.size(), 5u);
  for (std::size_t b = 0; b < bins.size(); ++b) {
    const double a = 2.0 * static_cast<double>(b);
    EXPECT_DOUBLE_EQ(bins[b].start_s, a);
    EXPECT_DOUBLE_EQ(bins[b].end_s, a + 2);
    EXPECT_EQ(bins[b].pairs, 20);
    EXPECT_NEAR(bins[b].mean_position_error_m, 0.1 * (a + 0.95), 1e-9);
    EXPECT_NEAR(bins[b].mean_yaw_error_deg, 2.0, 1e-9);
    EXPECT_NEAR(bins[b].speed_ratio, 1.1, 1e-9);
  }
}

TEST(ErrorsByTime, TheSpeedRatioIgnoresTheEstimatesFrameAndShape) {
  // The truth round a circle of 1 m at 1 rad/s; the estimate the same circle rotated and moved
  // (another world), 0.8 times as large: its chords over 0.5 s are 0.8 of the truth's.
  es::Trajectory gt, est;
  std::vector<es::eval::PairError> errors;
  const Eigen::Matrix3d R = es::so3_exp(Eigen::Vector3d(0.3, -0.2, 1.0));
  for (int k = 0; k < 200; ++k) {
    const double t = 0.05 * k;
    const Eigen::Vector3d p(std::cos(t), std::sin(t), 0);
    gt.push_back(pose(t, p));
    est.push_back(pose(t, 0.8 * (R * p) + Eigen::Vector3d(5, -3, 2)));
    errors.push_back(es::eval::pair_error(gt.back(), est.back(), es::eval::Alignment()));
  }
  for (const auto& b : es::eval::errors_by_time(gt, est, errors, 0, 2.5)) EXPECT_NEAR(b.speed_ratio, 0.8, 1e-9);
}

TEST(ErrorsByTime, BinsWithoutASpeedAndBadArguments) {
  // From the origin 0: two poses in [0, 1) and the next 1.4 s later (past twice the 0.5 s
  // baseline: no speed there), nothing in [1, 2) (left out), a still estimate over [2, 3) while
  // the truth moves (speed 0), and a bin [5, 6) whose estimate is the truth (speed 1).
  es::Trajectory gt, est;
  for (double t : {0.2, 0.6}) gt.push_back(pose(t, {t, 0, 0})), est.push_back(pose(t, {t, 0, 0}));
  for (double t : {2.0, 2.25, 2.5, 2.75}) gt.push_back(pose(t, {t, 0, 0})), est.push_back(pose(t, {1, 1, 1}));
  for (int k = 0; k < 10; ++k) gt.push_back(pose(5 + 0.1 * k, {0, 5 + 0.1 * k, 0}));
  for (int k = 0; k < 10; ++k) est.push_back(pose(5 + 0.1 * k, {0, 5 + 0.1 * k, 0}));
  std::vector<es::eval::PairError> errors;
  for (std::size_t k = 0; k < gt.size(); ++k) errors.push_back(es::eval::pair_error(gt[k], est[k], es::eval::Alignment()));
  const auto bins = es::eval::errors_by_time(gt, est, errors, 0, 1.0);
  ASSERT_EQ(bins.size(), 3u);
  EXPECT_DOUBLE_EQ(bins[0].start_s, 0);
  EXPECT_EQ(bins[0].pairs, 2);
  EXPECT_EQ(bins[0].speed_ratio, 0);
  EXPECT_DOUBLE_EQ(bins[1].start_s, 2);
  EXPECT_EQ(bins[1].pairs, 4);
  EXPECT_EQ(bins[1].speed_ratio, 0);
  EXPECT_DOUBLE_EQ(bins[2].start_s, 5);
  EXPECT_NEAR(bins[2].speed_ratio, 1, 1e-12);
  EXPECT_THROW(es::eval::errors_by_time(gt, est, errors, 0, 0), std::invalid_argument);
  EXPECT_THROW(es::eval::errors_by_time(gt, est, errors, 0, 1.0, 0), std::invalid_argument);
  errors.pop_back();
  EXPECT_THROW(es::eval::errors_by_time(gt, est, errors, 0, 1.0), std::invalid_argument);
}
