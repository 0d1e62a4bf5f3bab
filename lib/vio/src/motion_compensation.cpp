#include "es/vio/motion_compensation.hpp"

#include <algorithm>
#include <cmath>

#include "es/core/so3.hpp"
#include "es/core/time.hpp"

namespace es::vio {

RotationCompensation::RotationCompensation(const PinholeRadtan& camera, const Eigen::Matrix3d& R_body_cam,
                                           const ImuSamples& imu, double td)
    : camera_(camera), R_cam_body_(R_body_cam.transpose()), imu_(imu), td_(from_seconds(td)) {
  bearing_.resize(static_cast<std::size_t>(camera.width) * static_cast<std::size_t>(camera.height));
  for (int y = 0; y < camera.height; ++y)
    for (int x = 0; x < camera.width; ++x)
      bearing_[static_cast<std::size_t>(y) * camera.width + x] = camera.pixel_to_normalized(Eigen::Vector2d(x, y));
}

void RotationCompensation::warp(const Event* begin, const Event* end, Nanoseconds t_ref, Events& out) {
  out.clear();
  if (begin == end) return;
  // IMU time; each reading's rate holds until the next reading (gyro_camera_rotation's model).
  const Nanoseconds first = std::min(begin->t, t_ref) + td_, last = std::max((end - 1)->t, t_ref) + td_;
  if (imu_.empty() || imu_.front().t > first || imu_.back().t < last) {
    out.assign(begin, end);
    return;
  }
  const auto later = [](Nanoseconds t, const ImuSample& s) { return t < s.t; };
  const std::size_t i0 = static_cast<std::size_t>(std::upper_bound(imu_.begin(), imu_.end(), first, later) - imu_.begin()) - 1;
  const std::size_t i1 = static_cast<std::size_t>(std::upper_bound(imu_.begin(), imu_.end(), last, later) - imu_.begin()) - 1;
  const std::size_t n = i1 - i0 + 1;
  R_ref_.resize(n);
  rate_.resize(n);
  for (std::size_t j = 0; j < n; ++j) rate_[j] = R_cam_body_ * imu_[i0 + j].gyr;
  // The reading whose interval holds t_ref, then outwards: R_ref_j = R_ref(t_j), the turn from the
  // camera at reading j's time to the camera at t_ref.
  const Nanoseconds t_ref_imu = t_ref + td_;
  const std::size_t r = static_cast<std::size_t>(std::upper_bound(imu_.begin() + static_cast<long>(i0),
                                                                   imu_.begin() + static_cast<long>(i1) + 1, t_ref_imu, later) -
                                                  imu_.begin()) - 1 - i0;
  R_ref_[r] = so3_exp(rate_[r] * to_seconds(imu_[i0 + r].t - t_ref_imu));
  for (std::size_t j = r + 1; j < n; ++j)
    R_ref_[j] = R_ref_[j - 1] * so3_exp(rate_[j - 1] * to_seconds(imu_[i0 + j].t - imu_[i0 + j - 1].t));
  for (std::size_t j = r; j-- > 0;)
    R_ref_[j] = R_ref_[j + 1] * so3_exp(rate_[j] * -to_seconds(imu_[i0 + j + 1].t - imu_[i0 + j].t));

  out.reserve(static_cast<std::size_t>(end - begin));
  std::size_t j = 0;
  // Events of a slice are scattered over the sensor: the table row of the event kPrefetch ahead
  // is asked for while this one is warped.
  constexpr std::ptrdiff_t kPrefetch = 16;
  for (const Event* e = begin; e != end; ++e) {
    if (end - e > kPrefetch) {
      const Event* ahead = e + kPrefetch;
      __builtin_prefetch(&bearing_[static_cast<std::size_t>(ahead->y) * camera_.width + ahead->x]);
    }
    const Nanoseconds t = e->t + td_;
    while (j + 1 < n && imu_[i0 + j + 1].t <= t) ++j;
    // Within a reading's interval (<= 1 ms, a few mrad) the first-order turn is exact to ~1e-5 rad.
    const Eigen::Vector2d& b = bearing_[static_cast<std::size_t>(e->y) * camera_.width + e->x];
    const Eigen::Vector3d f(b.x(), b.y(), 1.0);
    const Eigen::Vector3d v = R_ref_[j] * (f + to_seconds(t - imu_[i0 + j].t) * rate_[j].cross(f));
    if (v.z() <= 1e-6) continue;
    const Eigen::Vector2d d = camera_.distort(v.head<2>() / v.z());
    const double u = camera_.fx * d.x() + camera_.cx, w = camera_.fy * d.y() + camera_.cy;
    const double x = std::floor(u + 0.5), y = std::floor(w + 0.5);
    if (x < 0 || y < 0 || x >= camera_.width || y >= camera_.height) continue;
    out.push_back({e->t, static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y), e->polarity});
  }
}

}  // namespace es::vio
