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
  add_factor(factor.get(), loss.get(), std::move(blocks), drop);
  entries_.back().owned_factor = std::move(factor);
  entries_.back().owned_loss = std::move(loss);
}

void Marginalizer::add_factor(const ceres::CostFunction* factor, const ceres::LossFunction* loss,
                              std::vector<double*> blocks, const std::vector<int>& drop) {
  for (int index : drop) {
    if (std::find(dropped_.begin(), dropped_.end(), blocks[index]) == dropped_.end()) dropped_.push_back(blocks[index]);
  }
  Entry entry;
  entry.factor = factor;
  entry.loss = loss;
  entry.blocks = std::move(blocks);
  entries_.push_back(std::move(entry));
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

namespace {

// The steps of Marginalizer::marginalize, in order.

/// A parameter block as the marginalizer sees it.
struct Block {
  double* data;
  int size;
  std::vector<int> entries;  // the factors that touch it
  bool dropped = false, leaf = false;
  int offset = -1;  // in the dense matrix of the second step; -1 for leaves
};

/// Every block once, in the order the factors name them; ids[e][k] is entry e's k-th block.
/// m and n: the tangent sizes of the dense dropped blocks and of the kept ones.
struct Layout {
  std::vector<Block> blocks;
  std::vector<std::vector<int>> ids;
  std::vector<int> dropped;
  int m = 0, n = 0;
};

Layout index_blocks(const std::vector<Marginalizer::Entry>& entries, const std::vector<double*>& dropped) {
  Layout layout;
  std::vector<Block>& blocks = layout.blocks;
  std::unordered_map<const double*, int> id_of;
  layout.ids.resize(entries.size());
  for (std::size_t e = 0; e < entries.size(); ++e) {
    for (std::size_t k = 0; k < entries[e].blocks.size(); ++k) {
      double* data = entries[e].blocks[k];
      const auto [it, added] = id_of.emplace(data, static_cast<int>(blocks.size()));
      if (added) blocks.push_back({data, entries[e].factor->parameter_block_sizes()[k], {}});
      blocks[it->second].entries.push_back(static_cast<int>(e));
      layout.ids[e].push_back(it->second);
    }
  }
  for (const double* data : dropped) {
    layout.dropped.push_back(id_of.at(data));
    blocks[layout.dropped.back()].dropped = true;
  }
  return layout;
}

/// Two steps of elimination. Leaves are dropped blocks that share no factor with one another (a
/// landmark's inverse depth): their Hessian is block diagonal, so each is eliminated on its own,
/// touching only the few blocks its factors name. The other dropped blocks (the oldest frame's
/// states) are then eliminated on a matrix of their own size plus the kept blocks', never on one
/// that also holds every landmark. Greedy by how few factors touch a block, so that the many
/// landmarks, not the one pose they all share, become the leaves.
void choose_leaves(Layout& layout) {
  std::vector<Block>& blocks = layout.blocks;
  std::vector<int> by_degree = layout.dropped;
  std::stable_sort(by_degree.begin(), by_degree.end(),
                   [&](int a, int b) { return blocks[a].entries.size() < blocks[b].entries.size(); });
  for (const int id : by_degree) {
    bool shares_with_leaf = false;
    for (const int e : blocks[id].entries)
      for (const int other : layout.ids[e]) shares_with_leaf = shares_with_leaf || (other != id && blocks[other].leaf);
    blocks[id].leaf = !shares_with_leaf;
  }
}

/// Dense order of the second step: the non-leaf dropped blocks, then the kept ones.
void assign_offsets(Layout& layout) {
  int total = 0;
  for (const int id : layout.dropped) {
    Block& block = layout.blocks[id];
    if (block.leaf) continue;
    block.offset = total;
    total += tangent_size_of(block.size);
  }
  layout.m = total;
  for (Block& block : layout.blocks) {
    if (block.dropped) continue;
    block.offset = total;
    total += tangent_size_of(block.size);
  }
  layout.n = total - layout.m;
}

/// A leaf's own diagonal block, gradient and couplings to the dense blocks.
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

/// Normal equations at the current values, in the tangent spaces: H and g over the dense blocks;
/// the leaves' own blocks at the leaves' ids.
struct NormalEquations {
  explicit NormalEquations(const Layout& layout)
      : leaves(layout.blocks.size()),
        H(Eigen::MatrixXd::Zero(layout.m + layout.n, layout.m + layout.n)),
        g(Eigen::VectorXd::Zero(layout.m + layout.n)) {}
  std::vector<Leaf> leaves;
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
};

/// Adds one entry's normal-equation blocks over its blocks' tangents into the leaves' blocks or the
/// dense H and g: add_H(a, b, dst) does dst += J_a^T J_b, add_g(a, dst) dst += J_a^T r.
template <class HBlocks, class GBlocks>
void accumulate(const Layout& layout, std::size_t ei, const HBlocks& add_H, const GBlocks& add_g, NormalEquations& eq) {
  const std::vector<Block>& blocks = layout.blocks;
  const std::vector<int>& id = layout.ids[ei];
  for (std::size_t a = 0; a < id.size(); ++a) {
    const Block& block_a = blocks[id[a]];
    const int ta = tangent_size_of(block_a.size);
    if (block_a.leaf) {
      Leaf& leaf = eq.leaves[id[a]];
      if (leaf.H.size() == 0) {
        leaf.H = Eigen::MatrixXd::Zero(ta, ta);
        leaf.g = Eigen::VectorXd::Zero(ta);
      }
      add_H(a, a, leaf.H);
      add_g(a, leaf.g);
      for (std::size_t b = 0; b < id.size(); ++b) {
        if (b == a) continue;  // no other leaf shares the factor, so every other block is dense
        const Block& block_b = blocks[id[b]];
        add_H(a, b, leaf.coupling_to(block_b.offset, ta, tangent_size_of(block_b.size)));
      }
      continue;
    }
    const int oa = block_a.offset;
    add_g(a, eq.g.segment(oa, ta));
    for (std::size_t b = 0; b < id.size(); ++b) {
      const Block& block_b = blocks[id[b]];
      if (block_b.leaf) continue;
      add_H(a, b, eq.H.block(oa, block_b.offset, ta, tangent_size_of(block_b.size)));
    }
  }
}

/// An earlier prior, from its normal equations: J = J0 D and r = r0 + J0 dx give
/// J^T J = D^T H0 D and J^T r = D^T (g0 + H0 dx), D the identity but for each pose's
/// rotation, where it is Jr^-1 (as in PriorFactor::Evaluate).
void add_prior_entry(const Layout& layout, std::size_t ei, const Marginalizer::Entry& e, NormalEquations& eq) {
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
      layout, ei,
      [&](std::size_t a, std::size_t b, Eigen::Ref<Eigen::MatrixXd> dst) {
        dst += Hp.block(offset[a], offset[b], tangent[a], tangent[b]);
      },
      [&](std::size_t a, Eigen::Ref<Eigen::VectorXd> dst) { dst += gp.segment(offset[a], tangent[a]); }, eq);
}

/// A factor's Jacobians and residual, reused from one factor to the next.
struct FactorScratch {
  std::vector<RowMajorMatrix> J;
  std::vector<double*> J_ptr;
  std::vector<Eigen::MatrixXd> Jt;
  Eigen::VectorXd r;
};

/// A factor, evaluated at the current values (a robust loss as its IRLS weight).
void add_factor_entry(const Layout& layout, std::size_t ei, const Marginalizer::Entry& e, FactorScratch& s,
                      NormalEquations& eq) {
  const int rows = e.factor->num_residuals();
  const std::vector<int32_t>& sizes = e.factor->parameter_block_sizes();
  s.J.resize(sizes.size());
  s.J_ptr.resize(sizes.size());
  s.Jt.resize(sizes.size());
  for (std::size_t k = 0; k < sizes.size(); ++k) {
    s.J[k].resize(rows, sizes[k]);
    s.J_ptr[k] = s.J[k].data();
  }
  s.r.resize(rows);
  e.factor->Evaluate(e.blocks.data(), s.r.data(), s.J_ptr.data());
  double weight = 1.0;
  if (e.loss) {
    // Iteratively reweighted least squares: the robust loss as a weight sqrt(rho'(|r|^2)).
    double rho[3];
    e.loss->Evaluate(s.r.squaredNorm(), rho);
    weight = std::sqrt(std::max(rho[1], 0.0));
  }
  s.r *= weight;
  for (std::size_t k = 0; k < sizes.size(); ++k) s.Jt[k] = weight * s.J[k].leftCols(tangent_size_of(sizes[k]));
  if (rows == 2) {
    // A reprojection: every entry of J_a^T J_b and J_a^T r is a sum of two products, which has one
    // value in any order, so explicit loops straight into the blocks give Eigen's products bit for
    // bit without their dynamic dispatch (the marginalization's ~100 factors per keyframe).
    accumulate(
        layout, ei,
        [&](std::size_t a, std::size_t b, Eigen::Ref<Eigen::MatrixXd> dst) {
          const Eigen::MatrixXd &A = s.Jt[a], &B = s.Jt[b];
          for (Eigen::Index j = 0; j < B.cols(); ++j) {
            const double b0 = B(0, j), b1 = B(1, j);
            for (Eigen::Index i = 0; i < A.cols(); ++i) dst(i, j) += A(0, i) * b0 + A(1, i) * b1;
          }
        },
        [&](std::size_t a, Eigen::Ref<Eigen::VectorXd> dst) {
          const Eigen::MatrixXd& A = s.Jt[a];
          for (Eigen::Index i = 0; i < A.cols(); ++i) dst(i) += A(0, i) * s.r(0) + A(1, i) * s.r(1);
        },
        eq);
    return;
  }
  accumulate(
      layout, ei,
      [&](std::size_t a, std::size_t b, Eigen::Ref<Eigen::MatrixXd> dst) {
        dst.noalias() += s.Jt[a].transpose() * s.Jt[b];
      },
      [&](std::size_t a, Eigen::Ref<Eigen::VectorXd> dst) { dst.noalias() += s.Jt[a].transpose() * s.r; }, eq);
}

NormalEquations linearize(const std::vector<Marginalizer::Entry>& entries, const Layout& layout) {
  NormalEquations eq(layout);
  FactorScratch scratch;
  for (std::size_t ei = 0; ei < entries.size(); ++ei) {
    const Marginalizer::Entry& e = entries[ei];
    if (e.prior && e.prior->H0.size() > 0) {
      add_prior_entry(layout, ei, e, eq);
    } else {
      add_factor_entry(layout, ei, e, scratch, eq);
    }
  }
  return eq;
}

/// Step 1: each leaf out of the dense blocks it couples to, H -= C^T Hll^+ C, g -= C^T Hll^+ gl,
/// with C the leaf's couplings side by side: one product, then scattered into H.
void eliminate_leaves(NormalEquations& eq) {
  std::vector<double> c_h;  // an inverse depth's C^T h, reused
  for (const Leaf& leaf : eq.leaves) {
    if (leaf.H.size() == 0) continue;
    const int t = static_cast<int>(leaf.H.rows());
    std::vector<int> column(leaf.offsets.size());
    int width = 0;
    for (std::size_t i = 0; i < leaf.offsets.size(); ++i) {
      column[i] = width;
      width += static_cast<int>(leaf.coupling[i].cols());
    }
    if (t == 1) {
      // An inverse depth: with h = 1 / H_ll, H(r, c) -= (C_r h) C_c and g(r) -= (C_r h) g_l,
      // straight into H and g, column by column (the products a general C^T H^-1 C forms, without
      // its matrices: a product with an inner size of 1 is one multiplication in any order).
      const double h = leaf.H(0, 0) > 1e-8 ? 1.0 / leaf.H(0, 0) : 0.0;
      c_h.resize(width);
      for (std::size_t i = 0; i < leaf.offsets.size(); ++i)
        for (Eigen::Index r = 0; r < leaf.coupling[i].cols(); ++r) c_h[column[i] + r] = leaf.coupling[i](0, r) * h;
      for (std::size_t i = 0; i < leaf.offsets.size(); ++i) {
        const Eigen::Index wi = leaf.coupling[i].cols();
        const double* ci_h = &c_h[column[i]];
        for (Eigen::Index r = 0; r < wi; ++r) eq.g(leaf.offsets[i] + r) -= ci_h[r] * leaf.g(0);
        for (std::size_t j = 0; j < leaf.offsets.size(); ++j) {
          const Eigen::MatrixXd& Cj = leaf.coupling[j];
          for (Eigen::Index c = 0; c < Cj.cols(); ++c) {
            double* H_col = &eq.H(leaf.offsets[i], leaf.offsets[j] + c);
            const double cj = Cj(0, c);
            for (Eigen::Index r = 0; r < wi; ++r) H_col[r] -= ci_h[r] * cj;
          }
        }
      }
      continue;
    }
    const Eigen::MatrixXd H_inv = symmetric_pseudo_inverse(leaf.H, 1e-8);
    Eigen::MatrixXd C(t, width);
    for (std::size_t i = 0; i < leaf.offsets.size(); ++i) C.middleCols(column[i], leaf.coupling[i].cols()) = leaf.coupling[i];
    const Eigen::MatrixXd CT_Hinv = C.transpose() * H_inv;
    Eigen::MatrixXd update(width, width);
    update.noalias() = CT_Hinv * C;
    const Eigen::VectorXd g_update = CT_Hinv * leaf.g;
    for (std::size_t i = 0; i < leaf.offsets.size(); ++i) {
      const int wi = static_cast<int>(leaf.coupling[i].cols());
      eq.g.segment(leaf.offsets[i], wi) -= g_update.segment(column[i], wi);
      for (std::size_t j = 0; j < leaf.offsets.size(); ++j) {
        const int wj = static_cast<int>(leaf.coupling[j].cols());
        eq.H.block(leaf.offsets[i], leaf.offsets[j], wi, wj) -= update.block(column[i], column[j], wi, wj);
      }
    }
  }
}

/// Step 2: the Schur complement of the remaining (dense) dropped blocks onto the kept ones, A x = b.
void schur_complement(const NormalEquations& eq, int m, int n, Eigen::MatrixXd& A, Eigen::VectorXd& b) {
  A = eq.H.bottomRightCorner(n, n);
  b = eq.g.tail(n);
  if (m > 0) {
    const Eigen::MatrixXd Hmm_inv = symmetric_pseudo_inverse(eq.H.topLeftCorner(m, m), 1e-8);
    const Eigen::MatrixXd Hrm_Hmm_inv = eq.H.bottomLeftCorner(n, m) * Hmm_inv;
    A -= Hrm_Hmm_inv * eq.H.topRightCorner(m, n);
    b -= Hrm_Hmm_inv * eq.g.head(m);
  }
}

/// The prior over the kept blocks, renamed, at their current values.
std::shared_ptr<MarginalizationPrior> make_prior(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                                                 const Layout& layout,
                                                 const std::map<const double*, double*>& rename) {
  auto prior = std::make_shared<MarginalizationPrior>();
  prior->H0 = 0.5 * (A + A.transpose());
  prior->g0 = b;
  factor_prior(prior->H0, prior->g0, 1e-8, prior->J0, prior->r0);
  for (const Block& block : layout.blocks) {
    if (block.dropped) continue;
    const auto renamed = rename.find(block.data);
    prior->blocks.push_back(renamed == rename.end() ? block.data : renamed->second);
    prior->sizes.push_back(block.size);
    prior->x0.emplace_back(block.data, block.data + block.size);
  }
  return prior;
}

}  // namespace

std::shared_ptr<MarginalizationPrior> Marginalizer::marginalize(const std::map<const double*, double*>& rename) const {
  Layout layout = index_blocks(entries_, dropped_);
  if (layout.dropped.size() == layout.blocks.size()) return nullptr;
  choose_leaves(layout);
  assign_offsets(layout);
  NormalEquations eq = linearize(entries_, layout);
  eliminate_leaves(eq);
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  schur_complement(eq, layout.m, layout.n, A, b);
  return make_prior(A, b, layout, rename);
}

}  // namespace es::vio
