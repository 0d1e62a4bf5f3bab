#pragma once
// IMU pre-integration between two frames i and j (Forster et al.; VINS-Mono's layout): midpoint
// integration of the deltas, first-order propagation of their 15x15 Jacobian and covariance, and a
// first-order correction for small bias changes (re-integration when a bias moves far).
//
// Error-state order, used by the Jacobian, the covariance and the IMU factor's residual:
//   [0,3) position  [3,6) rotation  [6,9) velocity  [9,12) accelerometer bias  [12,15) gyro bias
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "es/core/time.hpp"
#include "es/core/types.hpp"

namespace es::vio {

enum StateIndex : int { kP = 0, kR = 3, kV = 6, kBa = 9, kBg = 12 };

using Matrix15d = Eigen::Matrix<double, 15, 15>;
using Vector15d = Eigen::Matrix<double, 15, 1>;

struct ImuNoiseParams {
  double acc_n = 0.1;   ///< accelerometer white noise, m/s^2/sqrt(Hz)
  double gyr_n = 0.05;  ///< gyroscope white noise, rad/s/sqrt(Hz)
  double acc_w = 0.002;  ///< accelerometer bias random walk
  double gyr_w = 4e-5;   ///< gyroscope bias random walk
};

class ImuPreintegration {
 public:
  /// Starts at frame i with the IMU reading there and the bias estimates to linearize about.
  ImuPreintegration(const Eigen::Vector3d& acc0, const Eigen::Vector3d& gyr0, const Eigen::Vector3d& ba,
                    const Eigen::Vector3d& bg, const ImuNoiseParams& noise);

  /// Integrates one more reading, dt seconds after the previous one (midpoint rule).
  void push_back(double dt, const Eigen::Vector3d& acc, const Eigen::Vector3d& gyr);

  /// Integrates all stored readings again about new bias estimates.
  void repropagate(const Eigen::Vector3d& ba, const Eigen::Vector3d& bg);

  /// The 15-dimensional IMU residual between states i and j (world frame, gravity g_world),
  /// bias-corrected to first order: [dp, dtheta, dv, dba, dbg].
  Vector15d evaluate(const Eigen::Vector3d& Pi, const Eigen::Quaterniond& Qi, const Eigen::Vector3d& Vi,
                     const Eigen::Vector3d& Bai, const Eigen::Vector3d& Bgi, const Eigen::Vector3d& Pj,
                     const Eigen::Quaterniond& Qj, const Eigen::Vector3d& Vj, const Eigen::Vector3d& Baj,
                     const Eigen::Vector3d& Bgj, const Eigen::Vector3d& g_world) const;

  /// Deltas corrected to first order for biases (ba, bg) instead of the linearization point.
  Eigen::Vector3d corrected_delta_p(const Eigen::Vector3d& ba, const Eigen::Vector3d& bg) const;
  Eigen::Vector3d corrected_delta_v(const Eigen::Vector3d& ba, const Eigen::Vector3d& bg) const;
  Eigen::Quaterniond corrected_delta_q(const Eigen::Vector3d& bg) const;

  /// The body state at the end of the interval (world frame, gravity g_world) from the state at its
  /// start, with the deltas corrected for the start's biases: where the IMU alone puts it.
  struct Prediction {
    Eigen::Quaterniond q;
    Eigen::Vector3d p, v;
  };
  Prediction predict(const Eigen::Quaterniond& Qi, const Eigen::Vector3d& Pi, const Eigen::Vector3d& Vi,
                     const Eigen::Vector3d& Bai, const Eigen::Vector3d& Bgi, const Eigen::Vector3d& g_world) const;

  double sum_dt = 0;
  Eigen::Vector3d delta_p = Eigen::Vector3d::Zero();
  Eigen::Quaterniond delta_q = Eigen::Quaterniond::Identity();
  Eigen::Vector3d delta_v = Eigen::Vector3d::Zero();
  Eigen::Vector3d linearized_ba, linearized_bg;
  Matrix15d jacobian = Matrix15d::Identity();  ///< d(delta state at j) / d(error state at i), incl. biases
  Matrix15d covariance = Matrix15d::Zero();

  /// Raw readings kept for repropagate(): (dt, acc, gyr), the first with dt = 0.
  struct Reading {
    double dt;
    Eigen::Vector3d acc, gyr;
  };
  const std::vector<Reading>& readings() const { return readings_; }

 private:
  void integrate(double dt, const Eigen::Vector3d& acc1, const Eigen::Vector3d& gyr1);

  ImuNoiseParams noise_;
  Eigen::Vector3d acc0_, gyr0_;  ///< previous reading
  Eigen::Matrix<double, 18, 18> noise_cov_;
  std::vector<Reading> readings_;
};

/// The reading at t, linear between a and b (a.t <= t <= b.t; a itself when they coincide).
ImuSample interpolate_reading(const ImuSample& a, const ImuSample& b, Nanoseconds t);

/// Continues `pre`, which starts at time `t_start`, over the readings of [first, last) strictly
/// between t_start and finish.t (time order), then to `finish`: the window's intervals and the next
/// frame's prediction alike.
template <typename It>
void push_readings(ImuPreintegration& pre, Nanoseconds t_start, It first, It last, const ImuSample& finish) {
  Nanoseconds t_prev = t_start;
  for (; first != last; ++first) {
    if (first->t <= t_prev || first->t >= finish.t) continue;
    pre.push_back(to_seconds(first->t - t_prev), first->acc, first->gyr);
    t_prev = first->t;
  }
  if (finish.t > t_prev) pre.push_back(to_seconds(finish.t - t_prev), finish.acc, finish.gyr);
}

/// The pre-integration of `imu` (time order) from t0 to t1, about the biases (ba, bg): the readings
/// interpolated at both ends and every reading strictly between. std::invalid_argument unless
/// imu.front().t <= t0 < t1 <= imu.back().t.
ImuPreintegration preintegrate_between(const ImuSamples& imu, Nanoseconds t0, Nanoseconds t1,
                                       const Eigen::Vector3d& ba, const Eigen::Vector3d& bg,
                                       const ImuNoiseParams& noise);

}  // namespace es::vio
