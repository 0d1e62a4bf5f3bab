// The synthetic scene against independent computations: numeric derivatives of its trajectory,
// dense integration of its IMU, re-projection of its landmarks, and sequences.yaml.
#include <gtest/gtest.h>

#include "es/core/so3.hpp"
#include "synthetic_scene.hpp"

namespace es::vio::testing {
namespace {

constexpr Nanoseconds kMs = 1'000'000;

TEST(SyntheticScene, VelocityAccelerationAndRateMatchNumericDerivatives) {
  const SyntheticScene scene;
  const double h = 1e-4;
  const Nanoseconds hn = from_seconds(h);
  for (double s : {0.3, 1.1, 2.7, 3.9}) {
    const Nanoseconds t = scene.options().start_ns + from_seconds(s);
    const BodyState b = scene.body_state(t);
    const BodyState bm = scene.body_state(t - hn), bp = scene.body_state(t + hn);
    EXPECT_LT((b.v - (bp.p - bm.p) / (2 * h)).norm(), 1e-6);
    EXPECT_LT((b.a - (bp.v - bm.v) / (2 * h)).norm(), 1e-5);
    // Angular rate in the body frame from the rotation itself: R(t+h) = R(t) exp(omega h).
    const Eigen::Vector3d omega = so3_log(bm.R.transpose() * bp.R) / (2 * h);
    EXPECT_LT((b.omega_body - omega).norm(), 1e-6);
    EXPECT_LT((b.R_dot - (bp.R - bm.R) / (2 * h)).norm(), 1e-6);

    const CameraState c = scene.camera_state(t);
    const CameraState cm = scene.camera_state(t - hn), cp = scene.camera_state(t + hn);
    EXPECT_LT((c.v - (cp.p - cm.p) / (2 * h)).norm(), 1e-6);
    const Eigen::Vector3d omega_cam =
        so3_log(cm.q.toRotationMatrix().transpose() * cp.q.toRotationMatrix()) / (2 * h);
    EXPECT_LT((c.omega_cam - omega_cam).norm(), 1e-6);
  }
}

TEST(SyntheticScene, ExcitationIsRich) {
  const SyntheticScene scene;
  double max_a = 0, max_w = 0;
  for (const ImuSample& s : scene.imu()) {
    const BodyState b = scene.body_state(s.t);
    max_a = std::max(max_a, b.a.norm());
    max_w = std::max(max_w, b.omega_body.norm());
  }
  EXPECT_GT(max_a, 1.0);
  EXPECT_GT(max_w, 0.3);
}

TEST(SyntheticScene, CameraIsBodyThroughBodyTCam) {
  const SyntheticScene scene;
  const Nanoseconds t = scene.options().start_ns + 1234 * kMs;
  const StampedPose b = scene.body_pose(t), c = scene.camera_pose(t);
  Eigen::Matrix4d world_T_body = Eigen::Matrix4d::Identity(), world_T_cam = Eigen::Matrix4d::Identity();
  world_T_body.topLeftCorner<3, 3>() = b.q.toRotationMatrix();
  world_T_body.topRightCorner<3, 1>() = b.p;
  world_T_cam.topLeftCorner<3, 3>() = c.q.toRotationMatrix();
  world_T_cam.topRightCorner<3, 1>() = c.p;
  EXPECT_LT((world_T_body - world_T_cam * scene.body_T_cam().inverse()).norm(), 1e-12);
}

// Midpoint integration of the exact readings over two seconds lands on the analytic state.
TEST(SyntheticScene, ExactImuIntegratesToTheTrajectory) {
  const SyntheticScene scene;
  const ImuSamples& imu = scene.imu();
  const std::size_t first = 500, last = 2500;
  BodyState s = scene.body_state(imu[first].t);
  Eigen::Vector3d p = s.p, v = s.v;
  Eigen::Matrix3d R = s.R;
  for (std::size_t i = first + 1; i <= last; ++i) {
    const double dt = to_seconds(imu[i].t - imu[i - 1].t);
    const Eigen::Matrix3d R_next = R * so3_exp(0.5 * (imu[i - 1].gyr + imu[i].gyr) * dt);
    const Eigen::Vector3d a = 0.5 * (R * imu[i - 1].acc + R_next * imu[i].acc) + scene.gravity();
    p += v * dt + 0.5 * a * dt * dt;
    v += a * dt;
    R = R_next;
  }
  const BodyState e = scene.body_state(imu[last].t);
  EXPECT_LT(rotation_angle(R.transpose() * e.R), 1e-5);
  EXPECT_LT((v - e.v).norm(), 1e-3);
  EXPECT_LT((p - e.p).norm(), 1e-3);
}

TEST(SyntheticScene, NoiseAndBiasesAreSeededAndReported) {
  SceneOptions o;
  o.with_davis_imu_noise();
  o.acc_bias = Eigen::Vector3d(0.1, -0.2, 0.05);
  o.gyr_bias = Eigen::Vector3d(0.01, 0.02, -0.015);
  const SyntheticScene a(o), b(o);
  ASSERT_EQ(a.imu().size(), b.imu().size());
  for (std::size_t i = 0; i < a.imu().size(); ++i) {
    EXPECT_EQ(a.imu()[i].acc, b.imu()[i].acc);
    EXPECT_EQ(a.imu()[i].gyr, b.imu()[i].gyr);
  }
  EXPECT_EQ(a.acc_bias(a.imu().front().t), o.acc_bias);
  // The mean error of the readings is the bias (white noise averages out over 4000 samples).
  Eigen::Vector3d mean_acc_err = Eigen::Vector3d::Zero(), mean_gyr_err = Eigen::Vector3d::Zero();
  for (const ImuSample& s : a.imu()) {
    const ImuSample ideal = a.ideal_imu(s.t);
    mean_acc_err += s.acc - ideal.acc - a.acc_bias(s.t);
    mean_gyr_err += s.gyr - ideal.gyr - a.gyr_bias(s.t);
  }
  const double n = static_cast<double>(a.imu().size());
  // Discrete std is density * sqrt(1000 Hz): 3.2 m/s^2 and 1.6 rad/s; the mean's std is /sqrt(n).
  EXPECT_LT((mean_acc_err / n).norm(), 5 * 0.1 * std::sqrt(1000.0 / n) * std::sqrt(3.0));
  EXPECT_LT((mean_gyr_err / n).norm(), 5 * 0.05 * std::sqrt(1000.0 / n) * std::sqrt(3.0));
  // The random walk moves the bias, by about acc_w * sqrt(4 s).
  EXPECT_NE(a.acc_bias(a.imu().back().t), o.acc_bias);
  EXPECT_LT((a.acc_bias(a.imu().back().t) - o.acc_bias).norm(), 5 * 0.002 * 2 * std::sqrt(3.0));
}

TEST(SyntheticScene, FeaturesAreConsistentProjections) {
  const SyntheticScene scene;
  const PinholeRadtan& cam = scene.camera();
  ASSERT_EQ(scene.frames().size(), 121u);  // 4 s at 30 Hz, both ends
  std::size_t total = 0;
  for (std::size_t k = 0; k < scene.frames().size(); ++k) {
    const FeatureFrame& f = scene.frames()[k];
    EXPECT_EQ(f.t, scene.options().start_ns + std::llround(k * 1e9 / 30));
    EXPECT_GE(f.features.size(), 60u) << "frame " << k;
    total += f.features.size();
    const StampedPose c = scene.camera_pose(f.t);
    const Eigen::Matrix3d R_cw = c.q.toRotationMatrix().transpose();
    const std::vector<FeatureFrame>& frames = scene.frames();
    for (std::size_t i = 0; i < f.features.size(); ++i) {
      const FeatureObservation& o = f.features[i];
      if (i > 0) {
        EXPECT_LT(f.features[i - 1].id, o.id);
      }
      const Eigen::Vector3d P = R_cw * (scene.landmarks()[o.id] - c.p);
      EXPECT_GT(P.z(), 0);
      EXPECT_LT((o.point - P / P.z()).norm(), 1e-12);
      EXPECT_LT((cam.pixel_to_normalized(o.pixel) - o.point.head<2>()).norm(), 1e-9);
      EXPECT_TRUE(cam.in_image(o.pixel));
      // Track length counts the consecutive frames before this one that saw the landmark.
      int expected_length = 1;
      for (std::size_t back = k; back-- > 0;) {
        const auto& prev = frames[back].features;
        const bool seen = std::binary_search(prev.begin(), prev.end(), o,
                                             [](const FeatureObservation& a, const FeatureObservation& b) {
                                               return a.id < b.id;
                                             });
        if (!seen) break;
        ++expected_length;
      }
      EXPECT_EQ(o.track_length, expected_length);
    }
  }
  EXPECT_GT(total / scene.frames().size(), 100u);
}

TEST(SyntheticScene, FeatureVelocityIsTheDerivativeOfTheNormalizedPoint) {
  const SyntheticScene scene;
  const FeatureFrame& f = scene.frames()[40];
  const Nanoseconds hn = from_seconds(1e-4);
  auto normalized = [&](int id, Nanoseconds t) {
    const StampedPose c = scene.camera_pose(t);
    const Eigen::Vector3d P = c.q.conjugate() * (scene.landmarks()[id] - c.p);
    return Eigen::Vector2d(P.x() / P.z(), P.y() / P.z());
  };
  ASSERT_FALSE(f.features.empty());
  for (const FeatureObservation& o : f.features) {
    const Eigen::Vector2d numeric = (normalized(o.id, f.t + hn) - normalized(o.id, f.t - hn)) / 2e-4;
    EXPECT_LT((o.velocity - numeric).norm(), 1e-5);
  }
}

TEST(SyntheticScene, TimeOffsetShiftsWhatFramesShow) {
  SceneOptions o;
  o.td_s = 0.005;
  const SyntheticScene scene(o);
  const FeatureFrame& f = scene.frames()[10];
  const StampedPose c = scene.camera_pose(scene.exposure_time(10));
  for (const FeatureObservation& obs : f.features) {
    const Eigen::Vector3d P = c.q.conjugate() * (scene.landmarks()[obs.id] - c.p);
    EXPECT_LT((obs.point - P / P.z()).norm(), 1e-12);
  }
}

TEST(SyntheticScene, PixelNoiseKeepsPointsAndPixelsConsistent) {
  SceneOptions o;
  o.pixel_noise_px = 0.5;
  const SyntheticScene noisy(o), clean;
  const FeatureFrame& f = noisy.frames()[5];
  const FeatureFrame& g = clean.frames()[5];
  ASSERT_EQ(f.features.size(), g.features.size());
  double sum_sq = 0;
  for (std::size_t i = 0; i < f.features.size(); ++i) {
    EXPECT_LT((noisy.camera().pixel_to_normalized(f.features[i].pixel) - f.features[i].point.head<2>()).norm(), 1e-9);
    sum_sq += (f.features[i].pixel - g.features[i].pixel).squaredNorm();
  }
  const double rms_per_axis = std::sqrt(sum_sq / (2.0 * f.features.size()));
  EXPECT_NEAR(rms_per_axis, 0.5, 0.15);
}

TEST(SyntheticScene, BodyTCamIsTheCatalogsMadeOrthonormal) {
  const Eigen::Matrix4d T = davis240c_body_T_cam();
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-14);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
  EXPECT_LT((T - davis240c().body_T_cam).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_EQ(T.row(3), Eigen::RowVector4d(0, 0, 0, 1));
  EXPECT_GT(davis240c_camera().fx, 0);
}

TEST(SyntheticScene, ConstantVelocityHasNoAcceleration) {
  SceneOptions o;
  o.position_amplitude_m = 0;
  o.rotation_amplitude_rad = 0;
  o.linear_velocity = Eigen::Vector3d(0, 0.5, 0.1);
  const SyntheticScene scene(o);
  for (const ImuSample& s : scene.imu()) {
    EXPECT_LT((scene.body_state(s.t).R * s.acc - Eigen::Vector3d(0, 0, o.g_norm)).norm(), 1e-12);
    EXPECT_LT(s.gyr.norm(), 1e-12);
  }
  for (const FeatureFrame& f : scene.frames()) EXPECT_GE(f.features.size(), 60u);
}

TEST(SyntheticScene, IntervalReadingsAreInterpolatedAtTheEnds) {
  const SyntheticScene scene;
  const Nanoseconds t0 = scene.frames()[4].t, t1 = scene.frames()[5].t;
  const ImuSamples imu = scene.imu_for_interval(t0, t1);
  ASSERT_GE(imu.size(), 3u);
  EXPECT_EQ(imu.front().t, t0);
  EXPECT_EQ(imu.back().t, t1);
  for (std::size_t i = 1; i < imu.size(); ++i) EXPECT_LT(imu[i - 1].t, imu[i].t);
  // Linear interpolation over 1 ms of a smooth signal: close to the exact reading there.
  for (const ImuSample* s : {&imu.front(), &imu.back()}) {
    const ImuSample ideal = scene.ideal_imu(s->t);
    EXPECT_LT((s->acc - ideal.acc).norm(), 1e-3);
    EXPECT_LT((s->gyr - ideal.gyr).norm(), 1e-4);
  }
}

}  // namespace
}  // namespace es::vio::testing
