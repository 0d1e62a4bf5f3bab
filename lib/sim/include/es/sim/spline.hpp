#pragma once
// A uniform cubic B-spline of one scalar: C2 everywhere, so positions, velocities and accelerations
// drawn from it agree. fit_smoothing_spline() fits one to noisy samples (motion-capture poses) by
// least squares with a penalty on the second differences of the control points.
#include <vector>

namespace es::sim {

/// Value and first two time derivatives of a scalar curve at one time.
struct CurveSample {
  double value = 0, d1 = 0, d2 = 0;
};

class CubicBSpline {
 public:
  CubicBSpline() = default;
  /// Control points c_0..c_{n-1} (n >= 4) on knots t0 + k h; the curve spans [t0, t0 + (n-3) h].
  CubicBSpline(double t0, double knot_spacing, std::vector<double> control_points);

  /// Outside the span the first or last segment's polynomial is extended (still C2).
  CurveSample eval(double t) const;
  double start() const { return t0_; }
  double end() const { return t0_ + (static_cast<double>(control_.size()) - 3) * h_; }
  const std::vector<double>& control_points() const { return control_; }

 private:
  double t0_ = 0, h_ = 1;
  std::vector<double> control_;
};

/// Least-squares fit to (times[i], values[i]) with knot spacing h; `smoothing` weighs the squared
/// second differences of the control points against the squared residuals. times must be sorted.
CubicBSpline fit_smoothing_spline(const std::vector<double>& times, const std::vector<double>& values, double knot_spacing,
                                  double smoothing);

}  // namespace es::sim
