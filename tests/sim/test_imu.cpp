#include <gtest/gtest.h>

#include "es/core/so3.hpp"
#include "es/io/catalog.hpp"
#include "es/sim/imu.hpp"

namespace {

struct Fixture {
  es::sim::Motion motion;
  Eigen::Matrix4d body_T_cam;
};

Fixture make() {
  es::sim::AnalyticMotionSettings s;
  s.f_start_hz = 0.5;  // brisker than the twins, to make the test demanding
  const Eigen::Vector3d p(0, 0, 1.1);
  return {es::sim::make_analytic_motion(es::sim::look_at_rotation(p, Eigen::Vector3d(0, 1.5, 0.1)), p, s),
          es::io::Catalog::load_default().sensor("DAVIS240C").body_T_cam};
}

}  // namespace

TEST(Imu, IntegratingNoiseFreeMeasurementsFollowsTheGroundTruth) {
  const Fixture f = make();
  es::sim::ImuSettings settings;
  settings.noise = false;
  std::mt19937_64 rng(1);
  const es::ImuSamples imu = es::sim::simulate_imu(f.motion, f.body_T_cam, settings, 5'000'000'000LL, rng);
  ASSERT_EQ(imu.size(), 5001u);
  // Ground truth is the camera pose; the body is camera * inverse(body_T_cam).
  const Eigen::Isometry3d body_T_cam(f.body_T_cam);
  auto truth_body = [&](es::Nanoseconds t) {
    const es::StampedPose cam = f.motion.pose(t);
    Eigen::Isometry3d world_T_cam = Eigen::Isometry3d::Identity();
    world_T_cam.linear() = cam.q.toRotationMatrix();
    world_T_cam.translation() = cam.p;
    return world_T_cam * body_T_cam.inverse();
  };
  const Eigen::Isometry3d start = truth_body(0);
  Eigen::Matrix3d R = start.linear();
  Eigen::Vector3d p = start.translation();
  // Initial velocity of the body by differentiating the ground truth numerically.
  const double h = 1e-4;
  Eigen::Vector3d v = (truth_body(static_cast<es::Nanoseconds>(h * 1e9)).translation() -
                       truth_body(-static_cast<es::Nanoseconds>(h * 1e9)).translation()) / (2 * h);
  const Eigen::Vector3d g(0, 0, -settings.g_norm);
  for (std::size_t k = 0; k + 1 < imu.size(); ++k) {
    const double dt = es::to_seconds(imu[k + 1].t - imu[k].t);
    const Eigen::Matrix3d R_next = R * es::so3_exp(0.5 * (imu[k].gyr + imu[k + 1].gyr) * dt);
    const Eigen::Vector3d a0 = R * imu[k].acc + g, a1 = R_next * imu[k + 1].acc + g;
    p += v * dt + (2 * a0 + a1) / 6 * dt * dt;
    v += 0.5 * (a0 + a1) * dt;
    R = R_next;
    if ((k + 1) % 500 == 0) {
      const Eigen::Isometry3d truth = truth_body(imu[k + 1].t);
      EXPECT_LT((p - truth.translation()).norm(), 0.01) << "t = " << es::to_seconds(imu[k + 1].t);
      EXPECT_LT(es::rotation_angle(truth.linear().transpose() * R), 1e-3);
    }
  }
}

TEST(Imu, TimeOffsetShiftsTheMeasurements) {
  const Fixture f = make();
  es::sim::ImuSettings settings;
  settings.noise = false;
  settings.time_offset_s = 0.003;
  std::mt19937_64 rng(1);
  const es::ImuSamples shifted = es::sim::simulate_imu(f.motion, f.body_T_cam, settings, 1'000'000'000LL, rng);
  // t_imu = t_cam + offset: the sample stamped 0.503 s measures the motion at camera time 0.5 s.
  Eigen::Vector3d acc, gyr;
  es::sim::ideal_imu(es::sim::body_state(f.motion.state(0.5), f.body_T_cam), settings.g_norm, acc, gyr);
  const auto& s = shifted[503];
  EXPECT_EQ(s.t, 503'000'000LL);
  EXPECT_LT((s.acc - acc).norm(), 1e-9);
  EXPECT_LT((s.gyr - gyr).norm(), 1e-9);
}

TEST(Imu, NoiseHasTheConfiguredDensity) {
  const Fixture f = make();
  es::sim::ImuSettings noisy, exact;
  exact.noise = false;
  noisy.acc_w = noisy.gyr_w = 0;  // white noise only
  std::mt19937_64 rng_a(4), rng_b(4);
  const auto a = es::sim::simulate_imu(f.motion, f.body_T_cam, noisy, 20'000'000'000LL, rng_a);
  const auto b = es::sim::simulate_imu(f.motion, f.body_T_cam, exact, 20'000'000'000LL, rng_b);
  double acc2 = 0, gyr2 = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    acc2 += (a[k].acc - b[k].acc).squaredNorm();
    gyr2 += (a[k].gyr - b[k].gyr).squaredNorm();
  }
  const double n = 3.0 * static_cast<double>(a.size());
  EXPECT_NEAR(std::sqrt(acc2 / n), noisy.acc_n * std::sqrt(noisy.rate_hz), 0.02 * noisy.acc_n * std::sqrt(noisy.rate_hz));
  EXPECT_NEAR(std::sqrt(gyr2 / n), noisy.gyr_n * std::sqrt(noisy.rate_hz), 0.02 * noisy.gyr_n * std::sqrt(noisy.rate_hz));
}

TEST(Imu, BiasesWalkWithTheConfiguredDensity) {
  // White noise off: a noisy run minus an exact one is the bias walk, whose steps have the
  // standard deviation w * sqrt(dt); sample sd within 5 standard errors (sd / sqrt(2 n)).
  const Fixture f = make();
  es::sim::ImuSettings walking, exact;
  exact.noise = false;
  walking.acc_n = walking.gyr_n = 0;
  walking.acc_w = 0.002;
  walking.gyr_w = 4e-5;
  std::mt19937_64 rng_a(8), rng_b(8);
  const auto a = es::sim::simulate_imu(f.motion, f.body_T_cam, walking, 10'000'000'000LL, rng_a);
  const auto b = es::sim::simulate_imu(f.motion, f.body_T_cam, exact, 10'000'000'000LL, rng_b);
  double acc2 = 0, gyr2 = 0;
  for (std::size_t k = 0; k + 1 < a.size(); ++k) {
    acc2 += ((a[k + 1].acc - b[k + 1].acc) - (a[k].acc - b[k].acc)).squaredNorm();
    gyr2 += ((a[k + 1].gyr - b[k + 1].gyr) - (a[k].gyr - b[k].gyr)).squaredNorm();
  }
  const double n = 3.0 * static_cast<double>(a.size() - 1), dt = 1.0 / walking.rate_hz;
  const double acc_sd = walking.acc_w * std::sqrt(dt), gyr_sd = walking.gyr_w * std::sqrt(dt);
  EXPECT_NEAR(std::sqrt(acc2 / n), acc_sd, 5 * acc_sd / std::sqrt(2 * n));
  EXPECT_NEAR(std::sqrt(gyr2 / n), gyr_sd, 5 * gyr_sd / std::sqrt(2 * n));
}
