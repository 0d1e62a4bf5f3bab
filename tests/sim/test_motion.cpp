#include <gtest/gtest.h>

#include "es/core/so3.hpp"
#include "es/sim/motion.hpp"

namespace {

es::sim::Motion analytic(bool six_dof) {
  es::sim::AnalyticMotionSettings s;
  s.six_dof = six_dof;
  const Eigen::Vector3d p(0.1, -0.2, 1.0);
  return es::sim::make_analytic_motion(es::sim::look_at_rotation(p, Eigen::Vector3d(0, 1.5, 0)), p, s);
}

}  // namespace

TEST(Motion, AnalyticDerivativesMatchNumericDifferentiation) {
  const auto motion = analytic(true);
  const double h = 1e-5;
  for (double t : {0.0, 0.7, 3.1, 17.0, 44.4}) {
    const auto s = motion.state(t), a = motion.state(t - h), b = motion.state(t + h);
    EXPECT_LT((s.v - (b.p - a.p) / (2 * h)).norm(), 1e-7);
    EXPECT_LT((s.a - (b.v - a.v) / (2 * h)).norm(), 1e-5);
    EXPECT_LT((s.dR - (b.R - a.R) / (2 * h)).norm(), 1e-7);
    EXPECT_LT((s.ddR - (b.dR - a.dR) / (2 * h)).norm(), 1e-5);
    EXPECT_LT((s.R.transpose() * s.R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  }
}

TEST(Motion, StartsAtTheBasePoseAlreadyMovingAndSpeedsUp) {
  const auto motion = analytic(true);
  const auto s0 = motion.state(0);
  EXPECT_LT((s0.p - Eigen::Vector3d(0.1, -0.2, 1.0)).norm(), 1e-12);
  EXPECT_GT(s0.v.norm() + s0.omega_cam().norm(), 0.05);
  double early = 0, late = 0;
  for (double t = 0; t < 5; t += 0.01) early += motion.state(t).v.norm();
  for (double t = 50; t < 55; t += 0.01) late += motion.state(t).v.norm();
  EXPECT_GT(late, 2 * early);
}

TEST(Motion, TranslationProfileRotatesLittle) {
  const auto motion = analytic(false);
  const Eigen::Matrix3d R0 = motion.state(0).R;
  for (double t = 0; t < 30; t += 0.1) EXPECT_LT(es::rotation_angle(R0.transpose() * motion.state(t).R), 0.05);
}

TEST(Motion, ReplayReproducesARecordedTrajectory) {
  // Record an analytic motion as a 200 Hz trajectory with a clock offset, replay it, compare.
  const auto truth = analytic(true);
  es::Trajectory recorded;
  const es::Nanoseconds clock = 1468941032275531769LL;
  for (int k = 0; k <= 2000; ++k) {
    es::StampedPose pose = truth.pose(k * 5'000'000LL);
    pose.t += clock;
    recorded.push_back(pose);
  }
  const Eigen::Matrix3d R_base = es::sim::look_at_rotation(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 1, 0));
  const auto replay = es::sim::make_replay_motion(recorded, "recorded", R_base, Eigen::Vector3d::Zero(), 0.02, 1e-9);
  // The replay is the recording moved by a yaw and a translation: relative motion is kept.
  const auto r0 = replay.state(0), t0 = truth.state(0);
  for (double t = 0.5; t < 9.5; t += 0.45) {
    const auto r = replay.state(t), s = truth.state(t);
    EXPECT_NEAR((r.p - r0.p).norm(), (s.p - t0.p).norm(), 1e-4);
    EXPECT_NEAR(es::rotation_angle(r0.R.transpose() * r.R), es::rotation_angle(t0.R.transpose() * s.R), 1e-4);
    EXPECT_NEAR(r.a.norm(), s.a.norm(), 0.05);
    EXPECT_NEAR(r.omega_cam().norm(), s.omega_cam().norm(), 1e-2);
    EXPECT_NEAR(r.R(2, 2), s.R(2, 2), 1e-4);  // gravity direction kept: the yaw is about world z
  }
}
