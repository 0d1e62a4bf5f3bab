#include <cmath>

#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <ceres/sphere_manifold.h>
#include <Eigen/Cholesky>

#include "initial_sfm_bundle_adjustment.hpp"

namespace es::vio::sfm_detail {

namespace {

/// Re-projection on the normalized plane of a reference-frame point into a camera whose pose in
/// the reference frame is (q, p): x_cam = R(q)^T (X - p).
struct NormalizedReprojection {
  explicit NormalizedReprojection(const Eigen::Vector2d& observed) : observed_(observed) {}

  template <typename T>
  bool operator()(const T* q_ref_cam, const T* p_ref_cam, const T* point, T* residual) const {
    // Eigen quaternion storage is (x, y, z, w); ceres' rotation helpers want (w, x, y, z).
    const T q_cam_ref[4] = {q_ref_cam[3], -q_ref_cam[0], -q_ref_cam[1], -q_ref_cam[2]};
    const T d[3] = {point[0] - p_ref_cam[0], point[1] - p_ref_cam[1], point[2] - p_ref_cam[2]};
    T x[3];
    ceres::UnitQuaternionRotatePoint(q_cam_ref, d, x);
    residual[0] = x[0] / x[2] - T(observed_.x());
    residual[1] = x[1] / x[2] - T(observed_.y());
    return true;
  }

  static ceres::CostFunction* create(const Eigen::Vector2d& observed) {
    return new ceres::AutoDiffCostFunction<NormalizedReprojection, 2, 4, 3, 3>(new NormalizedReprojection(observed));
  }

 private:
  Eigen::Vector2d observed_;
};

/// The gyroscope's rotation between consecutive cameras against theirs, under a bias correction:
/// log((R_prev_cur exp(J db))^T R_ref_prev^T R_ref_cur), whitened by the interval's covariance.
struct GyroRotation {
  explicit GyroRotation(const GyroInterval& interval)
      : q_prev_cur_(interval.R_prev_cur), J_(interval.d_rotation_d_bias),
        sqrt_information_(Eigen::LLT<Eigen::Matrix3d>(interval.covariance.inverse()).matrixU()) {}

  template <typename T>
  bool operator()(const T* q_ref_prev, const T* q_ref_cur, const T* bias_correction, T* residual) const {
    using Quaternion = Eigen::Quaternion<T>;
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> db(bias_correction);
    const Eigen::Matrix<T, 3, 1> w = J_.cast<T>() * db;
    T w_array[3] = {w(0), w(1), w(2)}, q_w[4];
    ceres::AngleAxisToQuaternion(w_array, q_w);  // (w, x, y, z)
    const Quaternion q_gyro = q_prev_cur_.cast<T>() * Quaternion(q_w[0], q_w[1], q_w[2], q_w[3]);
    const Quaternion q_prev(q_ref_prev[3], q_ref_prev[0], q_ref_prev[1], q_ref_prev[2]);
    const Quaternion q_cur(q_ref_cur[3], q_ref_cur[0], q_ref_cur[1], q_ref_cur[2]);
    const Quaternion e = q_gyro.conjugate() * q_prev.conjugate() * q_cur;
    const T e_array[4] = {e.w(), e.x(), e.y(), e.z()};
    T angle_axis[3];
    ceres::QuaternionToAngleAxis(e_array, angle_axis);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> r(angle_axis);
    Eigen::Map<Eigen::Matrix<T, 3, 1>> whitened(residual);
    whitened = sqrt_information_.cast<T>() * r;
    return true;
  }

  static ceres::CostFunction* create(const GyroInterval& interval) {
    return new ceres::AutoDiffCostFunction<GyroRotation, 3, 4, 4, 3>(new GyroRotation(interval));
  }

 private:
  Eigen::Quaterniond q_prev_cur_;
  Eigen::Matrix3d J_;
  Eigen::Matrix3d sqrt_information_;
};

}  // namespace

BundleAdjustmentReport bundle_adjust(std::vector<Track>& tracks, std::vector<CameraFromReference>& poses,
                                     int reference, int scale_frame, const SfmOptions& options,
                                     const std::vector<GyroInterval>& gyro) {
  // Parameters: each camera's pose in the reference frame, so fixing a position fixes the scale.
  const std::size_t n = poses.size();
  std::vector<Eigen::Quaterniond> q(n);
  std::vector<Eigen::Vector3d> p(n);
  for (std::size_t i = 0; i < n; ++i) {
    q[i] = Eigen::Quaterniond(poses[i].R.transpose()).normalized();
    p[i] = -poses[i].R.transpose() * poses[i].t;
  }
  ceres::Problem problem;
  BundleAdjustmentReport report;
  std::vector<ceres::ResidualBlockId> reprojection_blocks;
  for (Track& track : tracks) {
    if (!track.triangulated) continue;
    for (const auto& [f, xy] : track.observations) {
      reprojection_blocks.push_back(problem.AddResidualBlock(NormalizedReprojection::create(xy), nullptr,
                                                             q[f].coeffs().data(), p[f].data(), track.point.data()));
      ++report.residuals;
    }
  }
  if (report.residuals == 0) return report;
  Eigen::Vector3d bias_correction = Eigen::Vector3d::Zero();
  for (std::size_t k = 1; k < n && !gyro.empty(); ++k)
    problem.AddResidualBlock(GyroRotation::create(gyro[k - 1]), nullptr, q[k - 1].coeffs().data(),
                             q[k].coeffs().data(), bias_correction.data());
  if (!gyro.empty() && !options.estimate_gyro_bias) problem.SetParameterBlockConstant(bias_correction.data());
  for (std::size_t i = 0; i < n; ++i) {
    if (!problem.HasParameterBlock(q[i].coeffs().data())) continue;
    problem.SetManifold(q[i].coeffs().data(), new ceres::EigenQuaternionManifold());
  }
  if (problem.HasParameterBlock(q[reference].coeffs().data())) {
    problem.SetParameterBlockConstant(q[reference].coeffs().data());
    problem.SetParameterBlockConstant(p[reference].data());
  }
  // Only the distance of the scale frame holds the scale: its direction from the reference was
  // one pair's estimate (under a biased gyroscope rotation, if given) and the window improves it.
  if (problem.HasParameterBlock(p[scale_frame].data()) && scale_frame != reference)
    problem.SetManifold(p[scale_frame].data(), new ceres::SphereManifold<3>());

  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_SCHUR;
  solver.max_num_iterations = options.ba_max_iterations;
  solver.num_threads = 1;
  solver.function_tolerance = 1e-12;
  solver.gradient_tolerance = 1e-14;
  solver.parameter_tolerance = 1e-12;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);

  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Matrix3d R_ref_cam = q[i].normalized().toRotationMatrix();
    poses[i].R = R_ref_cam.transpose();
    poses[i].t = -R_ref_cam.transpose() * p[i];
  }
  report.gyro_bias_correction = bias_correction;
  // The re-projection part of the final cost (Ceres' cost is half the sum of squared residuals).
  double reprojection_cost = 0;
  ceres::Problem::EvaluateOptions evaluate;
  evaluate.residual_blocks = reprojection_blocks;
  problem.Evaluate(evaluate, &reprojection_cost, nullptr, nullptr, nullptr);
  report.rms_px = std::sqrt(2 * reprojection_cost / report.residuals) * options.focal_px;
  report.usable = summary.IsSolutionUsable() && std::isfinite(report.rms_px) &&
                  report.rms_px <= options.max_reprojection_rms_px;
  return report;
}

}  // namespace es::vio::sfm_detail
