#pragma once
// How much of the scene's true motion a tracker's steps carry, split into the part the camera's
// turn gives and the part its translation gives (es-probe-person). For each frame-to-frame step of
// a track: the true flow is rf + tf (rf: where the turn alone moves the point's bearing; tf: the
// rest, the translation's parallax) and the track's step is rf + tf + err. A least-squares fit of
// err = a tf + b rf over the steps gives the gains 1 + a and 1 + b: a translational gain below 1
// means the tracks tell of a smaller translation than there was (the estimator then reads a
// smaller scale). Both regressors are fitted together, since in hand-held motion the turn and the
// translation are correlated (a camera panning across a scene it keeps in view).
#include <cmath>

#include <Eigen/Core>
#include <Eigen/LU>

namespace es::probe {

class FlowGainSums {
 public:
  void add(const Eigen::Vector2d& err, const Eigen::Vector2d& tf, const Eigen::Vector2d& rf) {
    normal_(0, 0) += tf.dot(tf);
    normal_(0, 1) += tf.dot(rf);
    normal_(1, 1) += rf.dot(rf);
    rhs_(0) += err.dot(tf);
    rhs_(1) += err.dot(rf);
    ++steps_;
  }
  int steps() const { return steps_; }
  /// (translational gain, rotational gain); (0, 0) while the fit is singular.
  Eigen::Vector2d gains() const {
    Eigen::Matrix2d n = normal_;
    n(1, 0) = n(0, 1);
    if (!(std::abs(n.determinant()) > 1e-12 * (n(0, 0) * n(1, 1)))) return Eigen::Vector2d::Zero();
    return Eigen::Vector2d::Ones() + n.inverse() * rhs_;
  }

 private:
  Eigen::Matrix2d normal_ = Eigen::Matrix2d::Zero();
  Eigen::Vector2d rhs_ = Eigen::Vector2d::Zero();
  int steps_ = 0;
};

}  // namespace es::probe
