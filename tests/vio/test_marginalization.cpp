// The marginalization prior against the full problem: exact on a linear problem, and equal to the
// Schur complement of independently assembled (numerically differentiated) normal equations on a
// small pose problem.
#include <gtest/gtest.h>

#include <map>
#include <random>

#include "es/core/so3.hpp"
#include "es/vio/factors.hpp"
#include "es/vio/marginalization.hpp"
#include "imu_test_trajectory.hpp"
#include "numeric_jacobian.hpp"

namespace es::vio {
namespace {

// r = A [x; y] - c over two Euclidean blocks of sizes 2 and 2 (or 2 and 1).
class LinearFactor : public ceres::CostFunction {
 public:
  LinearFactor(Eigen::MatrixXd A, Eigen::VectorXd c, int size_a, int size_b) : A_(std::move(A)), c_(std::move(c)) {
    mutable_parameter_block_sizes()->push_back(size_a);
    mutable_parameter_block_sizes()->push_back(size_b);
    set_num_residuals(static_cast<int>(c_.size()));
  }
  std::unique_ptr<LinearFactor> clone() const {
    return std::make_unique<LinearFactor>(A_, c_, parameter_block_sizes()[0], parameter_block_sizes()[1]);
  }
  bool Evaluate(double const* const* p, double* residuals, double** jacobians) const override {
    const int na = parameter_block_sizes()[0], nb = parameter_block_sizes()[1];
    Eigen::VectorXd x(na + nb);
    x << Eigen::Map<const Eigen::VectorXd>(p[0], na), Eigen::Map<const Eigen::VectorXd>(p[1], nb);
    Eigen::Map<Eigen::VectorXd>(residuals, c_.size()) = A_ * x - c_;
    using RM = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    if (jacobians && jacobians[0]) Eigen::Map<RM>(jacobians[0], c_.size(), na) = A_.leftCols(na);
    if (jacobians && jacobians[1]) Eigen::Map<RM>(jacobians[1], c_.size(), nb) = A_.rightCols(nb);
    return true;
  }

