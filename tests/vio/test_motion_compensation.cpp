// The gyroscope's rotation compensation of event slices, against rays turned in closed form: a
// body rate that steps from zero to a constant at a known IMU time, so the camera's turn between
// any two times is one or two exponentials, computed here without the compensator's integration.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "es/core/so3.hpp"
#include "es/core/time.hpp"
#include "es/vio/motion_compensation.hpp"
#include "synthetic_scene.hpp"

namespace es::vio {
namespace {

constexpr double kStepImuTime = 0.100;  // s: the body turns at w_body from here on
const Eigen::Vector3d kBodyRate(0.5, -4.0, 1.0);  // rad/s

ImuSamples stepped_gyro(double t_end) {
  ImuSamples imu;
  for (int i = 0; i * 1e-3 <= t_end + 1e-12; ++i) {
    const double t = i * 1e-3;
    imu.push_back({from_seconds(t), Eigen::Vector3d(0, 0, 9.81), t >= kStepImuTime - 1e-12 ? kBodyRate : Eigen::Vector3d::Zero()});
  }
  return imu;
}

/// The body's turn R_body(a)_body(b) between IMU times a and b, in closed form.
Eigen::Matrix3d body_turn(double a, double b) {
  const auto turned = [](double t) { return std::max(0.0, t - kStepImuTime); };  // seconds of turning by t
  return so3_exp(kBodyRate * (turned(b) - turned(a)));
}

struct Probe {
  Event event;
  Eigen::Vector2d at_ref;  ///< where the event's ray falls at the reference time
};

/// Rays seen at camera time t_ref, each also seen at several other camera times as events (rounded
/// pixels), with where each ray falls at t_ref.
std::vector<Probe> probes(const PinholeRadtan& camera, const Eigen::Matrix3d& R_bc, double td, double t_ref) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(20, 220), v(15, 165);
  std::vector<Probe> out;
  for (int r = 0; r < 300; ++r) {
    const Eigen::Vector2d pixel(u(rng), v(rng));
    const Eigen::Vector3d ray_ref = camera.pixel_to_normalized(pixel).homogeneous();
    for (double dt = -0.040; dt <= 0.0401; dt += 0.008) {
      const double t = t_ref + dt;
      // R_cam(ref)_cam(t) = R_cb R_body(ref)_body(t) R_bc; the ray in the camera at t.
      const Eigen::Matrix3d R_ref_t = R_bc.transpose() * body_turn(t_ref + td, t + td) * R_bc;
      const Eigen::Vector3d ray_t = R_ref_t.transpose() * ray_ref;
      if (ray_t.z() <= 0) continue;
      const Eigen::Vector2d seen = camera.project(ray_t);
      const double x = std::floor(seen.x() + 0.5), y = std::floor(seen.y() + 0.5);
      if (x < 0 || y < 0 || x >= camera.width || y >= camera.height) continue;
      out.push_back({{from_seconds(t), static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y), 1}, pixel});
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const Probe& a, const Probe& b) { return a.event.t < b.event.t; });
  return out;
}

/// Median and maximum distance of each event of `events` (one per probe, in order) from its probe's place at t_ref.
std::pair<double, double> spread(const std::vector<Probe>& p, const Events& events) {
  std::vector<double> d;
  for (std::size_t i = 0; i < events.size(); ++i)
    d.push_back((Eigen::Vector2d(events[i].x, events[i].y) - p[i].at_ref).norm());
  std::sort(d.begin(), d.end());
  return {d[d.size() / 2], d.back()};
}

