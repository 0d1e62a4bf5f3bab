#include "es/vio/estimator.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/SVD>
#include <ceres/normal_prior.h>

#include "es/core/so3.hpp"
#include "es/vio/factors.hpp"
#include "es/vio/initial_alignment.hpp"
#include "es/vio/initial_sfm.hpp"
#include "es/vio/stage_clock.hpp"

namespace es::vio {

namespace {

// The reprojection factors' robust loss, at 1 unit (pixel_sigma_px): Cauchy or Huber.
std::unique_ptr<ceres::LossFunction> make_reprojection_loss(bool cauchy) {
  if (cauchy) return std::make_unique<ceres::CauchyLoss>(1.0);
  return std::make_unique<ceres::HuberLoss>(1.0);
}
// WindowOptions::acc_bias_prior_sigma's prior on the oldest frame's accelerometer bias.
ceres::NormalPrior* make_acc_bias_prior(double sigma) {
  ceres::Matrix A = ceres::Matrix::Zero(3, kSpeedBiasSize);
  A.block<3, 3>(0, 3) = Eigen::Matrix3d::Identity() / sigma;
  return new ceres::NormalPrior(A, ceres::Vector::Zero(kSpeedBiasSize));
}

}  // namespace

Estimator::Estimator(const VioConfig& config)
    : config_(config),
      // An orthonormal extrinsic rotation: the catalog has 8 digits.
      R_bc_(Eigen::Quaterniond(Eigen::Matrix3d(config.body_T_cam.topLeftCorner<3, 3>())).normalized().toRotationMatrix()),
      p_bc_(config.body_T_cam.topRightCorner<3, 1>()),
      g_world_(0, 0, -config.imu.g_norm),
      features_(R_bc_, p_bc_, config.window.solvable_track_rule()),
      pose_(config.window.window_size + 1),
      speed_bias_(config.window.window_size + 1) {
  td_[0] = config.td;
  for (auto& p : pose_) p = {0, 0, 0, 0, 0, 0, 1};
  for (auto& sb : speed_bias_) sb.fill(0);
  frames_.reserve(config.window.window_size + 2);
}

bool Estimator::cauchy_active() const {
  return initialized_ && config_.window.reprojection_loss == "cauchy" &&
         newest_t_ - initialized_at_t_ >= config_.window.cauchy_convex_phase;
}

Eigen::Matrix3d Estimator::R(int k) const {
  return Eigen::Quaterniond(pose_[k][6], pose_[k][3], pose_[k][4], pose_[k][5]).normalized().toRotationMatrix();
}
Eigen::Vector3d Estimator::P(int k) const { return {pose_[k][0], pose_[k][1], pose_[k][2]}; }

StampedPose Estimator::body_pose() const {
  const int k = newest();
  return {newest_t_ + from_seconds(td_[0]), P(k), Eigen::Quaterniond(R(k))};
}

ImuPreintegration::Prediction Estimator::predict_from(int k, const ImuPreintegration& interval) const {
  const Eigen::Quaterniond q = Eigen::Quaterniond(pose_[k][6], pose_[k][3], pose_[k][4], pose_[k][5]).normalized();
  const Eigen::Vector3d v(speed_bias_[k].data()), ba(speed_bias_[k].data() + 3), bg(speed_bias_[k].data() + 6);
  return interval.predict(q, P(k), v, ba, bg, g_world_);
}

StampedPose Estimator::camera_pose() const {
  const int k = newest();
  return {newest_t_ + from_seconds(td_[0]), P(k) + R(k) * p_bc_, Eigen::Quaterniond(R(k) * R_bc_)};
}

std::vector<TrackPrediction> Estimator::predict_tracks(const ImuSamples& imu, Nanoseconds t_imu) const {
  std::vector<TrackPrediction> out;
  if (!initialized_ || frames_.empty()) return out;
  const Nanoseconds t0 = newest_t_ + from_seconds(td_[0]);
  if (imu.empty() || t_imu <= t0 || imu.front().t > t0 || imu.back().t < t_imu) return out;
  const int k = newest();
  const Eigen::Vector3d ba(speed_bias_[k].data() + 3), bg(speed_bias_[k].data() + 6);
  const ImuPreintegration interval = preintegrate_between(imu, t0, t_imu, ba, bg, config_.imu.noise);
  const ImuPreintegration::Prediction next = predict_from(k, interval);
  if (!next.q.coeffs().allFinite() || !next.p.allFinite()) return out;
  const Eigen::Matrix3d R_next = next.q.toRotationMatrix();
  for (const auto& [id, track] : features_.tracks()) {
    const auto& obs = track.observations;
    if (track.inv_depth <= 0 || obs.size() < 2 || obs.back().frame != k) continue;
    const int a = obs.front().frame;
    out.push_back({id, features_.in_camera(features_.world_point(track, R(a), P(a)), R_next, next.p)});
  }
  return out;
}

// With no frame yet (or just after a reset) the states are the zeros the first slot holds.
const double* Estimator::newest_speed_bias() const { return speed_bias_[std::max(newest(), 0)].data(); }
Eigen::Vector3d Estimator::velocity() const { return Eigen::Map<const Eigen::Vector3d>(newest_speed_bias()); }
Eigen::Vector3d Estimator::acc_bias() const { return Eigen::Map<const Eigen::Vector3d>(newest_speed_bias() + 3); }
Eigen::Vector3d Estimator::gyr_bias() const { return Eigen::Map<const Eigen::Vector3d>(newest_speed_bias() + 6); }

void Estimator::add_imu(const ImuSample& sample) { imu_.push_back(sample); }

std::unique_ptr<ImuPreintegration> Estimator::integrate_to(Nanoseconds t_imu) {
  // Readings up to t_imu, the last one interpolated at t_imu; the remainder stays buffered.
  std::size_t used = 0;
  while (used < imu_.size() && imu_[used].t <= t_imu) ++used;
  ImuSample end = used > 0 ? imu_[used - 1] : last_imu_;
  if (used < imu_.size() && end.t < t_imu) end = interpolate_reading(used > 0 ? imu_[used - 1] : last_imu_, imu_[used], t_imu);
  // A new window's first frame needs no interval, unless a restart carries the old world frame on.
  if (!have_last_imu_ || (frames_.empty() && !continuation_)) {
    last_imu_ = end;
    have_last_imu_ = true;
    imu_.erase(imu_.begin(), imu_.begin() + static_cast<long>(used));
    return nullptr;
  }
  const Eigen::Vector3d ba = frames_.empty() ? continuation_->from.ba : acc_bias();
  const Eigen::Vector3d bg = frames_.empty() ? continuation_->from.bg : gyr_bias();
  auto pre = std::make_unique<ImuPreintegration>(last_imu_.acc, last_imu_.gyr, ba, bg, config_.imu.noise);
  push_readings(*pre, last_imu_.t, imu_.begin(), imu_.begin() + static_cast<long>(used), end);
  last_imu_ = end;
  imu_.erase(imu_.begin(), imu_.begin() + static_cast<long>(used));
  return pre;
}

bool Estimator::is_keyframe(const FeatureFrame& frame) const {
  // Average parallax between the two previous frames over features that the new frame keeps.
  if (frames_.size() < 2) return true;
  if (features_.continued(frame) < config_.window.keyframe_min_tracks) return true;
  int count = 0;
  // With keyframe_parallax_derotated, the gyroscope's turn over that interval (its pre-integration,
  // at the bias it was integrated with: 0.01 rad/s off moves a point 0.15 px at 460 over a frame)
  // is taken out first; without readings over the interval, the raw parallax.
  const ImuPreintegration* interval = frames_[newest()].preintegration.get();
  Eigen::Matrix3d R_prev_newest;
  const bool derotate = config_.window.keyframe_parallax_derotated && interval && interval->sum_dt > 0;
  if (derotate) R_prev_newest = R_bc_.transpose() * interval->delta_q.toRotationMatrix() * R_bc_;
  const double parallax = features_.mean_parallax(newest() - 1, newest(), count, derotate ? &R_prev_newest : nullptr);
  if (count == 0) return true;
  return parallax * kVirtualFocalPx >= config_.window.keyframe_parallax;
}

void Estimator::add_features(const FeatureFrame& frame) {
  removed_outliers_.clear();
  Nanoseconds t_imu = frame.t + from_seconds(td_[0]);
  std::unique_ptr<ImuPreintegration> pre;
  {
    StageClock clock(timing_.preintegration_ms);
    pre = integrate_to(t_imu);
    if (continuation_ && pre) {
      // Until the new window stands, the IMU carries the last good state on.
      for (std::size_t r = 1; r < pre->readings().size(); ++r)
        continuation_->since->push_back(pre->readings()[r].dt, pre->readings()[r].acc, pre->readings()[r].gyr);
      if (frames_.empty()) pre.reset();
    }
  }
  const bool keyframe_of_previous = is_keyframe(frame);
  newest_t_ = frame.t;

  // Append the frame with an IMU-propagated initial state.
  const int prev = newest();
  frames_.push_back({frame, td_[0], std::move(pre), nullptr});
  const int k = newest();
  if (prev >= 0) {
    pose_[k] = pose_[prev];
    speed_bias_[k] = speed_bias_[prev];
    const ImuPreintegration* p = frames_[k].preintegration.get();
    if (p && initialized_) {
      const ImuPreintegration::Prediction next = predict_from(prev, *p);
      pose_[k] = {next.p.x(), next.p.y(), next.p.z(), next.q.x(), next.q.y(), next.q.z(), next.q.w()};
      for (int i = 0; i < 3; ++i) speed_bias_[k][i] = next.v(i);
    }
  }
  features_.add_frame(k, frame);
  if (keyframe_of_previous) ++keyframes_;

  if (!initialized_) {
    if (k == config_.window.window_size) {
      if (initialize()) {
        initialized_ = true;
        initialized_at_t_ = newest_t_;
        optimize();
        if (!window_finite()) {
          reset("non-finite state after initialization", frame.t);
          return;
        }
        if (continuation_) {
          // The old world frame goes on: the newest frame takes the yaw and position the IMU
          // carried the last good state to (roll and pitch are gravity's, in both windows).
          const BodyState& from = continuation_->from;
          const ImuPreintegration::Prediction at =
              continuation_->since->predict(from.q, from.p, from.v, from.ba, from.bg, g_world_);
          if (at.q.coeffs().allFinite() && at.p.allFinite()) move_window_onto(k, at.q.toRotationMatrix(), at.p);
          continuation_.reset();
        }
        remember_good_state();
      }
      marginalize_and_slide(keyframe_of_previous);
    }
    return;
  }

  {
    StageClock clock(timing_.triangulation_ms);
    features_.triangulate(window_poses());
  }
  optimize();
  // VINS-Fusion's outliersRejection: a track the solve cannot bring within the threshold on average
  // is a bad track (an event track drifts with its age), not noise for the loss to absorb.
  if (config_.window.outlier_reprojection_px > 0)
    removed_outliers_ =
        features_.remove_outliers(window_poses(), config_.window.outlier_reprojection_px / kVirtualFocalPx);
  std::string reason;
  if (detect_failure(reason)) {
    reset(reason, frame.t);
    return;
  }
  remember_good_state();
  if (k == config_.window.window_size) marginalize_and_slide(keyframe_of_previous);
}

bool Estimator::initialize() {
  // A failed attempt is not repeated on every frame: the window changes little in a frame period.
  const Nanoseconds t = frames_.back().features.t;
  if (timing_.initialization_attempts > 0 && t - last_initialization_attempt_t_ < config_.initialization.retry_period)
    return false;
  last_initialization_attempt_t_ = t;
  StageClock clock(timing_.initialization_ms);
  ++timing_.initialization_attempts;

  for (std::size_t k = 1; k < frames_.size(); ++k) {
    if (!frames_[k].preintegration || !(frames_[k].preintegration->sum_dt > 0)) {
      init_failure_ = "window frame " + std::to_string(k) + " has no pre-integration";
      return false;
    }
  }
  // One linearization bias for the whole window (an earlier failed attempt moved the older
  // intervals'): the SfM estimates its correction.
  const Eigen::Vector3d linearized_bg = frames_[1].preintegration->linearized_bg;
  for (std::size_t k = 2; k < frames_.size(); ++k)
    if (frames_[k].preintegration->linearized_bg != linearized_bg)
      frames_[k].preintegration->repropagate(Eigen::Vector3d::Zero(), linearized_bg);
  std::vector<FeatureFrame> window;
  for (const Frame& f : frames_) window.push_back(f.features);
  const SfmResult sfm = solve_initial_sfm(window, config_.initialization.sfm, gyro_intervals());
  if (!sfm.success) {
    init_failure_ = "structure from motion: " + sfm.failure;
    return false;
  }

  std::vector<AlignmentFrame> align(frames_.size());
  for (std::size_t k = 0; k < frames_.size(); ++k) {
    align[k].t = frames_[k].features.t;
    align[k].R_c0_body = sfm.q_ref_cam[k].toRotationMatrix() * R_bc_.transpose();
    align[k].p_c0_cam = sfm.p_ref_cam[k];
    align[k].preintegration = k == 0 ? nullptr : frames_[k].preintegration.get();
  }
  const Eigen::Vector3d bg = linearized_bg + sfm.gyro_bias_correction;
  for (std::size_t k = 1; k < frames_.size(); ++k) frames_[k].preintegration->repropagate(Eigen::Vector3d::Zero(), bg);
  const AlignmentResult result = align_visual_inertial(align, p_bc_, R_bc_, config_.imu.g_norm);
  if (!result.success) {
    init_failure_ = "visual-inertial alignment: " + result.failure;
    return false;
  }

  const AlignedStates states = gravity_aligned_states(align, result, p_bc_);
  initial_window_ = {{}, result.scale_relative_std, result.unrefined_gravity_norm,
                     result.unrefined_scale / result.scale};
  for (std::size_t k = 0; k < frames_.size(); ++k) {
    const Eigen::Vector3d& p = states.p_world_body[k];
    const Eigen::Vector3d& v = states.v_world_body[k];
    const Eigen::Quaterniond q(states.R_world_body[k]);
    pose_[k] = {p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w()};
    speed_bias_[k] = {v.x(), v.y(), v.z(), 0, 0, 0, bg.x(), bg.y(), bg.z()};
    initial_window_.frames.push_back({frames_[k].features.t + from_seconds(frames_[k].td), R(static_cast<int>(k)),
                               P(static_cast<int>(k)), v, bg});
  }
  features_.clear_depths();
  features_.triangulate(window_poses());
  return true;
}

std::vector<GyroInterval> Estimator::gyro_intervals() const {
  std::vector<GyroInterval> intervals;
  for (std::size_t k = 1; k < frames_.size(); ++k) intervals.push_back(gyro_interval(*frames_[k].preintegration, R_bc_));
  return intervals;
}

WindowPoses Estimator::window_poses() const {
  WindowPoses poses;
  for (int k = 0; k <= newest(); ++k) {
    poses.R.push_back(R(k));
    poses.P.push_back(P(k));
  }
  return poses;
}

ReprojectionFactor::Observation Estimator::observation(const TrackObservation& o) const {
  return {o.point, o.velocity, frames_[o.frame].td};
}

ImuFactor& Estimator::imu_factor(int k) {
  Frame& frame = frames_[k];
  if (!frame.imu_factor || !frame.imu_factor->whitens(frame.preintegration.get()))
    frame.imu_factor = std::make_unique<ImuFactor>(frame.preintegration.get(), g_world_);
  return *frame.imu_factor;
}

void Estimator::update_factor_cache() {
  std::vector<TrackFactors> cache;
  auto old = factor_cache_.begin();
  for (const auto& [id, track] : features_.tracks()) {
    if (!features_.solvable(track)) continue;
    while (old != factor_cache_.end() && old->id < id) ++old;
    std::vector<std::unique_ptr<ReprojectionFactor>> previous;
    if (old != factor_cache_.end() && old->id == id) previous = std::move(old->factors);
    TrackFactors entry{id, {}};
    const ReprojectionFactor::Observation oa = observation(track.observations.front());
    // Observations are only appended or removed, so the factors still valid come in order.
    std::size_t next = 0;
    for (std::size_t i = 1; i < track.observations.size(); ++i) {
      const ReprojectionFactor::Observation ob = observation(track.observations[i]);
      std::size_t c = next;
      while (c < previous.size() && !previous[c]->observes(oa, ob)) ++c;
      if (c < previous.size()) {
        entry.factors.push_back(std::move(previous[c]));
        next = c + 1;
      } else {
        entry.factors.push_back(std::make_unique<ReprojectionFactor>(oa, ob, R_bc_, p_bc_,
                                                                     kVirtualFocalPx / config_.window.pixel_sigma_px));
      }
    }
    cache.push_back(std::move(entry));
  }
  factor_cache_ = std::move(cache);
}

void Estimator::optimize() {
  StageClock clock(timing_.optimization_ms);
  // Pre-integrations far from the current bias estimates are integrated again.
  const WindowOptions& window = config_.window;
  for (int k = 1; k <= newest(); ++k) {
    ImuPreintegration* p = frames_[k].preintegration.get();
    if (!p) continue;
    const Eigen::Vector3d ba(speed_bias_[k - 1].data() + 3), bg(speed_bias_[k - 1].data() + 6);
    if ((ba - p->linearized_ba).norm() > window.repropagate_acc_bias_change ||
        (bg - p->linearized_bg).norm() > window.repropagate_gyr_bias_change)
      p->repropagate(ba, bg);
  }

  ceres::Problem::Options problem_options;
  // The problem owns nothing: the manifold and the loss are locals, the reprojection factors are
  // factor_cache_'s, the IMU factors the frames', and the prior `owned`'s, which outlives the problem.
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  // The one loss shared by all reprojection factors outlives the problem, which does not own it: a
  // window without a solvable track adds none, and a loss the problem was to own leaked (LSan).
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  std::vector<std::unique_ptr<ceres::CostFunction>> owned;
  const std::unique_ptr<ceres::LossFunction> loss = make_reprojection_loss(cauchy_active());
  // The problem is rebuilt on every frame by this code alone, whose block layout the tests pin
  // down; Ceres' per-block checks while adding ~1000 residual blocks cost ~4 % of a frame.
  problem_options.disable_all_safety_checks = true;
  ceres::Problem problem(problem_options);
  PoseManifold manifold;
  for (int k = 0; k <= newest(); ++k) {
    problem.AddParameterBlock(pose_[k].data(), kPoseSize, &manifold);
    problem.AddParameterBlock(speed_bias_[k].data(), kSpeedBiasSize);
  }
  problem.AddParameterBlock(td_.data(), 1);
  if (!config_.estimate_td) problem.SetParameterBlockConstant(td_.data());
  if (prior_) {
    owned.push_back(std::make_unique<PriorFactor>(prior_));
    problem.AddResidualBlock(owned.back().get(), nullptr, prior_->blocks);
  } else {
    problem.SetParameterBlockConstant(pose_[0].data());
    owned.emplace_back(make_acc_bias_prior(config_.window.acc_bias_prior_sigma));
    problem.AddResidualBlock(owned.back().get(), nullptr, speed_bias_[0].data());
  }
  for (int k = 1; k <= newest(); ++k) {
    const ImuPreintegration* p = frames_[k].preintegration.get();
    if (!p || p->sum_dt <= 0 || p->sum_dt > window.max_imu_interval_s) continue;
    problem.AddResidualBlock(&imu_factor(k), nullptr, pose_[k - 1].data(), speed_bias_[k - 1].data(),
                             pose_[k].data(), speed_bias_[k].data());
  }
  // The depths are solved in one contiguous buffer, in track order: Ceres orders the blocks of an
  // elimination group by address, so only a buffer makes that order the same on every run.
  update_factor_cache();
  const std::vector<Track*> solved_tracks = features_.solvable();
  std::vector<double> inv_depths(solved_tracks.size());
  for (std::size_t i = 0; i < solved_tracks.size(); ++i) inv_depths[i] = solved_tracks[i]->inv_depth;
  for (std::size_t t = 0; t < solved_tracks.size(); ++t) {
    const std::vector<TrackObservation>& obs = solved_tracks[t]->observations;
    double* anchor = pose_[obs.front().frame].data();
    for (std::size_t i = 1; i < obs.size(); ++i)
      problem.AddResidualBlock(factor_cache_[t].factors[i - 1].get(), loss.get(), anchor, pose_[obs[i].frame].data(),
                               &inv_depths[t], td_.data());
  }
  // The Schur complement eliminates the depths (group 0) and keeps every state block, each in a
  // group of its own so that the reduced system's column order is the window's order. Left to
  // itself, Ceres would pick an independent set that mixes speed-bias blocks with the depths,
  // which forces its slowest, fully dynamic eliminator.
  auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
  for (double& d : inv_depths) ordering->AddElementToGroup(&d, 0);
  int group = 1;
  for (int k = 0; k <= newest(); ++k) {
    ordering->AddElementToGroup(pose_[k].data(), group++);
    ordering->AddElementToGroup(speed_bias_[k].data(), group++);
  }
  ordering->AddElementToGroup(td_.data(), group++);
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_SCHUR;
  if (!inv_depths.empty()) options.linear_solver_ordering = ordering;
  options.trust_region_strategy_type = ceres::DOGLEG;
  options.max_num_iterations = window.max_num_iterations;
  options.function_tolerance = window.function_tolerance;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  const Eigen::Matrix3d R0_before = R(0);
  const Eigen::Vector3d P0_before = P(0);
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  if (prior_) hold_gauge(R0_before, P0_before);
  for (std::size_t i = 0; i < solved_tracks.size(); ++i) solved_tracks[i]->inv_depth = inv_depths[i];

  // Tracks that ended up behind the camera or too near lose their depth (re-triangulated later).
  features_.discard_implausible_depths();
}

void Estimator::hold_gauge(const Eigen::Matrix3d& R0_before, const Eigen::Vector3d& P0_before) {
  // Yaw and position are unobservable: the prior, linearized at older estimates, can still move
  // the window along them a little on every solve, and over thousands of solves that walk is the
  // drift. As VINS-Mono does, turn and shift the whole window back so that the oldest frame keeps
  // the yaw and position it had before the solve; the relative motion and gravity are untouched.
  move_window_onto(0, R0_before, P0_before);
}

void Estimator::move_window_onto(int k, const Eigen::Matrix3d& R_target, const Eigen::Vector3d& p_target) {
  const Eigen::Matrix3d R_k = R(k);
  const Eigen::Vector3d P_k = P(k);
  Eigen::Matrix3d turn =
      Eigen::AngleAxisd(yaw_zyx(R_target) - yaw_zyx(R_k), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  // Near a pitch of 90 degrees yaw is undefined: undo the whole rotation of frame k instead.
  if (std::abs(std::abs(R_target(2, 0)) - 1.0) < 1e-3 || std::abs(std::abs(R_k(2, 0)) - 1.0) < 1e-3)
    turn = R_target * R_k.transpose();
  for (int j = 0; j <= newest(); ++j) {
    const Eigen::Quaterniond q(turn * R(j));
    const Eigen::Vector3d p = turn * (P(j) - P_k) + p_target;
    pose_[j] = {p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w()};
    Eigen::Map<Eigen::Vector3d> v(speed_bias_[j].data());
    v = turn * v;
  }
}

bool Estimator::window_finite() const {
  for (int k = 0; k <= newest(); ++k) {
    for (double x : pose_[k])
      if (!std::isfinite(x)) return false;
    for (double x : speed_bias_[k])
      if (!std::isfinite(x)) return false;
  }
  return std::isfinite(td_[0]);
}

void Estimator::remember_good_state() {
  const int k = newest();
  last_good_ = {Eigen::Quaterniond(R(k)), P(k), velocity(), acc_bias(), gyr_bias()};
  have_good_state_ = true;
}

bool Estimator::detect_failure(std::string& reason) const {
  const int k = newest();
  // Where the IMU puts camera k, propagated from frame k-1's state (as add_features starts it).
  const ImuPreintegration* newest_imu = k > 0 ? frames_[k].preintegration.get() : nullptr;
  Eigen::Matrix3d R_imu = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_imu = Eigen::Vector3d::Zero();
  if (newest_imu) {
    const ImuPreintegration::Prediction imu = predict_from(k - 1, *newest_imu);
    R_imu = imu.q.toRotationMatrix();
    p_imu = imu.p;
  }
  int tracked = 0;
  // Between the two newest frames, px of the virtual camera: the largest image motion of a feature,
  // and the mean motion the IMU predicts for the features with a depth.
  double max_motion_px = 0, predicted_sum_px = 0;
  int predicted = 0;
  for (const auto& [id, track] : features_.tracks()) {
    const auto& obs = track.observations;
    if (obs.size() < 2 || obs.back().frame != k) continue;
    ++tracked;
    const TrackObservation& previous = obs[obs.size() - 2];
    if (previous.frame != k - 1) continue;
    max_motion_px =
        std::max(max_motion_px, (obs.back().point.head<2>() - previous.point.head<2>()).norm() * kVirtualFocalPx);
    if (!newest_imu || track.inv_depth <= 0) continue;
    const int a = obs.front().frame;
    const Eigen::Vector3d cam = features_.in_camera(features_.world_point(track, R(a), P(a)), R_imu, p_imu);
    if (cam.z() <= FeatureManager::kMinDepth) continue;
    predicted_sum_px += (cam.head<2>() / cam.z() - previous.point.head<2>()).norm() * kVirtualFocalPx;
    ++predicted;
  }
  // The gyroscope alone moves every feature by the turn, whatever the depths (and the velocity).
  const double turn_px = newest_imu ? rotation_angle(R(k - 1).transpose() * R_imu) * kVirtualFocalPx : 0.0;
  const double imu_motion_px = std::max(turn_px, predicted > 0 ? predicted_sum_px / predicted : 0.0);
  // Few tracks are no failure (VINS-Mono): the IMU and the prior carry the window while the front
  // end detects new corners. Only with enough tracks can a still view be told from a thin one.
  std::ostringstream why;
  const Eigen::Vector3d p_last = last_good_.p;
  const Eigen::Matrix3d R_last = last_good_.q.toRotationMatrix();
  const FailureOptions& failure = config_.failure;
  if (!window_finite()) {
    why << "non-finite state";
  } else if (tracked >= failure.frozen_view_min_tracks && imu_motion_px > failure.frozen_view_min_imu_motion_px &&
             max_motion_px < failure.frozen_view_max_motion_px) {
    // A repeated frame, as an event camera without events gives (its frames keep showing the last
    // events): vision would hold the pose still while the IMU says the camera moved.
    why << "frozen view: no feature moved (max " << max_motion_px << " px) while the IMU moved them "
        << imu_motion_px << " px";
  } else if (acc_bias().norm() > failure.max_acc_bias) {
    why << "accelerometer bias " << acc_bias().norm() << " m/s^2";
  } else if (gyr_bias().norm() > failure.max_gyr_bias) {
    why << "gyroscope bias " << gyr_bias().norm() << " rad/s";
  } else if ((P(k) - p_last).norm() > failure.max_position_jump_m) {
    why << "position jump " << (P(k) - p_last).norm() << " m";
  } else if (std::abs(P(k).z() - p_last.z()) > failure.max_vertical_jump_m) {
    why << "vertical jump " << std::abs(P(k).z() - p_last.z()) << " m";
  } else if (rotation_angle(R_last.transpose() * R(k)) > failure.max_rotation_jump_rad) {
    why << "rotation jump " << rotation_angle(R_last.transpose() * R(k)) * 180.0 / M_PI << " deg";
  } else {
    return false;
  }
  reason = why.str();
  return true;
}

void Estimator::marginalize_and_slide(bool keyframe) {
  StageClock clock(timing_.marginalization_ms);
  const int W = newest();
  if (initialized_) {
    const std::unique_ptr<ceres::LossFunction> loss = make_reprojection_loss(cauchy_active());
    Marginalizer marginalizer;
    std::map<const double*, double*> rename;
    if (keyframe) {
      // The oldest frame leaves: its IMU factor, the tracks anchored on it and the prior.
      if (prior_) {
        marginalizer.add_prior(prior_, {pose_[0].data(), speed_bias_[0].data()});
      } else {
        marginalizer.add_factor(
            std::unique_ptr<ceres::CostFunction>(make_acc_bias_prior(config_.window.acc_bias_prior_sigma)), nullptr,
            {speed_bias_[0].data()}, {0});
      }
      const ImuPreintegration* p = frames_[1].preintegration.get();
      if (p && p->sum_dt > 0 && p->sum_dt <= config_.window.max_imu_interval_s) {
        marginalizer.add_factor(&imu_factor(1), nullptr,
                                {pose_[0].data(), speed_bias_[0].data(), pose_[1].data(), speed_bias_[1].data()},
                                {0, 1});
      }
      // The solve's factors of the tracks anchored on the oldest frame (factor_cache_ holds the
      // solvable tracks in id order), with one loss that outlives marginalize().
      update_factor_cache();
      std::size_t cached = 0;
      for (auto& [id, track] : features_.tracks()) {
        if (!features_.solvable(track)) continue;
        const TrackFactors& factors = factor_cache_[cached++];
        if (track.observations.front().frame != 0) continue;
        for (std::size_t i = 1; i < track.observations.size(); ++i)
          marginalizer.add_factor(factors.factors[i - 1].get(), loss.get(),
                                  {pose_[0].data(), pose_[track.observations[i].frame].data(), &track.inv_depth,
                                   td_.data()},
                                  {0, 2});
      }
      for (int k = 1; k <= W; ++k) {
        rename[pose_[k].data()] = pose_[k - 1].data();
        rename[speed_bias_[k].data()] = speed_bias_[k - 1].data();
      }
      prior_ = marginalizer.marginalize(rename);
    } else if (prior_) {
      // The second-newest frame leaves: only the prior may hold its pose.
      if (marginalizer.add_prior(prior_, {pose_[W - 1].data(), speed_bias_[W - 1].data()})) {
        rename[pose_[W].data()] = pose_[W - 1].data();
        rename[speed_bias_[W].data()] = speed_bias_[W - 1].data();
        prior_ = marginalizer.marginalize(rename);
      }
    }
  }
  drop_frame(keyframe ? 0 : W - 1);
}

void Estimator::drop_frame(int index) {
  const int W = newest();
  features_.remove_frame(index, window_poses());
  if (index != 0) {
    // Merge the dropped frame's IMU interval into the next one.
    ImuPreintegration* kept = frames_[index].preintegration.get();
    const ImuPreintegration* next = frames_[index + 1].preintegration.get();
    if (kept && next) {
      for (std::size_t r = 1; r < next->readings().size(); ++r)
        kept->push_back(next->readings()[r].dt, next->readings()[r].acc, next->readings()[r].gyr);
      frames_[index + 1].preintegration = std::move(frames_[index].preintegration);
    } else if (!kept) {
      frames_[index + 1].preintegration.reset();
    }
  }
  for (int k = index; k < W; ++k) {
    pose_[k] = pose_[k + 1];
    speed_bias_[k] = speed_bias_[k + 1];
  }
  frames_.erase(frames_.begin() + index);
  if (index == 0 && !frames_.empty()) frames_.front().preintegration.reset();
}

void Estimator::reset(const std::string& reason, Nanoseconds t) {
  std::ostringstream line;
  line.setf(std::ios::fixed);
  line.precision(3);
  line << to_seconds(t) << " s: " << reason << "; reinitializing";
  failures_.push_back(line.str());
  restarts_.push_back({t, reason});
  ++reinitializations_;
  // The new window continues this one's world frame: from the last good state (the newest frame's
  // before the failed solve) the IMU carries the pose on until the new window stands. A restart
  // before that keeps the running continuation.
  const int k = newest();
  if (!continuation_ && have_good_state_ && k > 0 && frames_[k].preintegration) {
    continuation_ = std::make_unique<Continuation>();
    continuation_->from = last_good_;
    continuation_->since = std::move(frames_[k].preintegration);
    continuation_->since->repropagate(last_good_.ba, last_good_.bg);
  }
  initialized_ = false;
  prior_.reset();
  features_.clear();
  factor_cache_.clear();
  // Keep the newest frame's IMU continuity; start the window afresh.
  frames_.clear();
  td_[0] = config_.td;
  for (auto& p : pose_) p = {0, 0, 0, 0, 0, 0, 1};
  for (auto& sb : speed_bias_) sb.fill(0);
}

void feed_frame(Estimator& estimator, const FeatureFrame& frame, const ImuSamples& imu, std::size_t& next_imu) {
  const Nanoseconds t_imu = frame.t + from_seconds(estimator.td()) + 5'000'000;
  while (next_imu < imu.size() && imu[next_imu].t <= t_imu) estimator.add_imu(imu[next_imu++]);
  estimator.add_features(frame);
}

}  // namespace es::vio
