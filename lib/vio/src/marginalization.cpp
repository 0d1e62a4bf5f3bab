#include "es/vio/marginalization.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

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

void factor_prior(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, double eps, Eigen::MatrixXd& J0,
                  Eigen::VectorXd& r0) {
  // Pivoted Cholesky (LAPACK's dpstrf, unblocked): at each step the largest diagonal of the
  // updated remainder is the pivot, so when it falls below eps the whole remainder does (a PSD
  // matrix has |a_ij| <= sqrt(a_ii a_jj)) and the factor stops at the numerical rank. About a
  // tenth of the work of an eigen-decomposition at the ~150 tangent dimensions of a window.
  const int n = static_cast<int>(A.rows());
  Eigen::MatrixXd S = A;  // permuted; its trailing block holds the remainder
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(n, n);
  std::vector<int> column(n);  // column[c]: the original index of permuted column c
  for (int c = 0; c < n; ++c) column[c] = c;
  int rank = 0;
  for (; rank < n; ++rank) {
    const int k = rank;
    int pivot = k;
    for (int j = k + 1; j < n; ++j)
      if (S(j, j) > S(pivot, pivot)) pivot = j;
    if (!(S(pivot, pivot) > eps)) break;
    if (pivot != k) {
      S.row(k).swap(S.row(pivot));
      S.col(k).swap(S.col(pivot));
      R.col(k).swap(R.col(pivot));
      std::swap(column[k], column[pivot]);
    }
    const double rkk = std::sqrt(S(k, k));
    const int rest = n - k - 1;
    R(k, k) = rkk;
    R.row(k).tail(rest) = S.row(k).tail(rest) / rkk;
    S.bottomRightCorner(rest, rest).noalias() -= R.row(k).tail(rest).transpose() * R.row(k).tail(rest);
  }
  // J0 = R P: the permuted columns back in place. r0 solves R11^T r0 = (P b).head(rank).
  J0.setZero(rank, n);
  Eigen::VectorXd Pb(n);
  for (int c = 0; c < n; ++c) {
    J0.col(column[c]) = R.col(c).head(rank);
    Pb(c) = b(column[c]);
  }
  r0 = R.topLeftCorner(rank, rank).transpose().triangularView<Eigen::Lower>().solve(Pb.head(rank));
}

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
  // Every block once, in the order the factors name them; ids[e][k] is entry e's k-th block.
  struct Block {
    double* data;
    int size;
    std::vector<int> entries;  // the factors that touch it
    bool dropped = false, leaf = false;
    int offset = -1;  // in the dense matrix of the second step; -1 for leaves
  };
  std::vector<Block> blocks;
  std::unordered_map<const double*, int> id_of;
  std::vector<std::vector<int>> ids(entries_.size());
  for (std::size_t e = 0; e < entries_.size(); ++e) {
    for (std::size_t k = 0; k < entries_[e].blocks.size(); ++k) {
      double* data = entries_[e].blocks[k];
      const auto [it, added] = id_of.emplace(data, static_cast<int>(blocks.size()));
      if (added) blocks.push_back({data, entries_[e].factor->parameter_block_sizes()[k], {}});
      blocks[it->second].entries.push_back(static_cast<int>(e));
      ids[e].push_back(it->second);
    }
  }
  std::vector<int> dropped;
  for (const double* data : dropped_) {
    dropped.push_back(id_of.at(data));
    blocks[dropped.back()].dropped = true;
  }
  if (static_cast<std::size_t>(dropped.size()) == blocks.size()) return nullptr;

  // Two steps of elimination. Leaves are dropped blocks that share no factor with one another (a
  // landmark's inverse depth): their Hessian is block diagonal, so each is eliminated on its own,
  // touching only the few blocks its factors name. The other dropped blocks (the oldest frame's
  // states) are then eliminated on a matrix of their own size plus the kept blocks', never on one
  // that also holds every landmark. Greedy by how few factors touch a block, so that the many
  // landmarks, not the one pose they all share, become the leaves.
  std::vector<int> by_degree = dropped;
  std::stable_sort(by_degree.begin(), by_degree.end(),
                   [&](int a, int b) { return blocks[a].entries.size() < blocks[b].entries.size(); });
  for (const int id : by_degree) {
    bool shares_with_leaf = false;
    for (const int e : blocks[id].entries)
      for (const int other : ids[e]) shares_with_leaf = shares_with_leaf || (other != id && blocks[other].leaf);
    blocks[id].leaf = !shares_with_leaf;
  }
  // Dense order of the second step: the non-leaf dropped blocks, then the kept ones.
  int total = 0;
  for (const int id : dropped) {
    if (blocks[id].leaf) continue;
    blocks[id].offset = total;
    total += tangent_size_of(blocks[id].size);
  }
  const int m = total;
  for (Block& block : blocks) {
    if (block.dropped) continue;
    block.offset = total;
    total += tangent_size_of(block.size);
  }
  const int n = total - m;

  // Normal equations at the current values, in the tangent spaces: H and g over the dense blocks;
  // for each leaf its own diagonal block, gradient and couplings to the dense blocks.
  struct Leaf {
    Eigen::MatrixXd H;                        // leaf x leaf
    Eigen::VectorXd g;
    std::map<int, Eigen::MatrixXd> coupling;  // dense offset -> leaf x that block
  };
  std::vector<Leaf> leaves(blocks.size());  // used at the leaves' ids
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(total, total);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(total);
  for (std::size_t ei = 0; ei < entries_.size(); ++ei) {
    const Entry& e = entries_[ei];
    const int rows = e.factor->num_residuals();
    const std::vector<int32_t>& sizes = e.factor->parameter_block_sizes();
    std::vector<RowMajorMatrix> J(sizes.size());
    std::vector<double*> J_ptr(sizes.size());
    for (std::size_t k = 0; k < sizes.size(); ++k) {
      J[k].resize(rows, sizes[k]);
      J_ptr[k] = J[k].data();
    }
    Eigen::VectorXd r(rows);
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
      const Block& block_a = blocks[ids[ei][a]];
      const int ta = static_cast<int>(Jt[a].cols());
      if (block_a.leaf) {
        Leaf& leaf = leaves[ids[ei][a]];
        if (leaf.H.size() == 0) {
          leaf.H = Eigen::MatrixXd::Zero(ta, ta);
          leaf.g = Eigen::VectorXd::Zero(ta);
        }
        leaf.H += Jt[a].transpose() * Jt[a];
        leaf.g += Jt[a].transpose() * r;
        for (std::size_t b = 0; b < sizes.size(); ++b) {
          if (b == a) continue;  // no other leaf shares the factor, so every other block is dense
          Eigen::MatrixXd& C = leaf.coupling[blocks[ids[ei][b]].offset];
          if (C.size() == 0) C = Eigen::MatrixXd::Zero(ta, Jt[b].cols());
          C += Jt[a].transpose() * Jt[b];
        }
        continue;
      }
      const int oa = block_a.offset;
      g.segment(oa, ta) += Jt[a].transpose() * r;
      for (std::size_t b = 0; b < sizes.size(); ++b) {
        const Block& block_b = blocks[ids[ei][b]];
        if (block_b.leaf) continue;
        H.block(oa, block_b.offset, ta, Jt[b].cols()) += Jt[a].transpose() * Jt[b];
      }
    }
  }

  // Step 1: each leaf out of the dense blocks it couples to, H -= C^T Hll^+ C, g -= C^T Hll^+ gl.
  for (const Leaf& leaf : leaves) {
    if (leaf.H.size() == 0) continue;
    const Eigen::MatrixXd H_inv = symmetric_pseudo_inverse(leaf.H, 1e-8);
    for (const auto& [oa, Ca] : leaf.coupling) {
      const Eigen::MatrixXd CaT_Hinv = Ca.transpose() * H_inv;
      g.segment(oa, Ca.cols()) -= CaT_Hinv * leaf.g;
      for (const auto& [ob, Cb] : leaf.coupling) H.block(oa, ob, Ca.cols(), Cb.cols()) -= CaT_Hinv * Cb;
    }
  }

  // Step 2: the Schur complement of the remaining dropped blocks onto the kept ones.
  Eigen::MatrixXd A = H.bottomRightCorner(n, n);
  Eigen::VectorXd b = g.tail(n);
  if (m > 0) {
    const Eigen::MatrixXd Hmm_inv = symmetric_pseudo_inverse(H.topLeftCorner(m, m), 1e-8);
    const Eigen::MatrixXd Hrm_Hmm_inv = H.bottomLeftCorner(n, m) * Hmm_inv;
    A -= Hrm_Hmm_inv * H.topRightCorner(m, n);
    b -= Hrm_Hmm_inv * g.head(m);
  }

  auto prior = std::make_shared<MarginalizationPrior>();
  factor_prior(0.5 * (A + A.transpose()), b, 1e-8, prior->J0, prior->r0);
  for (const Block& block : blocks) {
    if (block.dropped) continue;
    const auto renamed = rename.find(block.data);
    prior->blocks.push_back(renamed == rename.end() ? block.data : renamed->second);
    prior->sizes.push_back(block.size);
    prior->x0.emplace_back(block.data, block.data + block.size);
  }
  return prior;
}

}  // namespace es::vio
