#pragma once
// Camera motion of a simulation: world_T_cam(t) with analytic first and second derivatives, so
// the IMU (derivatives) and the ground truth (poses) come from one C2 curve.
//
// Both kinds of motion share one form: a base pose and six scalar curves,
//   p(t) = p_base + (x(t), y(t), z(t))                      (world frame)
//   R(t) = R_base * Rz(a(t)) * Ry(b(t)) * Rx(c(t))           (angles about the base camera's axes)
// The analytic motion uses chirped sinusoids (speed rising over the sequence, as in the ECD); the
// replayed one fits smoothing splines to a recorded ground truth.
#include <array>
#include <filesystem>
#include <memory>

#include <Eigen/Core>

#include "es/core/types.hpp"
#include "es/sim/spline.hpp"

namespace es::sim {

/// Camera state at one time: pose and its first two time derivatives, all in the world frame.
struct CameraState {
  Eigen::Matrix3d R, dR, ddR;  ///< world_R_cam and its derivatives
  Eigen::Vector3d p, v, a;     ///< camera centre in the world and its derivatives
  /// Angular rate in the camera frame: vee(R^T dR).
  Eigen::Vector3d omega_cam() const;
};

/// One scalar curve of the motion.
class Curve {
 public:
  virtual ~Curve() = default;
  virtual CurveSample eval(double t) const = 0;
};

/// A sinusoid whose frequency rises linearly from f_start_hz (t = 0) to f_end_hz (t = ramp_s) and on:
/// amplitude * sin(2 pi (f_start t + (f_end - f_start) t^2 / (2 ramp)) + phase).
class ChirpCurve : public Curve {
 public:
  ChirpCurve(double amplitude, double f_start_hz, double f_end_hz, double ramp_s, double phase);
  CurveSample eval(double t) const override;

 private:
  double amplitude_, f0_, rate_, phase_;
};

/// A constant.
class ConstantCurve : public Curve {
 public:
  explicit ConstantCurve(double value) : value_(value) {}
  CurveSample eval(double) const override { return {value_, 0, 0}; }

 private:
  double value_;
};

/// A sum of curves.
class SumCurve : public Curve {
 public:
  explicit SumCurve(std::vector<std::unique_ptr<Curve>> terms) : terms_(std::move(terms)) {}
  CurveSample eval(double t) const override;

 private:
  std::vector<std::unique_ptr<Curve>> terms_;
};

class SplineCurve : public Curve {
 public:
  explicit SplineCurve(CubicBSpline spline) : spline_(std::move(spline)) {}
  CurveSample eval(double t) const override { return spline_.eval(t); }

 private:
  CubicBSpline spline_;
};

class Motion {
 public:
  /// curves: x, y, z (metres, world) then a, b, c (radians, about the base camera's z, y, x).
  Motion(Eigen::Matrix3d R_base, Eigen::Vector3d p_base, std::array<std::unique_ptr<Curve>, 6> curves);
  CameraState state(double t) const;
  StampedPose pose(Nanoseconds t) const;
  /// Plays the motion from `seconds` on: state(t) is the unshifted motion's state(t + seconds).
  void set_time_offset(double seconds) { time_offset_ = seconds; }

 private:
  double time_offset_ = 0;
  Eigen::Matrix3d R_base_;
  Eigen::Vector3d p_base_;
  std::array<std::unique_ptr<Curve>, 6> curves_;
};

/// world_R_cam of a camera at `position` looking at `target`, image x to the right of the view and
/// image y towards world -z (gravity), as a hand-held camera is held upright.
Eigen::Matrix3d look_at_rotation(const Eigen::Vector3d& position, const Eigen::Vector3d& target);

/// Settings of the analytic motion.
struct AnalyticMotionSettings {
  bool six_dof = true;                 ///< false: translation, with a small residual rotation
  double translation_amplitude_m = 0.2;
  double rotation_amplitude_deg = 10;  ///< 6dof; translation uses a tenth of it
  double f_start_hz = 0.3;
  double f_end_hz = 1.0;
  double ramp_s = 60;                  ///< frequency reaches f_end_hz here and keeps rising after
};

Motion make_analytic_motion(const Eigen::Matrix3d& R_base, const Eigen::Vector3d& p_base, const AnalyticMotionSettings& s);

/// Replays a recorded camera trajectory: re-timed to start at 0, moved by a rotation about the
/// world z axis (gravity kept) and a translation so that it starts at p_base with the horizontal
/// heading of R_base, then fitted by smoothing splines. Fewer than 10 poses is an InputError.
Motion make_replay_motion(const Trajectory& recorded, const std::string& source_name, const Eigen::Matrix3d& R_base,
                          const Eigen::Vector3d& p_base, double knot_spacing_s, double smoothing);

}  // namespace es::sim
