#include "es/vio/imu_preintegration.hpp"

#include "es/core/so3.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>

namespace es::vio {

namespace {
const Eigen::Matrix3d kI3 = Eigen::Matrix3d::Identity();
}

ImuPreintegration::ImuPreintegration(const Eigen::Vector3d& acc0, const Eigen::Vector3d& gyr0,
                                     const Eigen::Vector3d& ba, const Eigen::Vector3d& bg,
                                     const ImuNoiseParams& noise)
    : linearized_ba(ba), linearized_bg(bg), noise_(noise), acc0_(acc0), gyr0_(gyr0) {
  // Noise order: acc at the start and end of a step, gyro at start and end, then the bias walks.
  // Each reading enters two midpoint steps, at half weight in each; treating the two ends of a step
  // as independent would halve the variance the sum of all steps really has (n^2 T for a density
  // n, as es-sim draws it), so each end carries twice the reading's variance.
  noise_cov_.setZero();
  noise_cov_.block<3, 3>(0, 0) = 2.0 * noise.acc_n * noise.acc_n * kI3;
  noise_cov_.block<3, 3>(3, 3) = 2.0 * noise.gyr_n * noise.gyr_n * kI3;
  noise_cov_.block<3, 3>(6, 6) = 2.0 * noise.acc_n * noise.acc_n * kI3;
  noise_cov_.block<3, 3>(9, 9) = 2.0 * noise.gyr_n * noise.gyr_n * kI3;
  noise_cov_.block<3, 3>(12, 12) = noise.acc_w * noise.acc_w * kI3;
  noise_cov_.block<3, 3>(15, 15) = noise.gyr_w * noise.gyr_w * kI3;
  readings_.push_back({0.0, acc0, gyr0});
}

void ImuPreintegration::push_back(double dt, const Eigen::Vector3d& acc, const Eigen::Vector3d& gyr) {
  readings_.push_back({dt, acc, gyr});
  integrate(dt, acc, gyr);
}

void ImuPreintegration::repropagate(const Eigen::Vector3d& ba, const Eigen::Vector3d& bg) {
  sum_dt = 0;
  delta_p.setZero();
  delta_q.setIdentity();
  delta_v.setZero();
  linearized_ba = ba;
  linearized_bg = bg;
  jacobian.setIdentity();
  covariance.setZero();
  acc0_ = readings_.front().acc;
  gyr0_ = readings_.front().gyr;
  for (std::size_t k = 1; k < readings_.size(); ++k) integrate(readings_[k].dt, readings_[k].acc, readings_[k].gyr);
}

void ImuPreintegration::integrate(double dt, const Eigen::Vector3d& acc1, const Eigen::Vector3d& gyr1) {
  // Midpoint rule: the rotation advances by the mean rate, the acceleration is the mean of both
  // ends rotated by the orientation at each end.
  const Eigen::Vector3d a0 = acc0_ - linearized_ba;
  const Eigen::Vector3d a1 = acc1 - linearized_ba;
  const Eigen::Vector3d w = 0.5 * (gyr0_ + gyr1) - linearized_bg;
  const Eigen::Matrix3d R0 = delta_q.toRotationMatrix();
  const Eigen::Quaterniond q1 = (delta_q * quat_exp(w * dt)).normalized();
  const Eigen::Matrix3d R1 = q1.toRotationMatrix();
  const Eigen::Vector3d acc_mid = 0.5 * (R0 * a0 + R1 * a1);

  // Error-state transition F and noise input V of this step (first order, as in VINS-Mono):
  //   F = [I  F_PR  I dt  F_PBa  F_PBg;  0 F_RR 0 0 -I dt;  0 F_VR I F_VBa F_VBg;  0 0 0 I 0;  0 0 0 0 I]
  // in 3x3 blocks of (P, R, V, Ba, Bg). Most of F is zero or identity, so F X is formed block-row by
  // block-row (five 3x3 products instead of a dense 15x15 one); F_dense() in the tests is the dense F.
  const Eigen::Matrix3d W = skew(w), A0 = skew(a0), A1 = skew(a1);
  const Eigen::Matrix3d I_minus_W = kI3 - W * dt;
  const double dt2 = dt * dt;
  const Eigen::Matrix3d R1_A1 = R1 * A1;
  const Eigen::Matrix3d F_PR = -0.25 * R0 * A0 * dt2 - 0.25 * R1_A1 * I_minus_W * dt2;
  const Eigen::Matrix3d F_PBa = -0.25 * (R0 + R1) * dt2;
  const Eigen::Matrix3d F_PBg = 0.25 * R1_A1 * dt2 * dt;
  const Eigen::Matrix3d& F_RR = I_minus_W;
  const Eigen::Matrix3d F_VR = -0.5 * R0 * A0 * dt - 0.5 * R1_A1 * I_minus_W * dt;
  const Eigen::Matrix3d F_VBa = -0.5 * (R0 + R1) * dt;
  const Eigen::Matrix3d F_VBg = 0.5 * R1_A1 * dt * dt;
  // F X for any 15x15 X.
  const auto apply_F = [&](const Matrix15d& X) {
    Matrix15d out;
    const auto rows = [&X](int block) { return X.middleRows<3>(block); };
    out.middleRows<3>(kP) = rows(kP) + F_PR * rows(kR) + dt * rows(kV) + F_PBa * rows(kBa) + F_PBg * rows(kBg);
    out.middleRows<3>(kR) = F_RR * rows(kR) - dt * rows(kBg);
    out.middleRows<3>(kV) = F_VR * rows(kR) + rows(kV) + F_VBa * rows(kBa) + F_VBg * rows(kBg);
    out.middleRows<6>(kBa) = X.middleRows<6>(kBa);
    return out;
  };
  jacobian = apply_F(jacobian);
  // The noise parameters are continuous-time densities: a reading of a step dt carries white noise
  // of variance n^2 / dt, and the bias walks w^2 dt (through V's dt), so the covariance does not
  // depend on the IMU rate. F cov F^T = (F (F cov)^T)^T, and V N V^T is a sum over N's six diagonal
  // 3x3 blocks (acc and gyro at each end of the step, the two bias walks), each of which enters
  // at most three block rows of V:
  //   acc0: P 0.25 R0 dt^2, V 0.5 R0 dt;     gyro0 and gyro1: P -0.125 R1 A1 dt^3, R 0.5 I dt, V -0.25 R1 A1 dt^2;
  //   acc1: P 0.25 R1 dt^2, V 0.5 R1 dt;     bias walks: Ba I dt, Bg I dt.
  Matrix15d next = apply_F(Matrix15d(apply_F(covariance).transpose())).transpose();
  const Eigen::Matrix3d V_P_gyr = -0.125 * R1_A1 * dt2 * dt, V_V_gyr = -0.25 * R1_A1 * dt2;
  const Eigen::Matrix3d V_R_gyr = 0.5 * kI3 * dt;
  struct NoiseBlock {
    double variance;  // per axis, of this block of N / dt
    std::array<const Eigen::Matrix3d*, 3> rows;  // V's blocks in rows P, R, V (null: zero)
  };
  const Eigen::Matrix3d V_P_acc0 = 0.25 * R0 * dt2, V_V_acc0 = 0.5 * R0 * dt;
  const Eigen::Matrix3d V_P_acc1 = 0.25 * R1 * dt2, V_V_acc1 = 0.5 * R1 * dt;
  const std::array<NoiseBlock, 4> blocks{{
      {noise_cov_(0, 0) / dt, {&V_P_acc0, nullptr, &V_V_acc0}},
      {noise_cov_(3, 3) / dt, {&V_P_gyr, &V_R_gyr, &V_V_gyr}},
      {noise_cov_(6, 6) / dt, {&V_P_acc1, nullptr, &V_V_acc1}},
      {noise_cov_(9, 9) / dt, {&V_P_gyr, &V_R_gyr, &V_V_gyr}},
  }};
  constexpr std::array<int, 3> kRowBlock{kP, kR, kV};
  for (const NoiseBlock& b : blocks) {
    for (int x = 0; x < 3; ++x) {
      if (!b.rows[x]) continue;
      const Eigen::Matrix3d scaled = b.variance * *b.rows[x];
      for (int y = 0; y < 3; ++y)
        if (b.rows[y]) next.block<3, 3>(kRowBlock[x], kRowBlock[y]) += scaled * b.rows[y]->transpose();
    }
  }
  // The bias walks: V's blocks there are I dt, so they add w^2 dt^2 / dt on the diagonal.
  next.block<3, 3>(kBa, kBa) += (noise_cov_(12, 12) / dt) * dt2 * kI3;
  next.block<3, 3>(kBg, kBg) += (noise_cov_(15, 15) / dt) * dt2 * kI3;
  covariance = next;

  delta_p += delta_v * dt + 0.5 * acc_mid * dt2;
  delta_v += acc_mid * dt;
  delta_q = q1;
  sum_dt += dt;
  acc0_ = acc1;
  gyr0_ = gyr1;
}

Eigen::Vector3d ImuPreintegration::corrected_delta_p(const Eigen::Vector3d& ba, const Eigen::Vector3d& bg) const {
  return delta_p + jacobian.block<3, 3>(kP, kBa) * (ba - linearized_ba) +
         jacobian.block<3, 3>(kP, kBg) * (bg - linearized_bg);
}

Eigen::Vector3d ImuPreintegration::corrected_delta_v(const Eigen::Vector3d& ba, const Eigen::Vector3d& bg) const {
  return delta_v + jacobian.block<3, 3>(kV, kBa) * (ba - linearized_ba) +
         jacobian.block<3, 3>(kV, kBg) * (bg - linearized_bg);
}

Eigen::Quaterniond ImuPreintegration::corrected_delta_q(const Eigen::Vector3d& bg) const {
  return (delta_q * quat_exp(jacobian.block<3, 3>(kR, kBg) * (bg - linearized_bg))).normalized();
}

ImuPreintegration::Prediction ImuPreintegration::predict(const Eigen::Quaterniond& Qi, const Eigen::Vector3d& Pi,
                                                         const Eigen::Vector3d& Vi, const Eigen::Vector3d& Bai,
                                                         const Eigen::Vector3d& Bgi,
                                                         const Eigen::Vector3d& g_world) const {
  // The inverse of evaluate()'s position, rotation and velocity rows at a zero residual.
  const double T = sum_dt;
  Prediction out;
  out.p = Pi + Vi * T + 0.5 * g_world * T * T + Qi * corrected_delta_p(Bai, Bgi);
  out.v = Vi + g_world * T + Qi * corrected_delta_v(Bai, Bgi);
  out.q = (Qi * corrected_delta_q(Bgi)).normalized();
  return out;
}

Vector15d ImuPreintegration::evaluate(const Eigen::Vector3d& Pi, const Eigen::Quaterniond& Qi,
                                      const Eigen::Vector3d& Vi, const Eigen::Vector3d& Bai,
                                      const Eigen::Vector3d& Bgi, const Eigen::Vector3d& Pj,
                                      const Eigen::Quaterniond& Qj, const Eigen::Vector3d& Vj,
                                      const Eigen::Vector3d& Baj, const Eigen::Vector3d& Bgj,
                                      const Eigen::Vector3d& g_world) const {
  // Accelerometers measure R^T (a - g): the deltas are what the states imply once gravity is
  // taken out, expressed in body frame i.
  const double T = sum_dt;
  const Eigen::Matrix3d Ri_T = Qi.toRotationMatrix().transpose();
  Vector15d r;
  r.segment<3>(kP) = Ri_T * (Pj - Pi - Vi * T - 0.5 * g_world * T * T) - corrected_delta_p(Bai, Bgi);
  r.segment<3>(kR) = 2.0 * (corrected_delta_q(Bgi).inverse() * (Qi.inverse() * Qj)).vec();
  r.segment<3>(kV) = Ri_T * (Vj - Vi - g_world * T) - corrected_delta_v(Bai, Bgi);
  r.segment<3>(kBa) = Baj - Bai;
  r.segment<3>(kBg) = Bgj - Bgi;
  return r;
}

ImuSample interpolate_reading(const ImuSample& a, const ImuSample& b, Nanoseconds t) {
  const double s = b.t == a.t ? 0.0 : static_cast<double>(t - a.t) / static_cast<double>(b.t - a.t);
  return {t, a.acc + s * (b.acc - a.acc), a.gyr + s * (b.gyr - a.gyr)};
}

ImuPreintegration preintegrate_between(const ImuSamples& imu, Nanoseconds t0, Nanoseconds t1,
                                       const Eigen::Vector3d& ba, const Eigen::Vector3d& bg,
                                       const ImuNoiseParams& noise) {
  if (imu.empty() || !(t0 < t1) || imu.front().t > t0 || imu.back().t < t1)
    throw std::invalid_argument("preintegrate_between: the readings do not cover the interval");
  const auto later = [](Nanoseconds t, const ImuSample& s) { return t < s.t; };
  const auto not_before = [](const ImuSample& s, Nanoseconds t) { return s.t < t; };
  // The first reading after t0 (it exists: imu.back().t >= t1 > t0) and the first not before t1
  // (not the first reading: t1 > t0 >= imu.front().t).
  const auto it = std::upper_bound(imu.begin(), imu.end(), t0, later);
  const ImuSample start = interpolate_reading(*(it - 1), *it, t0);
  const auto end_it = std::lower_bound(imu.begin(), imu.end(), t1, not_before);
  const ImuSample end = end_it->t == t1 ? *end_it : interpolate_reading(*(end_it - 1), *end_it, t1);
  ImuPreintegration interval(start.acc, start.gyr, ba, bg, noise);
  push_readings(interval, t0, it, end_it, end);
  return interval;
}

}  // namespace es::vio
