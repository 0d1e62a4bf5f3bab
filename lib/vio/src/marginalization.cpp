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
  // Pivoted Cholesky (LAPACK's dpstf2): at each step the largest diagonal of the updated remainder
  // is the pivot, so when it falls below eps the whole remainder does (a PSD matrix has
  // |a_ij| <= sqrt(a_ii a_jj)) and the factor stops at the numerical rank. About a tenth of the
  // work of an eigen-decomposition at the ~150 tangent dimensions of a window.
  const int n = static_cast<int>(A.rows());
  // S: the permuted remainder, only its lower triangle kept up to date. L = R^T, column by column.
  Eigen::MatrixXd S = A;
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n, n);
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
      // Symmetric swap of k and pivot, on the lower triangle only.
      std::swap(S(k, k), S(pivot, pivot));
      for (int j = k + 1; j < pivot; ++j) std::swap(S(j, k), S(pivot, j));
      for (int i = pivot + 1; i < n; ++i) std::swap(S(i, k), S(i, pivot));
      L.row(k).head(k).swap(L.row(pivot).head(k));
      std::swap(column[k], column[pivot]);
    }
    const double rkk = std::sqrt(S(k, k));
    L(k, k) = rkk;
    L.col(k).tail(n - k - 1) = S.col(k).tail(n - k - 1) / rkk;
    for (int j = k + 1; j < n; ++j) S.col(j).tail(n - j) -= L(j, k) * L.col(k).tail(n - j);
  }
  // J0 = R P: the permuted columns back in place. r0 solves R11^T r0 = (P b).head(rank).
  J0.setZero(rank, n);
  Eigen::VectorXd Pb(n);
  for (int c = 0; c < n; ++c) {
    J0.col(column[c]) = L.row(c).head(rank).transpose();
    Pb(c) = b(column[c]);
  }
  r0 = L.topLeftCorner(rank, rank).triangularView<Eigen::Lower>().solve(Pb.head(rank));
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
  entries_.push_back({std::move(factor), std::move(loss), std::move(blocks), nullptr});
}

