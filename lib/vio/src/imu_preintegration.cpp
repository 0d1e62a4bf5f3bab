#include "es/vio/imu_preintegration.hpp"

#include "es/core/so3.hpp"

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

  // Error-state transition F and noise input V of this step (first order, as in VINS-Mono).
  const Eigen::Matrix3d W = skew(w), A0 = skew(a0), A1 = skew(a1);
  const Eigen::Matrix3d I_minus_W = kI3 - W * dt;
  const double dt2 = dt * dt;
  Matrix15d F = Matrix15d::Identity();
  F.block<3, 3>(kP, kR) = -0.25 * R0 * A0 * dt2 - 0.25 * R1 * A1 * I_minus_W * dt2;
  F.block<3, 3>(kP, kV) = kI3 * dt;
  F.block<3, 3>(kP, kBa) = -0.25 * (R0 + R1) * dt2;
  F.block<3, 3>(kP, kBg) = 0.25 * R1 * A1 * dt2 * dt;
  F.block<3, 3>(kR, kR) = I_minus_W;
  F.block<3, 3>(kR, kBg) = -kI3 * dt;
  F.block<3, 3>(kV, kR) = -0.5 * R0 * A0 * dt - 0.5 * R1 * A1 * I_minus_W * dt;
  F.block<3, 3>(kV, kBa) = -0.5 * (R0 + R1) * dt;
  F.block<3, 3>(kV, kBg) = 0.5 * R1 * A1 * dt * dt;

  Eigen::Matrix<double, 15, 18> V = Eigen::Matrix<double, 15, 18>::Zero();
  V.block<3, 3>(kP, 0) = 0.25 * R0 * dt2;
  V.block<3, 3>(kP, 3) = -0.125 * R1 * A1 * dt2 * dt;
  V.block<3, 3>(kP, 6) = 0.25 * R1 * dt2;
  V.block<3, 3>(kP, 9) = V.block<3, 3>(kP, 3);
  V.block<3, 3>(kR, 3) = 0.5 * kI3 * dt;
  V.block<3, 3>(kR, 9) = 0.5 * kI3 * dt;
  V.block<3, 3>(kV, 0) = 0.5 * R0 * dt;
  V.block<3, 3>(kV, 3) = -0.25 * R1 * A1 * dt2;
  V.block<3, 3>(kV, 6) = 0.5 * R1 * dt;
  V.block<3, 3>(kV, 9) = V.block<3, 3>(kV, 3);
  V.block<3, 3>(kBa, 12) = kI3 * dt;
  V.block<3, 3>(kBg, 15) = kI3 * dt;

  jacobian = F * jacobian;
  // The noise parameters are continuous-time densities: a reading of a step dt carries white noise
  // of variance n^2 / dt, and the bias walks w^2 dt (through V's dt), so the covariance does not
  // depend on the IMU rate.
  covariance = F * covariance * F.transpose() + V * (noise_cov_ / dt) * V.transpose();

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

}  // namespace es::vio
