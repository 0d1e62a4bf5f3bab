#pragma once
// Marginalization of old states into a linear prior by the Schur complement (VINS-Mono's sliding
// window): every factor touching the dropped states is linearized at the current values, the
// dropped states are eliminated from the normal equations, and what is left is factored back into
// a residual r0 + J0 dx on the kept states, dx taken on each block's manifold.
//
// Blocks of 7 doubles are poses (PoseManifold tangent); every other block is Euclidean.
#include <map>
#include <memory>
#include <vector>

#include <ceres/ceres.h>
#include <Eigen/Core>

namespace es::vio {

/// The linear prior left after marginalization.
struct MarginalizationPrior {
  std::vector<double*> blocks;                 ///< kept parameter blocks (addresses in the estimator)
  std::vector<int> sizes;                      ///< ambient size of each
  std::vector<std::vector<double>> x0;         ///< linearization point of each
  Eigen::MatrixXd J0;                          ///< rows x sum of tangent sizes
  Eigen::VectorXd r0;
  /// The same prior's normal equations at x0, J0^T J0 and J0^T r0, when known (the marginalizer
  /// keeps them from the elimination). Marginalizing the prior again then costs O(n^2) instead of
  /// forming J^T J from J0 at O(n^3). Empty: taken from J0 and r0.
  Eigen::MatrixXd H0;
  Eigen::VectorXd g0;
  int tangent_size() const { return static_cast<int>(J0.cols()); }
};

/// Factors a symmetric positive semi-definite A and a b in its range as J0^T J0 = A, J0^T r0 = b,
/// with J0 of as many rows as A has eigen-directions above about eps (pivoted Cholesky).
void factor_prior(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, double eps, Eigen::MatrixXd& J0,
                  Eigen::VectorXd& r0);

/// dx of one block on its manifold: x - x0, or [p - p0, log(q0^-1 q)] for poses.
Eigen::VectorXd block_minus(const double* x, const double* x0, int size);

/// The prior as a Ceres cost function over MarginalizationPrior::blocks.
class PriorFactor : public ceres::CostFunction {
 public:
  explicit PriorFactor(std::shared_ptr<const MarginalizationPrior> prior);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  const MarginalizationPrior& prior() const { return *prior_; }

 private:
  std::shared_ptr<const MarginalizationPrior> prior_;
};

class Marginalizer {
 public:
  /// A factor touching dropped states; `drop` holds the indices (into `blocks`) of the dropped
  /// blocks. `loss` may be null. The marginalizer owns both.
  void add_factor(std::unique_ptr<ceres::CostFunction> factor, std::unique_ptr<ceres::LossFunction> loss,
                  std::vector<double*> blocks, const std::vector<int>& drop);
  /// The same for a factor and a loss (may be null) that the caller keeps alive until
  /// marginalize() has returned.
  void add_factor(const ceres::CostFunction* factor, const ceres::LossFunction* loss, std::vector<double*> blocks,
                  const std::vector<int>& drop);

  /// An earlier prior, of which the blocks in `leaving` are dropped (the others are carried over).
  /// Returns whether any of its blocks leaves. With the prior's H0 and g0 it is linearized from them.
  bool add_prior(std::shared_ptr<const MarginalizationPrior> prior, const std::vector<const double*>& leaving);

  /// Linearizes at the current block values and eliminates the dropped blocks. Kept blocks are
  /// renamed through `rename` (old address -> address after the window shifts; absent: same).
  /// Returns null when nothing is kept.
  std::shared_ptr<MarginalizationPrior> marginalize(const std::map<const double*, double*>& rename = {}) const;

  /// One factor or earlier prior held for marginalize() (whose steps, in marginalization.cpp, read it).
  struct Entry {
    const ceres::CostFunction* factor = nullptr;
    const ceres::LossFunction* loss = nullptr;
    std::unique_ptr<const ceres::CostFunction> owned_factor;  ///< factor, when the marginalizer owns it
    std::unique_ptr<const ceres::LossFunction> owned_loss;    ///< loss, likewise
    std::vector<double*> blocks;
    std::shared_ptr<const MarginalizationPrior> prior;  ///< set by add_prior
  };

 private:
  std::vector<Entry> entries_;
  std::vector<double*> dropped_;
};

}  // namespace es::vio
