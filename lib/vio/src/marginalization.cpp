#include "es/vio/marginalization.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "es/core/so3.hpp"
#include "es/vio/factors.hpp"

namespace es::vio {

namespace {

int tangent_size_of(int size) { return size == kPoseSize ? kPoseTangentSize : size; }

using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Pseudo-inverse of a symmetric matrix, dropping directions with eigenvalues below `eps`.
Eigen::MatrixXd symmetric_pseudo_inverse(const Eigen::MatrixXd& A, double eps) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (A + A.transpose()));
  const Eigen::VectorXd inv =
      (eig.eigenvalues().array() > eps).select(eig.eigenvalues().array().inverse(), 0.0);
  return eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
}

}  // namespace

Eigen::VectorXd block_minus(const double* x, const double* x0, int size) {
  if (size != kPoseSize) return Eigen::Map<const Eigen::VectorXd>(x, size) - Eigen::Map<const Eigen::VectorXd>(x0, size);
  Eigen::VectorXd d(kPoseTangentSize);
  PoseManifold().Minus(x, x0, d.data());
  return d;
}

PriorFactor::PriorFactor(std::shared_ptr<const MarginalizationPrior> prior) : prior_(std::move(prior)) {
  for (int size : prior_->sizes) mutable_parameter_block_sizes()->push_back(size);
  set_num_residuals(static_cast<int>(prior_->r0.size()));
}

bool PriorFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const MarginalizationPrior& p = *prior_;
  const int n = p.tangent_size();
  Eigen::VectorXd dx(n);
  std::vector<Eigen::Matrix3d> rotation_jacobians;
  for (std::size_t b = 0, offset = 0; b < p.blocks.size(); ++b) {
    const int size = p.sizes[b], tangent = tangent_size_of(size);
    dx.segment(offset, tangent) = block_minus(parameters[b], p.x0[b].data(), size);
    offset += tangent;
  }
  Eigen::Map<Eigen::VectorXd>(residuals, p.r0.size()) = p.r0 + p.J0 * dx;
  if (!jacobians) return true;
  for (std::size_t b = 0, offset = 0; b < p.blocks.size(); ++b) {
    const int size = p.sizes[b], tangent = tangent_size_of(size);
    if (jacobians[b]) {
      Eigen::Map<RowMajorMatrix> J(jacobians[b], p.r0.size(), size);
      J.setZero();
      J.leftCols(tangent) = p.J0.middleCols(offset, tangent);
      if (size == kPoseSize) {
        // d log(q0^-1 q exp(d)) / dd = Jr^-1 of that log.
        const Eigen::Vector3d theta = dx.segment<3>(offset + 3);
        J.middleCols(3, 3) = p.J0.middleCols(offset + 3, 3) * so3_right_jacobian(theta).inverse();
      }
    }
    offset += tangent;
  }
  return true;
}

void Marginalizer::add_factor(std::unique_ptr<ceres::CostFunction> factor, std::unique_ptr<ceres::LossFunction> loss,
                              std::vector<double*> blocks, const std::vector<int>& drop) {
  for (int index : drop) {
    if (std::find(dropped_.begin(), dropped_.end(), blocks[index]) == dropped_.end()) dropped_.push_back(blocks[index]);
  }
  entries_.push_back({std::move(factor), std::move(loss), std::move(blocks)});
}