 private:
  Eigen::MatrixXd A_;
  Eigen::VectorXd c_;
};

std::unique_ptr<LinearFactor> random_factor(std::mt19937_64& rng, int rows, int na, int nb) {
  std::normal_distribution<double> n(0, 1);
  Eigen::MatrixXd A(rows, na + nb);
  Eigen::VectorXd c(rows);
  for (int i = 0; i < A.size(); ++i) A.data()[i] = n(rng);
  for (int i = 0; i < c.size(); ++i) c(i) = n(rng);
  return std::make_unique<LinearFactor>(A, c, na, nb);
}

void solve(ceres::Problem& problem) {
  ceres::Solver::Options options;
  options.max_num_iterations = 20;
  options.linear_solver_type = ceres::DENSE_QR;
  options.function_tolerance = 1e-16;
  options.gradient_tolerance = 1e-16;
  options.parameter_tolerance = 1e-16;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
}

TEST(Marginalization, LinearProblemKeepsTheFullSolution) {
  std::mt19937_64 rng(7);
  // x (dropped) - y - z chain, factors x-y (twice), y-z.
  double x[2] = {0.3, -0.2}, y[2] = {1.0, 0.5}, z[1] = {-0.4};
  auto f_xy1 = random_factor(rng, 3, 2, 2), f_xy2 = random_factor(rng, 2, 2, 2), f_yz = random_factor(rng, 3, 2, 1);

  double fx[2] = {x[0], x[1]}, fy[2] = {y[0], y[1]}, fz[1] = {z[0]};
  ceres::Problem::Options no_ownership;
  no_ownership.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem full(no_ownership);
  full.AddResidualBlock(f_xy1.get(), nullptr, fx, fy);
  full.AddResidualBlock(f_xy2.get(), nullptr, fx, fy);
  full.AddResidualBlock(f_yz.get(), nullptr, fy, fz);
  solve(full);

  Marginalizer marginalizer;
  marginalizer.add_factor(f_xy1->clone(), nullptr, {x, y}, {0});
  marginalizer.add_factor(f_xy2->clone(), nullptr, {x, y}, {0});
  const auto prior = marginalizer.marginalize();
  ASSERT_TRUE(prior);
  ASSERT_EQ(prior->blocks.size(), 1u);
  EXPECT_EQ(prior->blocks[0], y);
  ceres::Problem reduced(no_ownership);
  PriorFactor prior_factor(prior);
  reduced.AddResidualBlock(&prior_factor, nullptr, y);
  reduced.AddResidualBlock(f_yz.get(), nullptr, y, z);
  solve(reduced);
  EXPECT_NEAR(y[0], fy[0], 1e-6);
  EXPECT_NEAR(y[1], fy[1], 1e-6);
  EXPECT_NEAR(z[0], fz[0], 1e-6);
}

// `rows` residuals per factor: 2 takes the marginalizer's two-row (reprojection) path.
void expect_landmarks_give_the_dense_schur_complement(int rows) {
  // x (3, dropped) is shared by the dropped 1-d blocks l1..l3, which the marginalizer eliminates
  // one by one before x; y, z (2 each) are kept. Brute force: the dense Schur complement of all.
  std::mt19937_64 rng(11);
  double x[3] = {0.1, -0.2, 0.3}, l[3] = {0.5, 0.7, -0.4}, y[2] = {1.0, 2.0}, z[2] = {-1.0, 0.5};
  struct Use {
    double* a;
    int na;
    double* b;
    int nb;
  };
  const std::vector<Use> uses = {{x, 3, &l[0], 1}, {&l[0], 1, y, 2}, {&l[1], 1, z, 2},
                                 {x, 3, y, 2},     {&l[2], 1, x, 3}, {y, 2, z, 2}, {&l[1], 1, x, 3}};
  // Dense order [x 3, l1, l2, l3 | y 2, z 2].
  const std::map<const double*, int> column = {{x, 0}, {&l[0], 3}, {&l[1], 4}, {&l[2], 5}, {y, 6}, {z, 8}};
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(10, 10);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(10);
  Marginalizer marginalizer;
  for (const Use& u : uses) {
    auto f = random_factor(rng, rows, u.na, u.nb);
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(rows, 10);
    Eigen::VectorXd r(rows);
    using RM = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    RM Ja(rows, u.na), Jb(rows, u.nb);
    double* jac[2] = {Ja.data(), Jb.data()};
    const double* params[2] = {u.a, u.b};
    f->Evaluate(params, r.data(), jac);
    J.middleCols(column.at(u.a), u.na) = Ja;
    J.middleCols(column.at(u.b), u.nb) = Jb;
    H += J.transpose() * J;
    g += J.transpose() * r;
    std::vector<int> drop;
    if (column.at(u.a) < 6) drop.push_back(0);
    if (column.at(u.b) < 6) drop.push_back(1);
    marginalizer.add_factor(std::move(f), nullptr, {u.a, u.b}, drop);
  }
  const auto prior = marginalizer.marginalize();
  ASSERT_TRUE(prior);
  ASSERT_EQ(prior->blocks.size(), 2u);
  ASSERT_EQ(prior->blocks[0], y);  // the order the factors name the kept blocks
  const Eigen::MatrixXd Hmm_inv = H.topLeftCorner(6, 6).inverse();
  const Eigen::MatrixXd A = H.bottomRightCorner(4, 4) - H.bottomLeftCorner(4, 6) * Hmm_inv * H.topRightCorner(6, 4);
  const Eigen::VectorXd b = g.tail(4) - H.bottomLeftCorner(4, 6) * Hmm_inv * g.head(6);
  EXPECT_LT((prior->J0.transpose() * prior->J0 - A).norm(), 1e-9 * A.norm());
  EXPECT_LT((prior->J0.transpose() * prior->r0 - b).norm(), 1e-9 * b.norm());
}

TEST(Marginalization, LandmarksSharingAPoseGiveTheDenseSchurComplement) {
  expect_landmarks_give_the_dense_schur_complement(4);
}

TEST(Marginalization, TwoRowFactorsGiveTheDenseSchurComplement) { expect_landmarks_give_the_dense_schur_complement(2); }

TEST(FactorPrior, FactorsARankDeficientMatrixAtItsRank) {
  // A = X^T X of rank 5 in 9 dimensions, columns of very different scales; b in its range.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0, 1);
  Eigen::MatrixXd X(5, 9);
  for (int i = 0; i < X.size(); ++i) X.data()[i] = n(rng);
  X.col(2) *= 1e3;
  X.col(7) *= 1e-2;
  const Eigen::MatrixXd A = X.transpose() * X;
  Eigen::VectorXd z(9);
  for (int i = 0; i < 9; ++i) z(i) = n(rng);
  const Eigen::VectorXd b = A * z;
  Eigen::MatrixXd J0;
  Eigen::VectorXd r0;
  factor_prior(A, b, 1e-8, J0, r0);
  EXPECT_EQ(J0.rows(), 5);
  EXPECT_EQ(r0.size(), 5);
  EXPECT_LT((J0.transpose() * J0 - A).norm(), 1e-10 * A.norm());
  EXPECT_LT((J0.transpose() * r0 - b).norm(), 1e-8 * b.norm());
}

TEST(FactorPrior, FullRankMatrixKeepsEveryRow) {
  const Eigen::MatrixXd A = (Eigen::MatrixXd(3, 3) << 4, 1, 0.5, 1, 3, 0.2, 0.5, 0.2, 2).finished();
  const Eigen::VectorXd b = Eigen::Vector3d(1, -2, 0.5);
  Eigen::MatrixXd J0;
  Eigen::VectorXd r0;
  factor_prior(A, b, 1e-8, J0, r0);
  ASSERT_EQ(J0.rows(), 3);
  EXPECT_LT((J0.transpose() * J0 - A).norm(), 1e-12);
  EXPECT_LT((J0.transpose() * r0 - b).norm(), 1e-12);
}

TEST(Marginalization, PriorIsTheSchurComplementOfThePoseProblem) {
  const testing::AnalyticImuTrajectory traj;
  const double t0 = 1.0, t1 = 1.1;
  ImuPreintegration pre(traj.accel(t0), traj.gyro(t0), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), {});
  for (int k = 1; k <= 100; ++k) pre.push_back(1e-3, traj.accel(t0 + k * 1e-3), traj.gyro(t0 + k * 1e-3));
  auto pose = [](const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
    return std::array<double, 7>{p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w()};
  };
  // Slightly off the truth so that the gradient is not zero.
  auto pose_i = pose(traj.position(t0), traj.orientation(t0));
  auto pose_j = pose(traj.position(t1) + Eigen::Vector3d(0.01, -0.02, 0.005), traj.orientation(t1));
  const Eigen::Vector3d vi = traj.velocity(t0), vj = traj.velocity(t1);
  std::array<double, 9> sb_i{vi.x(), vi.y(), vi.z(), 0, 0, 0, 0, 0, 0};
  std::array<double, 9> sb_j{vj.x() + 0.05, vj.y(), vj.z(), 0.01, 0, 0, 0, 0, 0};
  double inv_depth = 0.4, td = 0.0;
  const Eigen::Matrix3d R_bc = Eigen::Matrix3d::Identity();
  const Eigen::Vector3d p_bc(0.01, 0, 0.02);
  const ReprojectionFactor::Observation oi{{0.1, -0.05, 1}, {0.1, 0.2}, 0.0}, oj{{0.12, -0.02, 1}, {0.1, 0.2}, 0.0};

