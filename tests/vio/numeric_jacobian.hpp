#pragma once
// Central-difference Jacobians of a Ceres cost function in the tangent spaces of its parameter
// blocks, and the analytic ones mapped through each manifold's PlusJacobian, for factor tests.
#include <memory>
#include <vector>

#include <ceres/ceres.h>
#include <Eigen/Core>

namespace es::vio::testing {

using DynMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Analytic tangent Jacobian of block `b` (residuals x tangent size).
inline DynMatrix analytic_tangent_jacobian(const ceres::CostFunction& f, std::vector<double*> blocks,
                                           const std::vector<const ceres::Manifold*>& manifolds, int b) {
  const int m = f.num_residuals();
  std::vector<DynMatrix> J(blocks.size());
  std::vector<double*> J_ptr(blocks.size());
  for (std::size_t k = 0; k < blocks.size(); ++k) {
    J[k].resize(m, f.parameter_block_sizes()[k]);
    J_ptr[k] = J[k].data();
  }
  Eigen::VectorXd r(m);
  f.Evaluate(blocks.data(), r.data(), J_ptr.data());
  const int ambient = f.parameter_block_sizes()[b];
  if (!manifolds[b]) return J[b];
  DynMatrix lift(ambient, manifolds[b]->TangentSize());
  manifolds[b]->PlusJacobian(blocks[b], lift.data());
  return J[b] * lift;
}

/// Numeric tangent Jacobian of block `b` by central differences of step h.
inline DynMatrix numeric_tangent_jacobian(const ceres::CostFunction& f, std::vector<double*> blocks,
                                          const std::vector<const ceres::Manifold*>& manifolds, int b,
                                          double h = 1e-6) {
  const int m = f.num_residuals();
  const int ambient = f.parameter_block_sizes()[b];
  const int tangent = manifolds[b] ? manifolds[b]->TangentSize() : ambient;
  const std::vector<double> x0(blocks[b], blocks[b] + ambient);
  DynMatrix J(m, tangent);
  for (int k = 0; k < tangent; ++k) {
    Eigen::VectorXd delta = Eigen::VectorXd::Zero(tangent), r_plus(m), r_minus(m);
    std::vector<double> x(ambient);
    for (int sign : {1, -1}) {
      delta(k) = sign * h;
      if (manifolds[b]) {
        manifolds[b]->Plus(x0.data(), delta.data(), x.data());
      } else {
        for (int a = 0; a < ambient; ++a) x[a] = x0[a] + delta(a);
      }
      std::vector<double*> perturbed = blocks;
      perturbed[b] = x.data();
      f.Evaluate(perturbed.data(), sign > 0 ? r_plus.data() : r_minus.data(), nullptr);
    }
    J.col(k) = (r_plus - r_minus) / (2 * h);
  }
  return J;
}

}  // namespace es::vio::testing
