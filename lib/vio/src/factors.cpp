#include "es/vio/factors.hpp"

#include "es/core/so3.hpp"

namespace es::vio {

namespace {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

// Matrices of quaternion multiplication in [w, x, y, z] order: a * b = left(a) b = right(b) a.
Eigen::Matrix4d quat_left(const Eigen::Quaterniond& q) {
  Eigen::Matrix4d m;
  m(0, 0) = q.w();
  m.block<1, 3>(0, 1) = -q.vec().transpose();
  m.block<3, 1>(1, 0) = q.vec();
  m.block<3, 3>(1, 1) = q.w() * Mat3::Identity() + skew(q.vec());
  return m;
}

Eigen::Matrix4d quat_right(const Eigen::Quaterniond& q) {
  Eigen::Matrix4d m;
  m(0, 0) = q.w();
  m.block<1, 3>(0, 1) = -q.vec().transpose();
  m.block<3, 1>(1, 0) = q.vec();
  m.block<3, 3>(1, 1) = q.w() * Mat3::Identity() - skew(q.vec());
  return m;
}

}  // namespace

bool PoseManifold::Plus(const double* x, const double* delta, double* x_plus_delta) const {
  Eigen::Map<const Vec3> p(x);
  Eigen::Map<const Eigen::Quaterniond> q(x + 3);
  Eigen::Map<const Vec3> dp(delta), dq(delta + 3);
  Eigen::Map<Vec3> p_out(x_plus_delta);
  Eigen::Map<Eigen::Quaterniond> q_out(x_plus_delta + 3);
  p_out = p + dp;
  q_out = (q * quat_exp(dq)).normalized();
  return true;
}

bool PoseManifold::PlusJacobian(const double* x, double* jacobian) const {
  Eigen::Map<Eigen::Matrix<double, 7, 6, Eigen::RowMajor>> J(jacobian);
  J.setZero();
  J.topRows<6>().setIdentity();
  return true;
}

bool PoseManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  Eigen::Map<const Eigen::Quaterniond> qx(x + 3), qy(y + 3);
  Eigen::Map<Vec3> dp(y_minus_x), dq(y_minus_x + 3);
  dp = Eigen::Map<const Vec3>(y) - Eigen::Map<const Vec3>(x);
  dq = so3_log((qx.inverse() * qy).toRotationMatrix());
  return true;
}

bool PoseManifold::MinusJacobian(const double* x, double* jacobian) const {
  Eigen::Map<Eigen::Matrix<double, 6, 7, Eigen::RowMajor>> J(jacobian);
  J.setZero();
  J.leftCols<6>().setIdentity();
  return true;
}

ImuFactor::ImuFactor(const ImuPreintegration* preintegration, const Eigen::Vector3d& g_world)
    : pre_(preintegration),
      g_world_(g_world),
      covariance_(preintegration->covariance),
      // Whitening by the Cholesky factor of the information: |L^T r|^2 = r^T cov^-1 r.
      sqrt_info_(Eigen::LLT<Matrix15d>(preintegration->covariance.inverse()).matrixL().transpose()) {}

bool ImuFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const Vec3 Pi(parameters[0]);
  const Eigen::Quaterniond Qi(Eigen::Map<const Eigen::Quaterniond>(parameters[0] + 3));
  const Vec3 Vi(parameters[1]), Bai(parameters[1] + 3), Bgi(parameters[1] + 6);
  const Vec3 Pj(parameters[2]);
  const Eigen::Quaterniond Qj(Eigen::Map<const Eigen::Quaterniond>(parameters[2] + 3));
  const Vec3 Vj(parameters[3]), Baj(parameters[3] + 3), Bgj(parameters[3] + 6);

  const Matrix15d& sqrt_info = sqrt_info_;
  Eigen::Map<Vector15d> r(residuals);
  r = sqrt_info * pre_->evaluate(Pi, Qi, Vi, Bai, Bgi, Pj, Qj, Vj, Baj, Bgj, g_world_);
  if (!jacobians) return true;

  const double T = pre_->sum_dt;
  const Mat3 Ri_T = Qi.toRotationMatrix().transpose();
  const Mat3 dp_dba = pre_->jacobian.block<3, 3>(kP, kBa), dp_dbg = pre_->jacobian.block<3, 3>(kP, kBg);
  const Mat3 dq_dbg = pre_->jacobian.block<3, 3>(kR, kBg);
  const Mat3 dv_dba = pre_->jacobian.block<3, 3>(kV, kBa), dv_dbg = pre_->jacobian.block<3, 3>(kV, kBg);
  const Eigen::Quaterniond corrected_q = pre_->corrected_delta_q(Bgi);
  // Rotation residual 2 vec(m) with m = corrected_q^-1 Qi^-1 Qj.
  const Eigen::Quaterniond m = corrected_q.inverse() * Qi.inverse() * Qj;

  if (jacobians[0]) {
    Eigen::Map<Eigen::Matrix<double, 15, 7, Eigen::RowMajor>> J(jacobians[0]);
    J.setZero();
    J.block<3, 3>(kP, 0) = -Ri_T;
    J.block<3, 3>(kP, 3) = skew(Ri_T * (Pj - Pi - Vi * T - 0.5 * g_world_ * T * T));
    J.block<3, 3>(kR, 3) =
        -(quat_left(corrected_q.inverse()) * quat_right(Qi.inverse() * Qj)).bottomRightCorner<3, 3>();
    J.block<3, 3>(kV, 3) = skew(Ri_T * (Vj - Vi - g_world_ * T));
    J = sqrt_info * J;
  }
  if (jacobians[1]) {
    Eigen::Map<Eigen::Matrix<double, 15, 9, Eigen::RowMajor>> J(jacobians[1]);
    J.setZero();
    J.block<3, 3>(kP, 0) = -Ri_T * T;
    J.block<3, 3>(kP, 3) = -dp_dba;
    J.block<3, 3>(kP, 6) = -dp_dbg;
    J.block<3, 3>(kR, 6) = -quat_right(m).bottomRightCorner<3, 3>() * dq_dbg;
    J.block<3, 3>(kV, 0) = -Ri_T;
    J.block<3, 3>(kV, 3) = -dv_dba;
    J.block<3, 3>(kV, 6) = -dv_dbg;
    J.block<3, 3>(kBa, 3) = -Mat3::Identity();
    J.block<3, 3>(kBg, 6) = -Mat3::Identity();
    J = sqrt_info * J;
  }
  if (jacobians[2]) {
    Eigen::Map<Eigen::Matrix<double, 15, 7, Eigen::RowMajor>> J(jacobians[2]);
    J.setZero();
    J.block<3, 3>(kP, 0) = Ri_T;
    J.block<3, 3>(kR, 3) = quat_left(m).bottomRightCorner<3, 3>();
    J = sqrt_info * J;
  }
  if (jacobians[3]) {
    Eigen::Map<Eigen::Matrix<double, 15, 9, Eigen::RowMajor>> J(jacobians[3]);
    J.setZero();
    J.block<3, 3>(kV, 0) = Ri_T;
    J.block<3, 3>(kBa, 3) = Mat3::Identity();
    J.block<3, 3>(kBg, 6) = Mat3::Identity();
    J = sqrt_info * J;
  }
  return true;
}