  Marginalizer marginalizer;
  marginalizer.add_factor(std::make_unique<ImuFactor>(&pre, traj.g_world), nullptr,
                          {pose_i.data(), sb_i.data(), pose_j.data(), sb_j.data()}, {0, 1});
  marginalizer.add_factor(std::make_unique<ReprojectionFactor>(oi, oj, R_bc, p_bc, 100.0), nullptr,
                          {pose_i.data(), pose_j.data(), &inv_depth, &td}, {0, 2});
  const auto prior = marginalizer.marginalize();
  ASSERT_TRUE(prior);

  // Independent assembly: tangent order [pose_i 6, sb_i 9, depth 1 | pose_j 6, sb_j 9, td 1].
  const PoseManifold manifold;
  const ImuFactor imu(&pre, traj.g_world);
  const ReprojectionFactor reproj(oi, oj, R_bc, p_bc, 100.0);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(17, 32);
  Eigen::VectorXd r(17);
  {
    const std::vector<double*> blocks{pose_i.data(), sb_i.data(), pose_j.data(), sb_j.data()};
    const std::vector<const ceres::Manifold*> m{&manifold, nullptr, &manifold, nullptr};
    const int cols[4] = {0, 6, 16, 22};
    for (int b = 0; b < 4; ++b)
      J.block(0, cols[b], 15, b % 2 ? 9 : 6) = testing::numeric_tangent_jacobian(imu, blocks, m, b);
    imu.Evaluate(blocks.data(), r.data(), nullptr);
  }
  {
    const std::vector<double*> blocks{pose_i.data(), pose_j.data(), &inv_depth, &td};
    const std::vector<const ceres::Manifold*> m{&manifold, &manifold, nullptr, nullptr};
    const int cols[4] = {0, 16, 15, 31}, widths[4] = {6, 6, 1, 1};
    for (int b = 0; b < 4; ++b)
      J.block(15, cols[b], 2, widths[b]) = testing::numeric_tangent_jacobian(reproj, blocks, m, b);
    reproj.Evaluate(blocks.data(), r.data() + 15, nullptr);
  }
  const Eigen::MatrixXd H = J.transpose() * J;
  const Eigen::VectorXd g = J.transpose() * r;
  const Eigen::MatrixXd Hmm = H.topLeftCorner(16, 16), Hrm = H.bottomLeftCorner(16, 16);
  const Eigen::MatrixXd A = H.bottomRightCorner(16, 16) - Hrm * Hmm.completeOrthogonalDecomposition().pseudoInverse() * Hrm.transpose();
  const Eigen::VectorXd b = g.tail(16) - Hrm * Hmm.completeOrthogonalDecomposition().pseudoInverse() * g.head(16);

