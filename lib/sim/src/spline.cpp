#include "es/sim/spline.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

namespace es::sim {
namespace {

// Uniform cubic B-spline basis on one segment, u in [0, 1), and its derivatives in u.
void basis(double u, double b[4], double db[4], double ddb[4]) {
  const double u2 = u * u, u3 = u2 * u, w = 1 - u;
  b[0] = w * w * w / 6;
  b[1] = (3 * u3 - 6 * u2 + 4) / 6;
  b[2] = (-3 * u3 + 3 * u2 + 3 * u + 1) / 6;
  b[3] = u3 / 6;
  db[0] = -w * w / 2;
  db[1] = (3 * u2 - 4 * u) / 2;
  db[2] = (-3 * u2 + 2 * u + 1) / 2;
  db[3] = u2 / 2;
  ddb[0] = w;
  ddb[1] = 3 * u - 2;
  ddb[2] = -3 * u + 1;
  ddb[3] = u;
}

// Segment index and local parameter; outside the span the end segments are extended.
void locate(double t, double t0, double h, std::size_t segments, std::size_t& index, double& u) {
  const double s = (t - t0) / h;
  double segment = std::floor(s);
  segment = std::clamp(segment, 0.0, static_cast<double>(segments - 1));
  index = static_cast<std::size_t>(segment);
  u = s - segment;
}

}  // namespace

CubicBSpline::CubicBSpline(double t0, double knot_spacing, std::vector<double> control_points)
    : t0_(t0), h_(knot_spacing), control_(std::move(control_points)) {
  if (control_.size() < 4 || !(h_ > 0)) throw std::invalid_argument("CubicBSpline: need >= 4 control points and h > 0");
}

CurveSample CubicBSpline::eval(double t) const {
  std::size_t i = 0;
  double u = 0;
  locate(t, t0_, h_, control_.size() - 3, i, u);
  double b[4], db[4], ddb[4];
  basis(u, b, db, ddb);
  CurveSample s;
  for (int k = 0; k < 4; ++k) {
    s.value += b[k] * control_[i + k];
    s.d1 += db[k] * control_[i + k];
    s.d2 += ddb[k] * control_[i + k];
  }
  s.d1 /= h_;
  s.d2 /= h_ * h_;
  return s;
}

CubicBSpline fit_smoothing_spline(const std::vector<double>& times, const std::vector<double>& values, double knot_spacing,
                                  double smoothing) {
  if (times.size() != values.size() || times.size() < 2) throw std::invalid_argument("fit_smoothing_spline: need >= 2 samples");
  const double t0 = times.front();
  const double span = times.back() - t0;
  const std::size_t segments = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(span / knot_spacing)));
  const std::size_t n = segments + 3;
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
  for (std::size_t s = 0; s < times.size(); ++s) {
    std::size_t i = 0;
    double u = 0;
    locate(times[s], t0, knot_spacing, segments, i, u);
    double b[4], db[4], ddb[4];
    basis(u, b, db, ddb);
    for (int r = 0; r < 4; ++r) {
      rhs[static_cast<Eigen::Index>(i + r)] += b[r] * values[s];
      for (int c = 0; c < 4; ++c) entries.emplace_back(static_cast<int>(i + r), static_cast<int>(i + c), b[r] * b[c]);
    }
  }
  // Penalty on (c_{k} - 2 c_{k+1} + c_{k+2})^2; a tiny ridge keeps control points without data defined.
  const double d[3] = {1, -2, 1};
  for (std::size_t k = 0; k + 2 < n; ++k) {
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) entries.emplace_back(static_cast<int>(k + r), static_cast<int>(k + c), smoothing * d[r] * d[c]);
    }
  }
  for (std::size_t k = 0; k < n; ++k) entries.emplace_back(static_cast<int>(k), static_cast<int>(k), 1e-12);
  Eigen::SparseMatrix<double> normal(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  normal.setFromTriplets(entries.begin(), entries.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(normal);
  if (solver.info() != Eigen::Success) throw std::runtime_error("fit_smoothing_spline: normal equations are singular");
  const Eigen::VectorXd control = solver.solve(rhs);
  return CubicBSpline(t0, knot_spacing, std::vector<double>(control.data(), control.data() + control.size()));
}

}  // namespace es::sim
