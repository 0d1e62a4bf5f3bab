// Relative pose with the rotation known (from the gyroscope): only the translation direction is
// left, and the epipolar constraint is linear in it. Unlike the five-point algorithm this has no
// planar-scene ambiguity (a plane leaves two essential matrices, but only one with a given R).
#include <cmath>
#include <cstdint>
#include <random>

#include <Eigen/Eigenvalues>

#include "initial_sfm_bundle_adjustment.hpp"

namespace es::vio::sfm_detail {

namespace {

constexpr std::uint64_t kRansacSeed = 0x5f6d'0002'2345'6789ULL;
constexpr int kRansacIterations = 200;
constexpr int kRefinements = 3;

/// x_b^T [t]x R x_a = t . m with m = (R x_a) x x_b: one row per correspondence.
std::vector<Eigen::Vector3d> epipolar_rows(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b,
                                           const Eigen::Matrix3d& R) {
  std::vector<Eigen::Vector3d> m(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) m[i] = (R * a[i].homogeneous()).cross(b[i].homogeneous());
  return m;
}

/// Distance of x_b from its epipolar line t x R x_a, normalized units.
double epipolar_distance(const Eigen::Vector3d& t, const Eigen::Matrix3d& R, const Eigen::Vector2d& a,
                         const Eigen::Vector2d& b) {
  const Eigen::Vector3d line = t.cross(R * a.homogeneous());
  const double n = line.head<2>().norm();
  return n > 0 ? std::abs(b.homogeneous().dot(line)) / n : 0;
}

std::vector<int> inliers_of(const Eigen::Vector3d& t, const Eigen::Matrix3d& R, const std::vector<Eigen::Vector2d>& a,
                            const std::vector<Eigen::Vector2d>& b, double threshold) {
  std::vector<int> in;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (epipolar_distance(t, R, a[i], b[i]) < threshold) in.push_back(static_cast<int>(i));
  return in;
}

/// Depths (d_a, d_b) with d_b x_b = d_a R x_a + t, least squares.
Eigen::Vector2d depths(const Eigen::Vector3d& t, const Eigen::Matrix3d& R, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b) {
  Eigen::Matrix<double, 3, 2> A;
  A.col(0) = -(R * a.homogeneous());
  A.col(1) = b.homogeneous();
  return (A.transpose() * A).ldlt().solve(A.transpose() * t);
}

}  // namespace

int translation_given_rotation(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b,
                               const Eigen::Matrix3d& R, double threshold, CameraFromReference& pose) {
  const int n = static_cast<int>(a.size());
  if (n < 2) return 0;
  const std::vector<Eigen::Vector3d> m = epipolar_rows(a, b, R);
  // RANSAC over pairs: two correspondences fix t up to sign, t = m_i x m_j.
  std::mt19937_64 rng(kRansacSeed);
  std::uniform_int_distribution<int> pick(0, n - 1);
  Eigen::Vector3d best_t = Eigen::Vector3d::Zero();
  std::size_t best_count = 0;
  for (int iteration = 0; iteration < kRansacIterations; ++iteration) {
    const int i = pick(rng), j = pick(rng);
    const Eigen::Vector3d t = m[i].cross(m[j]);
    if (i == j || t.norm() < 1e-12) continue;
    const std::size_t count = inliers_of(t.normalized(), R, a, b, threshold).size();
    if (count > best_count) {
      best_count = count;
      best_t = t.normalized();
    }
  }
  if (best_count < 2) return 0;
  // Refinement: the smallest eigenvector of the inliers' rows, each weighted so that t . m is
  // the epipolar distance at the current t (iteratively reweighted).
  Eigen::Vector3d t = best_t;
  std::vector<int> in = inliers_of(t, R, a, b, threshold);
  for (int iteration = 0; iteration < kRefinements && in.size() >= 2; ++iteration) {
    Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
    for (const int i : in) {
      const double w = t.cross(R * a[i].homogeneous()).head<2>().squaredNorm();
      if (w > 0) M += m[i] * m[i].transpose() / w;
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(M);
    t = eigen.eigenvectors().col(0);
    in = inliers_of(t, R, a, b, threshold);
  }
  // The sign puts the points in front of both cameras.
  int front = 0, behind = 0;
  for (const int i : in) {
    const Eigen::Vector2d d = depths(t, R, a[i], b[i]);
    if (d.x() > 0 && d.y() > 0) ++front;
    if (d.x() < 0 && d.y() < 0) ++behind;
  }
  if (behind > front) {
    t = -t;
    std::swap(front, behind);
  }
  pose.R = R;
  pose.t = t.normalized();
  pose.known = true;
  return front;
}

}  // namespace es::vio::sfm_detail
