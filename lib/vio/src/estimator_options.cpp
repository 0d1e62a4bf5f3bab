#include "es/vio/estimator_options.hpp"

#include "option_keys.hpp"

namespace es::vio {

SolvableTrackRule WindowOptions::solvable_track_rule() const {
  return {static_cast<std::size_t>(track_min_observations), window_size - track_start_margin};
}

const std::set<std::string>& WindowOptions::keys() {
  static const std::set<std::string> names = option_keys::key_names(WindowOptions{});
  return names;
}

void WindowOptions::read(const YAML::Node& map, const std::string& file) {
  using namespace option_keys;
  read_positive(file, map, "keyframe_parallax", keyframe_parallax);
  option_keys::read(file, map, "keyframe_parallax_derotated", keyframe_parallax_derotated);
  read_positive(file, map, "pixel_sigma_px", pixel_sigma_px);
  read_positive(file, map, "max_num_iterations", max_num_iterations);
  read_positive(file, map, "function_tolerance", function_tolerance);
  read_at_least(file, map, "window_size", 4, window_size);
  read_non_negative(file, map, "outlier_reprojection_px", outlier_reprojection_px);
  read_at_least(file, map, "track_min_observations", 2, track_min_observations);
  read_at_least(file, map, "track_start_margin", 0, track_start_margin);
  if (map["reprojection_loss"]) {
    const std::string loss = io::yaml_get<std::string>(file, map, "reprojection_loss");
    if (loss != "huber" && loss != "cauchy")
      io::yaml_fail(file, map["reprojection_loss"], "reprojection_loss", "huber or cauchy");
    reprojection_loss = loss;
  }
}

void WindowOptions::write(YAML::Node& map) const {
  map["keyframe_parallax"] = keyframe_parallax;
  map["keyframe_parallax_derotated"] = keyframe_parallax_derotated;
  map["pixel_sigma_px"] = pixel_sigma_px;
  map["max_num_iterations"] = max_num_iterations;
  map["function_tolerance"] = function_tolerance;
  map["window_size"] = window_size;
  map["outlier_reprojection_px"] = outlier_reprojection_px;
  map["track_min_observations"] = track_min_observations;
  map["track_start_margin"] = track_start_margin;
  map["reprojection_loss"] = reprojection_loss;
}

const std::set<std::string>& ImuOptions::keys() {
  static const std::set<std::string> names = option_keys::key_names(ImuOptions{});
  return names;
}

void ImuOptions::read(const YAML::Node& map, const std::string& file) {
  using option_keys::read_positive;
  read_positive(file, map, "acc_n", noise.acc_n);
  read_positive(file, map, "gyr_n", noise.gyr_n);
  read_positive(file, map, "acc_w", noise.acc_w);
  read_positive(file, map, "gyr_w", noise.gyr_w);
  read_positive(file, map, "g_norm", g_norm);
}

void ImuOptions::write(YAML::Node& map) const {
  map["acc_n"] = noise.acc_n;
  map["gyr_n"] = noise.gyr_n;
  map["acc_w"] = noise.acc_w;
  map["gyr_w"] = noise.gyr_w;
  map["g_norm"] = g_norm;
}

const std::set<std::string>& InitializationOptions::keys() {
  static const std::set<std::string> names = option_keys::key_names(InitializationOptions{});
  return names;
}

void InitializationOptions::read(const YAML::Node& map, const std::string& file) {
  option_keys::read(file, map, "sfm_gyro_bias", sfm.estimate_gyro_bias);
}

void InitializationOptions::write(YAML::Node& map) const { map["sfm_gyro_bias"] = sfm.estimate_gyro_bias; }

}  // namespace es::vio
