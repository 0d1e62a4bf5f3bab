#include "es/eval/alignment.hpp"

#include <cmath>

#include <Eigen/Geometry>
#include <Eigen/SVD>

namespace es::eval {

AlignMethod parse_align_method(std::string_view text) {
  if (text == "se3") return AlignMethod::Se3;
  if (text == "sim3") return AlignMethod::Sim3;
  if (text == "posyaw") return AlignMethod::PosYaw;
  if (text == "none") return AlignMethod::None;
  throw std::invalid_argument("unknown alignment method '" + std::string(text) +
                              "' (expected se3, sim3, posyaw or none)");
}

std::string to_string(AlignMethod method) {
  switch (method) {
    case AlignMethod::Se3: return "se3";
    case AlignMethod::Sim3: return "sim3";
    case AlignMethod::PosYaw: return "posyaw";
    case AlignMethod::None: return "none";
  }
  return "unknown";
}

namespace {

void check_sizes(const std::vector<Eigen::Vector3d>& model, const std::vector<Eigen::Vector3d>& data) {
  if (model.size() != data.size()) throw EvalError("alignment: point sets of different sizes");
  if (model.size() < 3) {
    throw EvalError("alignment needs at least 3 associated pairs in its subset, got " + std::to_string(model.size()));
  }
}

Eigen::Vector3d mean_of(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& p : points) sum += p;
  return sum / static_cast<double>(points.size());
}

}  // namespace

Alignment umeyama(const std::vector<Eigen::Vector3d>& model, const std::vector<Eigen::Vector3d>& data,
                  bool with_scale) {
  check_sizes(model, data);
  const double n = static_cast<double>(model.size());
  const Eigen::Vector3d mu_model = mean_of(model);
  const Eigen::Vector3d mu_data = mean_of(data);
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  double model_variance = 0;
  for (std::size_t i = 0; i < model.size(); ++i) {
    const Eigen::Vector3d m = model[i] - mu_model;
    covariance += (data[i] - mu_data) * m.transpose();
    model_variance += m.squaredNorm();
  }
  covariance /= n;
  model_variance /= n;
  if (model_variance <= 0) throw EvalError("alignment: the estimate's positions are all the same point");

  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance, Eigen::ComputeFullU | Eigen::ComputeFullV);
  // A reflection would fit better when the points are noisy and near-planar; forbid it (Umeyama eq. 39).
  Eigen::Vector3d sign(1, 1, 1);
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) sign.z() = -1;

  Alignment a;
  a.R = svd.matrixU() * sign.asDiagonal() * svd.matrixV().transpose();
  a.s = with_scale ? svd.singularValues().dot(sign) / model_variance : 1.0;
  a.t = mu_data - a.s * a.R * mu_model;
  return a;
}

Alignment align_position_yaw(const std::vector<Eigen::Vector3d>& model, const std::vector<Eigen::Vector3d>& data) {
  check_sizes(model, data);
  const Eigen::Vector3d mu_model = mean_of(model);
  const Eigen::Vector3d mu_data = mean_of(data);
  // Centred, sum_i d_i . Rz(a) m_i = cos(a) * C + sin(a) * S in the xy plane; maximal at atan2(S, C).
  double c = 0, s = 0;
  for (std::size_t i = 0; i < model.size(); ++i) {
    const Eigen::Vector3d m = model[i] - mu_model;
    const Eigen::Vector3d d = data[i] - mu_data;
    c += d.x() * m.x() + d.y() * m.y();
    s += d.y() * m.x() - d.x() * m.y();
  }
  Alignment a;
  a.R = Eigen::AngleAxisd(std::atan2(s, c), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  a.t = mu_data - a.R * mu_model;
  return a;
}

Alignment align(AlignMethod method, const std::vector<Eigen::Vector3d>& model,
                const std::vector<Eigen::Vector3d>& data) {
  switch (method) {
    case AlignMethod::Se3: return umeyama(model, data, false);
    case AlignMethod::Sim3: return umeyama(model, data, true);
    case AlignMethod::PosYaw: return align_position_yaw(model, data);
    case AlignMethod::None: return Alignment{};
  }
  return Alignment{};
}

}  // namespace es::eval
