#include "es/sim/motion.hpp"

#include <algorithm>
#include <cmath>

#include "es/core/error.hpp"
#include "es/core/so3.hpp"

namespace es::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Rotation about a unit axis with its first two derivatives: R' = a' R K, R'' = a'' R K + a'^2 R K^2.
void axis_rotation(const Eigen::Vector3d& axis, const CurveSample& angle, Eigen::Matrix3d& R, Eigen::Matrix3d& dR,
                   Eigen::Matrix3d& ddR) {
  const Eigen::Matrix3d K = skew(axis);
  R = so3_exp(axis * angle.value);
  dR = angle.d1 * R * K;
  ddR = angle.d2 * R * K + angle.d1 * angle.d1 * R * K * K;
}

}  // namespace

Eigen::Vector3d CameraState::omega_cam() const {
  const Eigen::Matrix3d W = R.transpose() * dR;
  return Eigen::Vector3d(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1)) * 0.5;
}

ChirpCurve::ChirpCurve(double amplitude, double f_start_hz, double f_end_hz, double ramp_s, double phase)
    : amplitude_(amplitude), f0_(f_start_hz), rate_((f_end_hz - f_start_hz) / ramp_s), phase_(phase) {}

CurveSample ChirpCurve::eval(double t) const {
  const double theta = 2 * kPi * (f0_ * t + 0.5 * rate_ * t * t) + phase_;
  const double dtheta = 2 * kPi * (f0_ + rate_ * t);
  const double ddtheta = 2 * kPi * rate_;
  const double s = std::sin(theta), c = std::cos(theta);
  return {amplitude_ * s, amplitude_ * c * dtheta, amplitude_ * (c * ddtheta - s * dtheta * dtheta)};
}

CurveSample SumCurve::eval(double t) const {
  CurveSample sum;
  for (const auto& term : terms_) {
    const CurveSample s = term->eval(t);
    sum.value += s.value;
    sum.d1 += s.d1;
    sum.d2 += s.d2;
  }
  return sum;
}

Motion::Motion(Eigen::Matrix3d R_base, Eigen::Vector3d p_base, std::array<std::unique_ptr<Curve>, 6> curves)
    : R_base_(std::move(R_base)), p_base_(std::move(p_base)), curves_(std::move(curves)) {}

CameraState Motion::state(double t) const {
  CameraState s;
  CurveSample c[6];
  for (int i = 0; i < 6; ++i) c[i] = curves_[i]->eval(t + time_offset_);
  s.p = p_base_ + Eigen::Vector3d(c[0].value, c[1].value, c[2].value);
  s.v = Eigen::Vector3d(c[0].d1, c[1].d1, c[2].d1);
  s.a = Eigen::Vector3d(c[0].d2, c[1].d2, c[2].d2);
  Eigen::Matrix3d A, dA, ddA, B, dB, ddB, C, dC, ddC;
  axis_rotation(Eigen::Vector3d::UnitZ(), c[3], A, dA, ddA);
  axis_rotation(Eigen::Vector3d::UnitY(), c[4], B, dB, ddB);
  axis_rotation(Eigen::Vector3d::UnitX(), c[5], C, dC, ddC);
  // Product rule for A B C, twice.
  s.R = R_base_ * A * B * C;
  s.dR = R_base_ * (dA * B * C + A * dB * C + A * B * dC);
  s.ddR = R_base_ * (ddA * B * C + A * ddB * C + A * B * ddC + 2 * (dA * dB * C + dA * B * dC + A * dB * dC));
  return s;
}

StampedPose Motion::pose(Nanoseconds t) const {
  const CameraState s = state(to_seconds(t));
  Eigen::Quaterniond q(s.R);
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1;
  return {t, s.p, q};
}

Eigen::Matrix3d look_at_rotation(const Eigen::Vector3d& position, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - position).normalized();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitX();  // looking straight up or down
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = z;
  return R;
}

