#include <gtest/gtest.h>

#include <random>

#include "es/core/so3.hpp"
#include "es/eval/alignment.hpp"

namespace {

using es::eval::Alignment;
using Points = std::vector<Eigen::Vector3d>;

Points random_points(std::mt19937_64& rng, int n) {
  std::normal_distribution<double> d(0.0, 2.0);
  Points p;
  for (int i = 0; i < n; ++i) p.emplace_back(d(rng), d(rng), d(rng));
  return p;
}

Points transform(const Points& model, const Eigen::Matrix3d& R, const Eigen::Vector3d& t, double s) {
  Points out;
  for (const auto& m : model) out.push_back(s * R * m + t);
  return out;
}

double cost(const Alignment& a, const Points& model, const Points& data) {
  double c = 0;
  for (std::size_t i = 0; i < model.size(); ++i) c += (data[i] - a.apply(model[i])).squaredNorm();
  return c;
}

}  // namespace

TEST(Umeyama, RecoversKnownRigidTransform) {
  std::mt19937_64 rng(1);
  const Points model = random_points(rng, 20);
  const Eigen::Matrix3d R = es::so3_exp(Eigen::Vector3d(0.3, -1.2, 2.0));
  const Eigen::Vector3d t(1.0, -2.0, 0.5);
  const Alignment a = es::eval::umeyama(model, transform(model, R, t, 1.0), false);
  EXPECT_TRUE(a.R.isApprox(R, 1e-12));
  EXPECT_TRUE(a.t.isApprox(t, 1e-12));
  EXPECT_EQ(a.s, 1.0);
}

TEST(Umeyama, Sim3RecoversKnownScale) {
  std::mt19937_64 rng(2);
  const Points model = random_points(rng, 10);
  const Eigen::Matrix3d R = es::so3_exp(Eigen::Vector3d(-2.5, 0.4, 0.1));
  const Eigen::Vector3d t(-3.0, 0.2, 4.0);
  const Alignment a = es::eval::umeyama(model, transform(model, R, t, 2.5), true);
  EXPECT_NEAR(a.s, 2.5, 1e-12);
  EXPECT_TRUE(a.R.isApprox(R, 1e-12));
  EXPECT_TRUE(a.t.isApprox(t, 1e-11));
}

TEST(Umeyama, NoisyFitIsALocalMinimumOfTheCost) {
  // Independent check of optimality: no small rotation, translation or scale step lowers the cost.
  std::mt19937_64 rng(3);
  const Points model = random_points(rng, 30);
  Points data = transform(model, es::so3_exp(Eigen::Vector3d(0.5, 0.5, -0.5)), Eigen::Vector3d(1, 2, 3), 1.3);
  std::normal_distribution<double> noise(0.0, 0.2);
  for (auto& d : data) d += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  for (bool with_scale : {false, true}) {
    const Alignment best = es::eval::umeyama(model, data, with_scale);
    const double c0 = cost(best, model, data);
    const double h = 1e-4;
    for (int k = 0; k < 3; ++k) {
      for (double sign : {-1.0, 1.0}) {
        Alignment a = best;
        a.R = es::so3_exp(sign * h * Eigen::Vector3d::Unit(k)) * best.R;
        EXPECT_GT(cost(a, model, data), c0);
        a = best;
        a.t += sign * h * Eigen::Vector3d::Unit(k);
        EXPECT_GT(cost(a, model, data), c0);
        if (with_scale) {
          a = best;
          a.s += sign * h;
          EXPECT_GT(cost(a, model, data), c0);
        }
      }
    }
  }
}

TEST(Umeyama, NeverReturnsAReflection) {
  // Data mirrored through a plane: the best proper rotation, determinant +1.
  std::mt19937_64 rng(4);
  const Points model = random_points(rng, 12);
  Points data;
  for (const auto& m : model) data.emplace_back(m.x(), m.y(), -m.z());
  const Alignment a = es::eval::umeyama(model, data, false);
  EXPECT_NEAR(a.R.determinant(), 1.0, 1e-12);
}

TEST(Umeyama, TooFewPointsIsAnEvalError) {
  const Points two = {Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX()};
  EXPECT_THROW(es::eval::umeyama(two, two, false), es::eval::EvalError);
  EXPECT_THROW(es::eval::align_position_yaw(two, two), es::eval::EvalError);
  const Points same(5, Eigen::Vector3d(1, 2, 3));
  EXPECT_THROW(es::eval::umeyama(same, same, true), es::eval::EvalError);
}

TEST(PositionYaw, RecoversKnownYawAndTranslation) {
  std::mt19937_64 rng(5);
  const Points model = random_points(rng, 8);
  const Eigen::Matrix3d Rz = es::so3_exp(Eigen::Vector3d(0, 0, 2.8));
  const Eigen::Vector3d t(0.5, -1.5, 2.0);
  const Alignment a = es::eval::align_position_yaw(model, transform(model, Rz, t, 1.0));
  EXPECT_TRUE(a.R.isApprox(Rz, 1e-12));
  EXPECT_TRUE(a.t.isApprox(t, 1e-12));
}

TEST(PositionYaw, BeatsEveryYawOnAGridWhenRollMakesTheFitInexact) {
  std::mt19937_64 rng(6);
  const Points model = random_points(rng, 15);
  const Points data = transform(model, es::so3_exp(Eigen::Vector3d(0.3, 0.0, 1.0)), Eigen::Vector3d(1, 1, 1), 1.0);
  const Alignment best = es::eval::align_position_yaw(model, data);
  EXPECT_NEAR(best.R(2, 2), 1.0, 1e-15);  // a pure rotation about z
  const double c0 = cost(best, model, data);
  for (int k = 0; k < 3600; ++k) {
    Alignment a;
    a.R = es::so3_exp(Eigen::Vector3d(0, 0, -M_PI + k * (2 * M_PI / 3600)));
    // For a fixed rotation the best translation is the difference of the centroids.
    Eigen::Vector3d mm = Eigen::Vector3d::Zero(), md = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < model.size(); ++i) {
      mm += model[i];
      md += data[i];
    }
    a.t = (md - a.R * mm) / static_cast<double>(model.size());
    EXPECT_GE(cost(a, model, data), c0 - 1e-9);
  }
}

TEST(Align, DispatchesAndNoneIsIdentity) {
  const Points one = {Eigen::Vector3d(1, 2, 3)};
  const Alignment a = es::eval::align(es::eval::AlignMethod::None, one, one);
  EXPECT_TRUE(a.R.isIdentity());
  EXPECT_TRUE(a.t.isZero());
  EXPECT_EQ(es::eval::parse_align_method("posyaw"), es::eval::AlignMethod::PosYaw);
  EXPECT_EQ(es::eval::to_string(es::eval::AlignMethod::Sim3), "sim3");
  EXPECT_THROW(es::eval::parse_align_method("affine"), std::invalid_argument);
}
