#include "es/vio/tracker_options.hpp"

#include "option_keys.hpp"

namespace es::vio {

const std::set<std::string>& TrackerOptions::keys() {
  static const std::set<std::string> names = option_keys::key_names(TrackerOptions{});
  return names;
}

void TrackerOptions::read(const YAML::Node& map, const std::string& file) {
  using namespace option_keys;
  read_positive(file, map, "max_cnt", max_cnt);
  read_positive(file, map, "min_dist", min_dist);
  read_positive(file, map, "F_threshold", F_threshold);
  option_keys::read(file, map, "flow_back", flow_back);
  read_at_least(file, map, "klt_window_px", 3, window_px);
  read_at_least(file, map, "klt_pyramid_levels", 0, pyramid_levels);
  read_at_least(file, map, "klt_predicted_levels", -1, predicted_pyramid_levels);
  read_positive(file, map, "klt_max_iterations", max_iterations);
  read_positive(file, map, "flow_back_max_px", flow_back_max_px);
  read_positive(file, map, "quality_level", quality_level);
  read_positive(file, map, "block_size", block_size);
  read_non_negative(file, map, "blur_sigma_px", blur_sigma_px);
  option_keys::read(file, map, "equalize", equalize);
  read_non_negative(file, map, "anchor_refine_max_px", anchor_refine_max_px);
  option_keys::read(file, map, "predict_with_depth", predict_with_depth);
  read_non_negative(file, map, "outlier_mask_px", outlier_mask_px);
  read_positive(file, map, "outlier_mask_frames", outlier_mask_frames);
  read_positive(file, map, "outlier_mask_cluster", outlier_mask_cluster);
}

void TrackerOptions::write(YAML::Node& map) const {
  map["max_cnt"] = max_cnt;
  map["min_dist"] = min_dist;
  map["F_threshold"] = F_threshold;
  map["flow_back"] = flow_back;
  map["klt_window_px"] = window_px;
  map["klt_pyramid_levels"] = pyramid_levels;
  map["klt_predicted_levels"] = predicted_pyramid_levels;
  map["klt_max_iterations"] = max_iterations;
  map["flow_back_max_px"] = flow_back_max_px;
  map["quality_level"] = quality_level;
  map["block_size"] = block_size;
  map["blur_sigma_px"] = blur_sigma_px;
  map["equalize"] = equalize;
  map["anchor_refine_max_px"] = anchor_refine_max_px;
  map["predict_with_depth"] = predict_with_depth;
  map["outlier_mask_px"] = outlier_mask_px;
  map["outlier_mask_frames"] = outlier_mask_frames;
  map["outlier_mask_cluster"] = outlier_mask_cluster;
}

}  // namespace es::vio