Motion make_analytic_motion(const Eigen::Matrix3d& R_base, const Eigen::Vector3d& p_base, const AnalyticMotionSettings& s) {
  // Each axis moves at its own frequency ratio and phase, so the motion is never degenerate (a
  // single-axis or circular path would leave the visual-inertial scale or a rotation unobservable).
  const double ratios[6] = {1.0, 0.83, 0.71, 0.91, 0.77, 0.64};
  const double phases[6] = {0.0, 1.3, 2.1, 0.7, 2.6, 1.9};
  const double rot = s.rotation_amplitude_deg * kPi / 180 * (s.six_dof ? 1.0 : 0.1);
  // Translation in world x (sideways), y (towards the scene, smaller) and z (up/down).
  const double amplitudes[6] = {s.translation_amplitude_m, 0.5 * s.translation_amplitude_m, 0.7 * s.translation_amplitude_m,
                                0.5 * rot, rot, rot};
  std::array<std::unique_ptr<Curve>, 6> curves;
  for (int i = 0; i < 6; ++i) {
    std::vector<std::unique_ptr<Curve>> terms;
    // A sinusoid minus its value at t = 0: the motion starts at the base pose, already moving.
    terms.push_back(std::make_unique<ChirpCurve>(amplitudes[i], s.f_start_hz * ratios[i], s.f_end_hz * ratios[i], s.ramp_s, phases[i]));
    terms.push_back(std::make_unique<ConstantCurve>(-amplitudes[i] * std::sin(phases[i])));
    curves[static_cast<std::size_t>(i)] = std::make_unique<SumCurve>(std::move(terms));
  }
  return Motion(R_base, p_base, std::move(curves));
}

Motion make_replay_motion(const Trajectory& recorded, const std::string& source_name, const Eigen::Matrix3d& R_base,
                          const Eigen::Vector3d& p_base, double knot_spacing_s, double smoothing) {
  if (recorded.size() < 10) throw InputError(source_name, "a replayed trajectory needs at least 10 poses, got " + std::to_string(recorded.size()));
  const StampedPose& first = recorded.front();
  const Eigen::Matrix3d R_first = first.q.toRotationMatrix();
  // Yaw about world z that turns the recorded initial viewing heading onto the base heading.
  const Eigen::Vector3d view_rec = R_first.col(2), view_base = R_base.col(2);
  const double yaw = std::atan2(view_base.y(), view_base.x()) - std::atan2(view_rec.y(), view_rec.x());
  const Eigen::Matrix3d Rz = so3_exp(Eigen::Vector3d::UnitZ() * yaw);
  const Eigen::Matrix3d R_start = Rz * R_first;  // the replay's own base rotation (pitch and roll kept)
  std::vector<double> times;
  std::array<std::vector<double>, 6> values;
  Eigen::Vector3d previous_angles = Eigen::Vector3d::Zero();
  for (const StampedPose& pose : recorded) {
    times.push_back(to_seconds(pose.t - first.t));
    const Eigen::Vector3d p = Rz * (pose.p - first.p);
    const Eigen::Matrix3d R_rel = R_start.transpose() * Rz * pose.q.toRotationMatrix();
    // ZYX angles of R_rel = Rz(a) Ry(b) Rx(c), unwrapped against the previous pose.
    Eigen::Vector3d angles(std::atan2(R_rel(1, 0), R_rel(0, 0)), std::asin(std::clamp(-R_rel(2, 0), -1.0, 1.0)),
                           std::atan2(R_rel(2, 1), R_rel(2, 2)));
    for (int k : {0, 2}) angles[k] += 2 * kPi * std::round((previous_angles[k] - angles[k]) / (2 * kPi));
    previous_angles = angles;
    for (int k = 0; k < 3; ++k) {
      values[static_cast<std::size_t>(k)].push_back(p[k]);
      values[static_cast<std::size_t>(k + 3)].push_back(angles[k]);
    }
  }
  if (times.back() <= 0) throw InputError(source_name, "a replayed trajectory must span a positive time");
  std::array<std::unique_ptr<Curve>, 6> curves;
  for (std::size_t k = 0; k < 6; ++k) {
    curves[k] = std::make_unique<SplineCurve>(fit_smoothing_spline(times, values[k], knot_spacing_s, smoothing));
  }
  // Position curves are offsets from the recorded start; move the start onto p_base.
  return Motion(R_start, p_base, std::move(curves));
}

}  // namespace es::sim