std::shared_ptr<MarginalizationPrior> Marginalizer::marginalize(const std::map<const double*, double*>& rename) const {
  // Order: dropped blocks first, then kept blocks in the order the factors name them.
  std::vector<double*> order = dropped_;
  std::map<const double*, int> size_of;
  for (const Entry& e : entries_) {
    for (std::size_t k = 0; k < e.blocks.size(); ++k) {
      size_of[e.blocks[k]] = e.factor->parameter_block_sizes()[k];
      if (std::find(order.begin(), order.end(), e.blocks[k]) == order.end()) order.push_back(e.blocks[k]);
    }
  }
  std::map<const double*, int> offset_of;
  int total = 0, dropped_size = 0;
  for (std::size_t k = 0; k < order.size(); ++k) {
    offset_of[order[k]] = total;
    total += tangent_size_of(size_of[order[k]]);
    if (k + 1 == dropped_.size()) dropped_size = total;
  }
  if (total == dropped_size) return nullptr;

  // Normal equations of all factors at the current values, in the tangent spaces.
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(total, total);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(total);
  for (const Entry& e : entries_) {
    const int m = e.factor->num_residuals();
    const std::vector<int32_t>& sizes = e.factor->parameter_block_sizes();
    std::vector<RowMajorMatrix> J(sizes.size());
    std::vector<double*> J_ptr(sizes.size());
    for (std::size_t k = 0; k < sizes.size(); ++k) {
      J[k].resize(m, sizes[k]);
      J_ptr[k] = J[k].data();
    }
    Eigen::VectorXd r(m);
    e.factor->Evaluate(e.blocks.data(), r.data(), J_ptr.data());
    double weight = 1.0;
    if (e.loss) {
      // Iteratively reweighted least squares: the robust loss as a weight sqrt(rho'(|r|^2)).
      double rho[3];
      e.loss->Evaluate(r.squaredNorm(), rho);
      weight = std::sqrt(std::max(rho[1], 0.0));
    }
    r *= weight;
    std::vector<Eigen::MatrixXd> Jt(sizes.size());
    for (std::size_t k = 0; k < sizes.size(); ++k) Jt[k] = weight * J[k].leftCols(tangent_size_of(sizes[k]));
    for (std::size_t a = 0; a < sizes.size(); ++a) {
      const int oa = offset_of[e.blocks[a]];
      g.segment(oa, Jt[a].cols()) += Jt[a].transpose() * r;
      for (std::size_t b = 0; b < sizes.size(); ++b) {
        const int ob = offset_of[e.blocks[b]];
        H.block(oa, ob, Jt[a].cols(), Jt[b].cols()) += Jt[a].transpose() * Jt[b];
      }
    }
  }

  // Schur complement onto the kept states.
  const int m = dropped_size, n = total - dropped_size;
  const Eigen::MatrixXd Hmm_inv = symmetric_pseudo_inverse(H.topLeftCorner(m, m), 1e-8);
  const Eigen::MatrixXd Hrm = H.bottomLeftCorner(n, m);
  const Eigen::MatrixXd A = H.bottomRightCorner(n, n) - Hrm * Hmm_inv * Hrm.transpose();
  const Eigen::VectorXd b = g.tail(n) - Hrm * Hmm_inv * g.head(m);

  // A = V S V^T = J0^T J0 with J0 = S^1/2 V^T; r0 = S^-1/2 V^T b gives J0^T r0 = b.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (A + A.transpose()));
  const Eigen::ArrayXd s = eig.eigenvalues().array();
  const Eigen::VectorXd s_sqrt = (s > 1e-8).select(s.sqrt(), 0.0);
  const Eigen::VectorXd s_inv_sqrt = (s > 1e-8).select(s.sqrt().inverse(), 0.0);

  auto prior = std::make_shared<MarginalizationPrior>();
  prior->J0 = s_sqrt.asDiagonal() * eig.eigenvectors().transpose();
  prior->r0 = s_inv_sqrt.asDiagonal() * eig.eigenvectors().transpose() * b;
  for (std::size_t k = dropped_.size(); k < order.size(); ++k) {
    double* block = order[k];
    const int size = size_of[block];
    const auto renamed = rename.find(block);
    prior->blocks.push_back(renamed == rename.end() ? block : renamed->second);
    prior->sizes.push_back(size);
    prior->x0.emplace_back(block, block + size);
  }
  return prior;
}

}  // namespace es::vio
