// Visual-inertial alignment (VINS-Mono, Qin et al. 2018, section V-B): the SfM rotations fix the
// gyroscope bias, then the pre-integrated position and velocity deltas, chained from the first
// frame and written in the SfM frame c0, are linear in the first body velocity, the gravity vector
// and the metric scale.
#include "es/vio/initial_alignment.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/SVD>

#include "es/core/so3.hpp"

namespace es::vio {
namespace {

void require_preintegrations(const std::vector<AlignmentFrame>& frames) {
  for (std::size_t k = 1; k < frames.size(); ++k) {
    if (frames[k].preintegration == nullptr)
      throw std::invalid_argument("alignment frame " + std::to_string(k) + " has no pre-integration");
    if (!(frames[k].preintegration->sum_dt > 0))
      throw std::invalid_argument("alignment frame " + std::to_string(k) + " has an empty pre-integration");
  }
}

/// Two unit vectors spanning the plane orthogonal to g: the sphere |g| = const is tangent there.
Eigen::Matrix<double, 3, 2> tangent_basis(const Eigen::Vector3d& g) {
  const Eigen::Vector3d n = g.normalized();
  // The axis least aligned with g keeps the cross product far from zero.
  Eigen::Index least = 0;
  n.cwiseAbs().minCoeff(&least);
  const Eigen::Vector3d axis = Eigen::Vector3d::Unit(least);
  Eigen::Matrix<double, 3, 2> B;
  B.col(0) = n.cross(axis).normalized();
  B.col(1) = n.cross(B.col(0));
  return B;
}

/// The IMU's part of each frame's motion from the first, in c0 and without gravity: the
/// velocity gained, V_k = sum_{i<k} R_i dv_i, the position D_k = sum_{i<k} (V_i T_i + R_i dp_i),
/// and the time t_k = sum_{i<k} T_i.
struct ImuChain {
  std::vector<Eigen::Vector3d> V, D;
  std::vector<double> t;
};

ImuChain chain_imu(const std::vector<AlignmentFrame>& frames) {
  ImuChain c;
  c.V.push_back(Eigen::Vector3d::Zero());
  c.D.push_back(Eigen::Vector3d::Zero());
  c.t.push_back(0);
  for (std::size_t i = 0; i + 1 < frames.size(); ++i) {
    const ImuPreintegration& pre = *frames[i + 1].preintegration;
    const Eigen::Matrix3d& Ri = frames[i].R_c0_body;
    c.D.push_back(c.D.back() + c.V.back() * pre.sum_dt + Ri * pre.delta_p);
    c.V.push_back(c.V.back() + Ri * pre.delta_v);
    c.t.push_back(c.t.back() + pre.sum_dt);
  }
  return c;
}

/// The stacked linear system for x = [a, b, y, mu] (mu = 1/s, the SfM units per metre; a = mu P_0,
/// b = mu v_0, gravity g = g0 + G y / mu): every frame's SfM camera position on the metric curve
/// the IMU predicts, shrunk to SfM units,
///   a + t_k b + t_k^2/2 G y + (D_k + R_k p_bc + t_k^2/2 g0) mu = p_k,
/// from P_k = s p_k - R_k p_bc = P_0 + v_0 t_k + g t_k^2/2 + D_k; the velocities follow as
/// v_k = v_0 + g t_k + V_k. The SfM positions are the noisy side (a millimetre or more on event
/// frames), the IMU's chain is precise, so they are the regressand: with them as the regressor, as
/// in VINS-Mono's per-interval system where the scale multiplies frame-to-frame SfM displacements
/// of a centimetre, their error shrinks the scale (errors in variables: by a half on event frames,
/// since only the part of the motion that gravity, P_0 and v_0 cannot explain pins the scale).
struct LinearSystem {
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  int gravity_col = 6;
  int inverse_scale_col = 0;
};

LinearSystem build_system(const std::vector<AlignmentFrame>& frames, const ImuChain& imu,
                          const Eigen::Vector3d& p_body_cam, const Eigen::Vector3d& g0, const Eigen::MatrixXd& G) {
  const int n_frames = static_cast<int>(frames.size());
  LinearSystem sys;
  sys.inverse_scale_col = sys.gravity_col + static_cast<int>(G.cols());
  sys.A = Eigen::MatrixXd::Zero(3 * n_frames, sys.inverse_scale_col + 1);
  sys.b = Eigen::VectorXd::Zero(3 * n_frames);
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  for (int k = 0; k < n_frames; ++k) {
    const double t = imu.t[k];
    const int row = 3 * k;
    sys.A.block<3, 3>(row, 0) = I;
    sys.A.block<3, 3>(row, 3) = t * I;
    sys.A.block(row, sys.gravity_col, 3, G.cols()) = 0.5 * t * t * G;
    sys.A.block<3, 1>(row, sys.inverse_scale_col) = imu.D[k] + frames[k].R_c0_body * p_body_cam + 0.5 * t * t * g0;
    sys.b.segment<3>(row) = frames[k].p_c0_cam;
  }
  return sys;
}

struct LinearSolution {
  bool ok = false;
  std::string failure;
  Eigen::VectorXd x;
  double scale_relative_std = 0;  ///< of mu, which is the scale's to first order
};

/// Least squares by SVD on equilibrated columns (positions and a scale of any magnitude meet on
/// equal terms), with the rank and the scale's standard deviation from the residual.
LinearSolution solve(const LinearSystem& sys) {
  LinearSolution out;
  const Eigen::VectorXd norms = sys.A.colwise().norm().transpose();
  if ((norms.array() == 0).any() || sys.b.norm() == 0) {
    out.failure = "scale unobservable: the camera did not move";
    return out;
  }
  const Eigen::MatrixXd As = sys.A * norms.cwiseInverse().asDiagonal();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(As, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& S = svd.singularValues();
  if (S(S.size() - 1) < 1e-10 * S(0)) {
    std::ostringstream why;
    why << "scale unobservable: the motion has no acceleration (relative singular value "
        << S(S.size() - 1) / S(0) << ")";
    out.failure = why.str();
    return out;
  }
  const Eigen::VectorXd z = svd.solve(sys.b);
  out.x = z.cwiseQuotient(norms);
  const Eigen::Index dof = sys.A.rows() - sys.A.cols();
  const double sigma2 = (sys.b - sys.A * out.x).squaredNorm() / static_cast<double>(dof);
  const Eigen::VectorXd v_mu = svd.matrixV().row(sys.inverse_scale_col).transpose();
  const double var_z = sigma2 * v_mu.cwiseQuotient(S).squaredNorm();
  out.scale_relative_std = std::sqrt(var_z) / norms(sys.inverse_scale_col) / std::abs(out.x(sys.inverse_scale_col));
  out.ok = true;
  return out;
}

AlignmentResult fail(std::string why) {
  AlignmentResult r;
  r.failure = std::move(why);
  return r;
}

}  // namespace

Eigen::Vector3d estimate_gyro_bias_correction(const std::vector<AlignmentFrame>& frames) {
  require_preintegrations(frames);
  if (frames.size() < 2) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d reference_bg = frames[1].preintegration->linearized_bg;
  // J_k (bg - bg_k) ~= log(dq_k^-1 q_k) per interval, with J_k = d rotation / d bg; Gauss-Newton
  // on the first-order corrected rotations, a fixed few steps (it converges in one or two).
  Eigen::Vector3d correction = Eigen::Vector3d::Zero();
  for (int iteration = 0; iteration < 3; ++iteration) {
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    for (std::size_t k = 1; k < frames.size(); ++k) {
      const ImuPreintegration& pre = *frames[k].preintegration;
      const Eigen::Quaterniond q_sfm(frames[k - 1].R_c0_body.transpose() * frames[k].R_c0_body);
      const Eigen::Quaterniond q_imu = pre.corrected_delta_q(reference_bg + correction);
      const Eigen::Matrix3d J = pre.jacobian.block<3, 3>(kR, kBg);
      const Eigen::Vector3d r = so3_log((q_imu.inverse() * q_sfm).toRotationMatrix());
      H += J.transpose() * J;
      rhs += J.transpose() * r;
    }
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(H);
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 1e-12 * H.norm())) return Eigen::Vector3d::Zero();
    correction += ldlt.solve(rhs);
  }
  return correction;
}