  // The prior's kept order is pose_j, sb_j, td: the same as the independent assembly.
  ASSERT_EQ(prior->blocks.size(), 3u);
  const Eigen::MatrixXd A_prior = prior->J0.transpose() * prior->J0;
  const Eigen::VectorXd b_prior = prior->J0.transpose() * prior->r0;
  EXPECT_LT((A_prior - A).norm(), 1e-4 * A.norm());
  EXPECT_LT((b_prior - b).norm(), 1e-4 * b.norm() + 1e-8);
}

TEST(Marginalization, PriorFactorJacobianMatchesNumericDifferentiation) {
  auto prior = std::make_shared<MarginalizationPrior>();
  std::array<double, 7> pose{0.1, 0.2, 0.3, 0, 0, 0, 1};
  std::array<double, 2> e{1.0, 2.0};
  prior->blocks = {pose.data(), e.data()};
  prior->sizes = {7, 2};
  prior->x0 = {{0.1, 0.2, 0.3, 0, 0, 0, 1}, {1.0, 2.0}};
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0, 1);
  prior->J0.resize(8, 8);
  prior->r0.resize(8);
  for (int i = 0; i < 64; ++i) prior->J0.data()[i] = n(rng);
  for (int i = 0; i < 8; ++i) prior->r0(i) = n(rng);
  const PriorFactor factor(prior);
  // Evaluate away from x0 so that the rotation Jacobian is not the identity.
  const Eigen::Quaterniond q = quat_exp(Eigen::Vector3d(0.3, -0.2, 0.4));
  pose = {0.2, 0.1, 0.3, q.x(), q.y(), q.z(), q.w()};
  const PoseManifold manifold;
  const std::vector<double*> blocks{pose.data(), e.data()};
  const std::vector<const ceres::Manifold*> m{&manifold, nullptr};
  for (int b = 0; b < 2; ++b) {
    const auto analytic = testing::analytic_tangent_jacobian(factor, blocks, m, b);
    const auto numeric = testing::numeric_tangent_jacobian(factor, blocks, m, b);
    EXPECT_LT((analytic - numeric).norm(), 1e-6 * numeric.norm()) << "block " << b;
  }
}