TEST(RotationCompensation, MovesEachEventToWhereItsRayFallsAtTheReferenceTime) {
  const PinholeRadtan camera = testing::davis240c_camera();
  const Eigen::Matrix3d R_bc = testing::davis240c_body_T_cam().topLeftCorner<3, 3>();
  const double td = 0.0025, t_ref = 0.095;  // IMU time 0.0975, just before the step
  const ImuSamples imu = stepped_gyro(0.3);
  const std::vector<Probe> p = probes(camera, R_bc, td, t_ref);
  Events events;
  for (const Probe& q : p) events.push_back(q.event);
  ASSERT_GT(events.size(), 1500u);

  EXPECT_GT(spread(p, events).second, 25.0) << "the turn smears the rays (up to 38 ms at 4 rad/s)";

  // Only events that stay on the sensor come back; here every probe's place at t_ref is inside it.
  RotationCompensation compensation(camera, R_bc, imu, td);
  Events warped;
  compensation.warp(events.data(), events.data() + events.size(), from_seconds(t_ref), warped);
  ASSERT_EQ(warped.size(), events.size());
  const auto [median, max] = spread(p, warped);
  // Rounded twice (the event's pixel, then the warped one): each rounding is at most 0.71 px.
  EXPECT_LT(median, 0.6);
  EXPECT_LT(max, 1.6);
  for (std::size_t i = 0; i < warped.size(); ++i) {
    EXPECT_EQ(warped[i].t, events[i].t);
    EXPECT_EQ(warped[i].polarity, events[i].polarity);
  }

  // Without the camera-IMU offset the turn seems to start 2.5 ms later: ~2 px off for the events
  // well after the step (camera time 0.11 s on), which the offset puts right.
  RotationCompensation no_offset(camera, R_bc, imu, 0.0);
  for (RotationCompensation* c : {&compensation, &no_offset}) {
    c->warp(events.data(), events.data() + events.size(), from_seconds(t_ref), warped);
    std::vector<Probe> late_probes;
    Events late;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p[i].event.t >= from_seconds(0.11)) late_probes.push_back(p[i]), late.push_back(warped[i]);
    ASSERT_GT(late.size(), 300u);
    if (c == &compensation) {
      Events raw;
      for (const Probe& q : late_probes) raw.push_back(q.event);
      EXPECT_GT(spread(late_probes, raw).first, 8.0);
      EXPECT_LT(spread(late_probes, late).first, 0.6);
    } else {
      EXPECT_GT(spread(late_probes, late).first, 1.3);
    }
  }
}

TEST(RotationCompensation, CopiesASliceTheGyroscopeDoesNotCoverAndDropsWhatLeavesTheSensor) {
  const PinholeRadtan camera = testing::davis240c_camera();
  const Eigen::Matrix3d R_bc = testing::davis240c_body_T_cam().topLeftCorner<3, 3>();
  const ImuSamples imu = stepped_gyro(0.3);
  RotationCompensation compensation(camera, R_bc, imu, 0.0);
  const Events late = {{from_seconds(0.29), 10, 10, 0}, {from_seconds(0.31), 20, 20, 1}};  // past the last reading
  Events out;
  compensation.warp(late.data(), late.data() + late.size(), from_seconds(0.30), out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1].x, 20);

  // 60 ms at 4 rad/s turns the view by ~48 px: an event at the edge it turns towards leaves.
  Events edge;
  for (int y = 0; y < camera.height; y += 10)
    for (int x : {0, 1, 2, camera.width - 3, camera.width - 2, camera.width - 1})
      edge.push_back({from_seconds(0.14), static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y), 1});
  compensation.warp(edge.data(), edge.data() + edge.size(), from_seconds(0.2), out);
  EXPECT_LT(out.size(), edge.size());
  EXPECT_GT(out.size(), 0u);
  for (const Event& e : out) EXPECT_TRUE(e.x < camera.width && e.y < camera.height);

  // The same slice twice: the same events.
  Events again;
  compensation.warp(edge.data(), edge.data() + edge.size(), from_seconds(0.2), again);
  ASSERT_EQ(again.size(), out.size());
  for (std::size_t i = 0; i < out.size(); ++i) EXPECT_TRUE(again[i].x == out[i].x && again[i].y == out[i].y);
}

}  // namespace
}  // namespace es::vio