AlignmentResult align_visual_inertial(const std::vector<AlignmentFrame>& frames, const Eigen::Vector3d& p_body_cam,
                                      const Eigen::Matrix3d& R_body_cam, double g_norm,
                                      const AlignmentOptions& options) {
  require_preintegrations(frames);
  if (frames.size() < 4) return fail("too few frames for the alignment: " + std::to_string(frames.size()) + " < 4");

  // Unconstrained gravity first: g = y.
  const ImuChain imu = chain_imu(frames);
  LinearSolution linear =
      solve(build_system(frames, imu, p_body_cam, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity()));
  if (!linear.ok) return fail(linear.failure);
  const int gravity_col = 6;
  const double scale = 1.0 / linear.x(linear.x.size() - 1);
  Eigen::Vector3d g = linear.x.segment<3>(gravity_col) * scale;
  AlignmentResult result;
  result.unrefined_gravity_norm = g.norm();
  result.unrefined_scale = scale;
  // Within two standard deviations of zero, 1/s has no sign: nothing here is worth refining.
  if (!(linear.scale_relative_std <= 0.5)) {
    std::ostringstream why;
    why << "scale unobservable: relative standard deviation " << linear.scale_relative_std
        << " of the unconstrained solve (too little acceleration)";
    return fail(why.str());
  }
  if (!(scale > 0) || !std::isfinite(scale)) return fail("non-positive scale " + std::to_string(scale) + " from the linear alignment");
  if (!(std::abs(g.norm() - g_norm) <= options.max_gravity_norm_error)) {
    std::ostringstream why;
    why << "implausible gravity: |g| = " << g.norm() << " m/s^2 against " << g_norm;
    return fail(why.str());
  }

  // Gravity on its sphere: g = g_norm * dir + B w, two unknowns, relinearized a few times.
  LinearSolution refined = linear;
  for (int iteration = 0; iteration < options.gravity_refinement_iterations; ++iteration) {
    const Eigen::Vector3d g0 = g.normalized() * g_norm;
    const Eigen::Matrix<double, 3, 2> B = tangent_basis(g0);
    refined = solve(build_system(frames, imu, p_body_cam, g0, B));
    if (!refined.ok) return fail(refined.failure);
    g = (g0 + B * refined.x.segment<2>(gravity_col) / refined.x(refined.x.size() - 1)).normalized() * g_norm;
  }

  result.scale = 1.0 / refined.x(refined.x.size() - 1);
  result.scale_relative_std = refined.scale_relative_std;
  if (!(result.scale > 0) || !std::isfinite(result.scale)) return fail("non-positive scale " + std::to_string(result.scale) + " after gravity refinement");
  if (!(refined.scale_relative_std <= options.max_scale_relative_std)) {
    std::ostringstream why;
    why << "scale unobservable: relative standard deviation " << refined.scale_relative_std << " > "
        << options.max_scale_relative_std << " (too little acceleration)";
    return fail(why.str());
  }
  result.gravity_c0 = g;
  const Eigen::Vector3d v0 = refined.x.segment<3>(3) * result.scale;
  for (std::size_t k = 0; k < frames.size(); ++k) result.velocities_c0.push_back(v0 + g * imu.t[k] + imu.V[k]);
  result.success = true;
  return result;
}

