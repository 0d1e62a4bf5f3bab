#pragma once
// Aligning an estimated trajectory to ground truth: p_aligned = s * R * p_est + t.
// Umeyama (1991) closed forms; "posyaw" is the 4-DoF variant for visual-inertial estimators, whose
// roll and pitch are observable from gravity (translation plus a rotation about z).
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace es::eval {

enum class AlignMethod { Se3, Sim3, PosYaw, None };

/// "se3", "sim3", "posyaw", "none"; std::invalid_argument otherwise.
AlignMethod parse_align_method(std::string_view text);
std::string to_string(AlignMethod method);

/// Thrown when there is not enough data to evaluate (too few pairs, degenerate geometry):
/// the estimate's fault, not a file's, so it is not an InputError.
class EvalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Alignment {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  double s = 1.0;

  Eigen::Vector3d apply(const Eigen::Vector3d& p) const { return s * (R * p) + t; }
};

/// The transform minimizing sum |data_i - (s R model_i + t)|^2. With with_scale false, s = 1.
/// Throws EvalError for fewer than 3 points or sizes that differ.
Alignment umeyama(const std::vector<Eigen::Vector3d>& model, const std::vector<Eigen::Vector3d>& data,
                  bool with_scale);

/// The same least squares restricted to R = Rz(yaw), s = 1.
Alignment align_position_yaw(const std::vector<Eigen::Vector3d>& model, const std::vector<Eigen::Vector3d>& data);

/// Dispatches on method; None returns the identity (and accepts any number of points).
Alignment align(AlignMethod method, const std::vector<Eigen::Vector3d>& model,
                const std::vector<Eigen::Vector3d>& data);

}  // namespace es::eval