TEST(Marginalization, PriorFromItsNormalEquationsEqualsPriorFromItsJacobian) {
  // Re-marginalizing a prior away from its linearization point: through H0 = J0^T J0 and
  // g0 = J0^T r0 (the fast path) and through J0 itself (the factor's Jacobian) must agree.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0, 1);
  std::array<double, 7> pose{0.1, 0.2, 0.3, 0, 0, 0, 1};
  std::array<double, 3> e{1.0, 2.0, -1.0};
  std::array<double, 2> f{0.5, -0.5};
  auto with_jacobian = std::make_shared<MarginalizationPrior>();
  with_jacobian->blocks = {pose.data(), e.data(), f.data()};
  with_jacobian->sizes = {7, 3, 2};
  with_jacobian->x0 = {{0.1, 0.2, 0.3, 0, 0, 0, 1}, {1.0, 2.0, -1.0}, {0.5, -0.5}};
  with_jacobian->J0.resize(11, 11);
  with_jacobian->r0.resize(11);
  for (int i = 0; i < with_jacobian->J0.size(); ++i) with_jacobian->J0.data()[i] = n(rng);
  for (int i = 0; i < 11; ++i) with_jacobian->r0(i) = n(rng);
  auto with_normal = std::make_shared<MarginalizationPrior>(*with_jacobian);
  with_normal->H0 = with_jacobian->J0.transpose() * with_jacobian->J0;
  with_normal->g0 = with_jacobian->J0.transpose() * with_jacobian->r0;
  const Eigen::Quaterniond q = quat_exp(Eigen::Vector3d(0.2, -0.3, 0.1));
  pose = {0.3, 0.1, 0.2, q.x(), q.y(), q.z(), q.w()};
  e = {1.2, 1.9, -0.8};

  std::vector<std::shared_ptr<MarginalizationPrior>> out;
  for (const auto& prior : {with_jacobian, with_normal}) {
    Marginalizer marginalizer;
    if (prior == with_normal) {
      ASSERT_TRUE(marginalizer.add_prior(prior, {e.data()}));
    } else {
      marginalizer.add_factor(std::make_unique<PriorFactor>(prior), nullptr, prior->blocks, {1});
    }
    out.push_back(marginalizer.marginalize());
    ASSERT_TRUE(out.back());
    ASSERT_EQ(out.back()->blocks.size(), 2u);
  }
  const Eigen::MatrixXd A0 = out[0]->J0.transpose() * out[0]->J0, A1 = out[1]->J0.transpose() * out[1]->J0;
  const Eigen::VectorXd b0 = out[0]->J0.transpose() * out[0]->r0, b1 = out[1]->J0.transpose() * out[1]->r0;
  EXPECT_LT((A0 - A1).norm(), 1e-10 * A0.norm());
  EXPECT_LT((b0 - b1).norm(), 1e-10 * b0.norm());
  // The result keeps its own normal equations for the next marginalization.
  EXPECT_LT((out[1]->H0 - A1).norm(), 1e-10 * A1.norm());
  EXPECT_LT((out[1]->g0 - b1).norm(), 1e-10 * b1.norm());
}

}  // namespace
}  // namespace es::vio