AlignedStates gravity_aligned_states(const std::vector<AlignmentFrame>& frames, const AlignmentResult& alignment,
                                     const Eigen::Vector3d& p_body_cam) {
  if (!alignment.success || alignment.velocities_c0.size() != frames.size() || frames.empty())
    throw std::invalid_argument("gravity_aligned_states needs a successful alignment of the same frames");
  AlignedStates out;
  // Gravity to -z, then the yaw of the first body taken out (it is unobservable; zero is VINS's
  // convention and keeps the world repeatable).
  const Eigen::Matrix3d tilt =
      Eigen::Quaterniond::FromTwoVectors(alignment.gravity_c0, -Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const double yaw = yaw_zyx(tilt * frames.front().R_c0_body);
  out.R_world_c0 = Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * tilt;
  auto body_position_c0 = [&](const AlignmentFrame& f) {
    return Eigen::Vector3d(alignment.scale * f.p_c0_cam - f.R_c0_body * p_body_cam);
  };
  const Eigen::Vector3d origin_c0 = body_position_c0(frames.front());
  for (std::size_t k = 0; k < frames.size(); ++k) {
    out.R_world_body.push_back(out.R_world_c0 * frames[k].R_c0_body);
    out.p_world_body.push_back(out.R_world_c0 * (body_position_c0(frames[k]) - origin_c0));
    out.v_world_body.push_back(out.R_world_c0 * alignment.velocities_c0[k]);
  }
  return out;
}

}  // namespace es::vio
