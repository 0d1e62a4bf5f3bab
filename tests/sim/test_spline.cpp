#include <gtest/gtest.h>

#include <cmath>

#include "es/sim/spline.hpp"

namespace {

es::sim::CubicBSpline fitted_sine() {
  std::vector<double> t, v;
  for (int i = 0; i <= 2000; ++i) {
    t.push_back(i * 0.005);
    v.push_back(std::sin(1.3 * t.back()) + 0.2 * t.back());
  }
  return es::sim::fit_smoothing_spline(t, v, 0.05, 1e-9);
}

}  // namespace

TEST(Spline, FitsASmoothCurveAndItsDerivatives) {
  const auto spline = fitted_sine();
  for (double t = 0.5; t < 9.5; t += 0.37) {
    const auto s = spline.eval(t);
    EXPECT_NEAR(s.value, std::sin(1.3 * t) + 0.2 * t, 1e-6);
    EXPECT_NEAR(s.d1, 1.3 * std::cos(1.3 * t) + 0.2, 1e-4);
    EXPECT_NEAR(s.d2, -1.69 * std::sin(1.3 * t), 1e-2);
  }
}

TEST(Spline, DerivativesMatchNumericDifferentiation) {
  const auto spline = fitted_sine();
  const double h = 1e-5;
  for (double t = 0.11; t < 9.9; t += 0.53) {
    const auto s = spline.eval(t);
    EXPECT_NEAR(s.d1, (spline.eval(t + h).value - spline.eval(t - h).value) / (2 * h), 1e-6);
    EXPECT_NEAR(s.d2, (spline.eval(t + h).d1 - spline.eval(t - h).d1) / (2 * h), 1e-4);
  }
}

TEST(Spline, IsTwiceContinuousAcrossKnots) {
  const es::sim::CubicBSpline spline(0.0, 0.1, {0.0, 1.0, -2.0, 3.0, 0.5, -1.0, 2.0});
  for (int k = 1; k < 4; ++k) {
    const double knot = 0.1 * k, e = 1e-10;
    const auto a = spline.eval(knot - e), b = spline.eval(knot + e);
    EXPECT_NEAR(a.value, b.value, 1e-8);
    EXPECT_NEAR(a.d1, b.d1, 1e-6);
    EXPECT_NEAR(a.d2, b.d2, 1e-4);  // the third derivative (~1e4 here) jumps at a knot
  }
}