bool Marginalizer::add_prior(std::shared_ptr<const MarginalizationPrior> prior,
                             const std::vector<const double*>& leaving) {
  std::vector<int> drop;
  for (std::size_t b = 0; b < prior->blocks.size(); ++b)
    if (std::find(leaving.begin(), leaving.end(), prior->blocks[b]) != leaving.end()) drop.push_back(static_cast<int>(b));
  add_factor(std::make_unique<PriorFactor>(prior), nullptr, prior->blocks, drop);
  entries_.back().prior = std::move(prior);
  return !drop.empty();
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
    Eigen::MatrixXd H;  // leaf x leaf
    Eigen::VectorXd g;
    std::vector<int> offsets;               // the dense blocks it couples to, as first met
    std::vector<Eigen::MatrixXd> coupling;  // leaf x each of those blocks
    Eigen::MatrixXd& coupling_to(int offset, int rows, int cols) {
      for (std::size_t i = 0; i < offsets.size(); ++i)
        if (offsets[i] == offset) return coupling[i];
      offsets.push_back(offset);
      coupling.push_back(Eigen::MatrixXd::Zero(rows, cols));
      return coupling.back();
    }
  };
  std::vector<Leaf> leaves(blocks.size());  // used at the leaves' ids
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(total, total);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(total);
  // Adds one entry's normal-equation blocks, H_ab(a, b) = J_a^T J_b and g_a(a) = J_a^T r over its
  // blocks' tangents, into the leaves' blocks or the dense H and g.
  auto accumulate = [&](std::size_t ei, const auto& H_ab, const auto& g_a) {
    const std::vector<int>& id = ids[ei];
    for (std::size_t a = 0; a < id.size(); ++a) {
      const Block& block_a = blocks[id[a]];
      const int ta = tangent_size_of(block_a.size);
      if (block_a.leaf) {
        Leaf& leaf = leaves[id[a]];
        if (leaf.H.size() == 0) {
          leaf.H = Eigen::MatrixXd::Zero(ta, ta);
          leaf.g = Eigen::VectorXd::Zero(ta);
        }
        leaf.H.noalias() += H_ab(a, a);
        leaf.g.noalias() += g_a(a);
        for (std::size_t b = 0; b < id.size(); ++b) {
          if (b == a) continue;  // no other leaf shares the factor, so every other block is dense
          const Block& block_b = blocks[id[b]];
          leaf.coupling_to(block_b.offset, ta, tangent_size_of(block_b.size)).noalias() += H_ab(a, b);
        }
        continue;
      }
      const int oa = block_a.offset;
      g.segment(oa, ta).noalias() += g_a(a);
      for (std::size_t b = 0; b < id.size(); ++b) {
        const Block& block_b = blocks[id[b]];
        if (block_b.leaf) continue;
        H.block(oa, block_b.offset, ta, tangent_size_of(block_b.size)).noalias() += H_ab(a, b);
      }
    }
  };
  // A factor's Jacobians and residual, reused from one factor to the next.
  std::vector<RowMajorMatrix> J;
  std::vector<double*> J_ptr;
  std::vector<Eigen::MatrixXd> Jt;
  Eigen::VectorXd r;
  for (std::size_t ei = 0; ei < entries_.size(); ++ei) {
    const Entry& e = entries_[ei];
    if (e.prior && e.prior->H0.size() > 0) {
      // An earlier prior, from its normal equations: J = J0 D and r = r0 + J0 dx give
      // J^T J = D^T H0 D and J^T r = D^T (g0 + H0 dx), D the identity but for each pose's
      // rotation, where it is Jr^-1 (as in PriorFactor::Evaluate).
      const MarginalizationPrior& p = *e.prior;
      std::vector<int> offset(p.blocks.size()), tangent(p.blocks.size());
      Eigen::VectorXd dx(p.tangent_size());
      for (std::size_t b = 0, o = 0; b < p.blocks.size(); ++b) {
        offset[b] = static_cast<int>(o);
        tangent[b] = tangent_size_of(p.sizes[b]);
        dx.segment(o, tangent[b]) = block_minus(e.blocks[b], p.x0[b].data(), p.sizes[b]);
        o += tangent[b];
      }
      Eigen::MatrixXd Hp = p.H0;
      Eigen::VectorXd gp = p.g0 + p.H0 * dx;
      for (std::size_t b = 0; b < p.blocks.size(); ++b) {
        if (p.sizes[b] != kPoseSize) continue;
        const int o = offset[b] + 3;
        const Eigen::Matrix3d Jinv = so3_right_jacobian(dx.segment<3>(o)).inverse();
        Hp.middleCols(o, 3) = Hp.middleCols(o, 3) * Jinv;
        Hp.middleRows(o, 3) = Jinv.transpose() * Hp.middleRows(o, 3);
        gp.segment<3>(o) = Jinv.transpose() * gp.segment<3>(o);
      }
      accumulate(
          ei, [&](std::size_t a, std::size_t b) { return Hp.block(offset[a], offset[b], tangent[a], tangent[b]); },
          [&](std::size_t a) { return gp.segment(offset[a], tangent[a]); });
      continue;
    }
    const int rows = e.factor->num_residuals();
    const std::vector<int32_t>& sizes = e.factor->parameter_block_sizes();
    J.resize(sizes.size());
    J_ptr.resize(sizes.size());
    Jt.resize(sizes.size());
    for (std::size_t k = 0; k < sizes.size(); ++k) {
      J[k].resize(rows, sizes[k]);
      J_ptr[k] = J[k].data();
    }
    r.resize(rows);
    e.factor->Evaluate(e.blocks.data(), r.data(), J_ptr.data());
    double weight = 1.0;
    if (e.loss) {
      // Iteratively reweighted least squares: the robust loss as a weight sqrt(rho'(|r|^2)).
      double rho[3];
      e.loss->Evaluate(r.squaredNorm(), rho);
      weight = std::sqrt(std::max(rho[1], 0.0));
    }
    r *= weight;
    for (std::size_t k = 0; k < sizes.size(); ++k) Jt[k] = weight * J[k].leftCols(tangent_size_of(sizes[k]));
    accumulate(
        ei, [&](std::size_t a, std::size_t b) { return Jt[a].transpose() * Jt[b]; },
        [&](std::size_t a) { return Jt[a].transpose() * r; });
  }

  // Step 1: each leaf out of the dense blocks it couples to, H -= C^T Hll^+ C, g -= C^T Hll^+ gl,
  // with C the leaf's couplings side by side: one product, then scattered into H.
  for (const Leaf& leaf : leaves) {
    if (leaf.H.size() == 0) continue;
    const int t = static_cast<int>(leaf.H.rows());
    Eigen::MatrixXd H_inv;
    if (t == 1) {
      H_inv.setConstant(1, 1, leaf.H(0, 0) > 1e-8 ? 1.0 / leaf.H(0, 0) : 0.0);  // an inverse depth
    } else {
      H_inv = symmetric_pseudo_inverse(leaf.H, 1e-8);
    }
    std::vector<int> column(leaf.offsets.size());
    int width = 0;
    for (std::size_t i = 0; i < leaf.offsets.size(); ++i) {
      column[i] = width;
      width += static_cast<int>(leaf.coupling[i].cols());
    }
    Eigen::MatrixXd C(t, width);
    for (std::size_t i = 0; i < leaf.offsets.size(); ++i) C.middleCols(column[i], leaf.coupling[i].cols()) = leaf.coupling[i];
    const Eigen::MatrixXd CT_Hinv = C.transpose() * H_inv;
    Eigen::MatrixXd update(width, width);
    if (t == 1) {
      // An inverse depth: an outer product, column by column (a general product is slower at k = 1).
      for (int c = 0; c < width; ++c) update.col(c) = CT_Hinv.col(0) * C(0, c);
    } else {
      update.noalias() = CT_Hinv * C;
    }
    const Eigen::VectorXd g_update = CT_Hinv * leaf.g;
    for (std::size_t i = 0; i < leaf.offsets.size(); ++i) {
      const int wi = static_cast<int>(leaf.coupling[i].cols());
      g.segment(leaf.offsets[i], wi) -= g_update.segment(column[i], wi);
      for (std::size_t j = 0; j < leaf.offsets.size(); ++j) {
        const int wj = static_cast<int>(leaf.coupling[j].cols());
        H.block(leaf.offsets[i], leaf.offsets[j], wi, wj) -= update.block(column[i], column[j], wi, wj);
      }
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
  prior->H0 = 0.5 * (A + A.transpose());
  prior->g0 = b;
  factor_prior(prior->H0, prior->g0, 1e-8, prior->J0, prior->r0);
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