ReprojectionFactor::ReprojectionFactor(const Observation& i, const Observation& j, const Eigen::Matrix3d& R_body_cam,
                                       const Eigen::Vector3d& p_body_cam, double sqrt_information)
    : i_(i), j_(j), R_bc_(R_body_cam), p_bc_(p_body_cam), sqrt_info_(sqrt_information) {}

bool ReprojectionFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const Vec3 Pi(parameters[0]);
  const Mat3 Ri = Eigen::Quaterniond(Eigen::Map<const Eigen::Quaterniond>(parameters[0] + 3)).toRotationMatrix();
  const Vec3 Pj(parameters[1]);
  const Mat3 Rj = Eigen::Quaterniond(Eigen::Map<const Eigen::Quaterniond>(parameters[1] + 3)).toRotationMatrix();
  const double inv_depth = parameters[2][0];
  const double td = parameters[3][0];

  const Vec3 vel_i(i_.velocity.x(), i_.velocity.y(), 0), vel_j(j_.velocity.x(), j_.velocity.y(), 0);
  const Vec3 pts_i = i_.point - (td - i_.td) * vel_i;
  const Vec3 pts_j = j_.point - (td - j_.td) * vel_j;
  const Vec3 cam_i = pts_i / inv_depth;
  const Vec3 body_i = R_bc_ * cam_i + p_bc_;
  const Vec3 world = Ri * body_i + Pi;
  const Vec3 body_j = Rj.transpose() * (world - Pj);
  const Vec3 cam_j = R_bc_.transpose() * (body_j - p_bc_);
  const double z = cam_j.z();
  Eigen::Map<Eigen::Vector2d> r(residuals);
  r = sqrt_info_ * (cam_j.head<2>() / z - pts_j.head<2>());
  if (!jacobians) return true;

  Eigen::Matrix<double, 2, 3> reduce;
  reduce << 1 / z, 0, -cam_j.x() / (z * z), 0, 1 / z, -cam_j.y() / (z * z);
  reduce *= sqrt_info_;
  const Mat3 Rcb_Rj_T = R_bc_.transpose() * Rj.transpose();
  // Shared by the first pose's and the depth's and td's Jacobians (negating a product's factor
  // negates the product exactly).
  const Mat3 Rcb_Rj_T_Ri = Rcb_Rj_T * Ri;
  if (jacobians[0]) {
    Eigen::Map<Eigen::Matrix<double, 2, 7, Eigen::RowMajor>> J(jacobians[0]);
    Eigen::Matrix<double, 3, 6> d;
    d.leftCols<3>() = Rcb_Rj_T;
    d.rightCols<3>() = -Rcb_Rj_T_Ri * skew(body_i);
    J.leftCols<6>() = reduce * d;
    J.col(6).setZero();
  }
  if (jacobians[1]) {
    Eigen::Map<Eigen::Matrix<double, 2, 7, Eigen::RowMajor>> J(jacobians[1]);
    Eigen::Matrix<double, 3, 6> d;
    d.leftCols<3>() = -Rcb_Rj_T;
    d.rightCols<3>() = R_bc_.transpose() * skew(body_j);
    J.leftCols<6>() = reduce * d;
    J.col(6).setZero();
  }
  const Mat3 cam_i_to_cam_j = Rcb_Rj_T_Ri * R_bc_;
  if (jacobians[2]) {
    Eigen::Map<Eigen::Vector2d> J(jacobians[2]);
    J = reduce * cam_i_to_cam_j * pts_i * (-1.0 / (inv_depth * inv_depth));
  }
  if (jacobians[3]) {
    Eigen::Map<Eigen::Vector2d> J(jacobians[3]);
    J = reduce * cam_i_to_cam_j * (-vel_i / inv_depth) + sqrt_info_ * vel_j.head<2>();
  }
  return true;
}

}  // namespace es::vio
