#include <cmath>

#include <ceres/ceres.h>
#include <ceres/rotation.h>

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

}  // namespace

BundleAdjustmentReport bundle_adjust(std::vector<Track>& tracks, std::vector<CameraFromReference>& poses,
                                     int reference, int scale_frame, const SfmOptions& options) {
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
  for (Track& track : tracks) {
    if (!track.triangulated) continue;
    for (const auto& [f, xy] : track.observations) {
      problem.AddResidualBlock(NormalizedReprojection::create(xy), nullptr, q[f].coeffs().data(), p[f].data(),
                               track.point.data());
      ++report.residuals;
    }
  }
  if (report.residuals == 0) return report;
  for (std::size_t i = 0; i < n; ++i) {
    if (!problem.HasParameterBlock(q[i].coeffs().data())) continue;
    problem.SetManifold(q[i].coeffs().data(), new ceres::EigenQuaternionManifold());
  }
  if (problem.HasParameterBlock(q[reference].coeffs().data())) {
    problem.SetParameterBlockConstant(q[reference].coeffs().data());
    problem.SetParameterBlockConstant(p[reference].data());
  }
  if (problem.HasParameterBlock(p[scale_frame].data())) problem.SetParameterBlockConstant(p[scale_frame].data());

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
  // Ceres' cost is half the sum of squared residuals.
  report.rms_px = std::sqrt(2 * summary.final_cost / report.residuals) * options.focal_px;
  report.usable = summary.IsSolutionUsable() && std::isfinite(report.rms_px) &&
                  report.rms_px <= options.max_reprojection_rms_px;
  return report;
}

}  // namespace es::vio::sfm_detail
