#include "es/vio/vio_config.hpp"

#include <vector>

#include "es/core/error.hpp"
#include "es/io/yaml.hpp"

namespace es::vio {

const std::set<std::string>& vio_setting_keys() {
  static const std::set<std::string> keys = {
      "max_cnt", "min_dist", "F_threshold", "flow_back", "keyframe_parallax", "max_num_iterations", "window_size",
      "acc_n",   "gyr_n",    "acc_w",       "gyr_w",     "g_norm",            "estimate_td",        "td",
      "body_T_cam", "frame_rate_hz", "function_tolerance", "sfm_gyro_bias",
      "klt_window_px", "klt_pyramid_levels", "flow_back_max_px", "quality_level", "block_size", "blur_sigma_px",
      "anchor_refine_max_px", "outlier_reprojection_px", "predict_with_depth",
      "track_min_observations", "track_start_margin", "compensate_rotation", "pixel_sigma_px", "reprojection_loss", "equalize",
      "keyframe_parallax_derotated"};
  return keys;
}

namespace {

/// Applies the VINS-named keys of `map` (all optional) over `c`, validating ranges.
void apply_keys(VioConfig& c, const YAML::Node& map, const std::string& file) {
  if (!map || map.IsNull()) return;
  if (!map.IsMap()) io::yaml_fail(file, map, "estimator", "a map of estimator settings");
  io::yaml_check_keys(file, map, vio_setting_keys(), "estimator");
  auto positive = [&](const char* key, double value) {
    if (!(value > 0)) io::yaml_fail(file, map[key], key, "a positive number");
    return value;
  };
  if (map["max_cnt"]) c.max_cnt = static_cast<int>(positive("max_cnt", io::yaml_get<int>(file, map, "max_cnt")));
  if (map["min_dist"]) c.min_dist = positive("min_dist", io::yaml_get<double>(file, map, "min_dist"));
  if (map["F_threshold"]) c.F_threshold = positive("F_threshold", io::yaml_get<double>(file, map, "F_threshold"));
  c.flow_back = io::yaml_get_or<bool>(file, map, "flow_back", c.flow_back);
  if (map["keyframe_parallax"])
    c.keyframe_parallax = positive("keyframe_parallax", io::yaml_get<double>(file, map, "keyframe_parallax"));
  if (map["pixel_sigma_px"])
    c.pixel_sigma_px = positive("pixel_sigma_px", io::yaml_get<double>(file, map, "pixel_sigma_px"));
  if (map["max_num_iterations"])
    c.max_num_iterations =
        static_cast<int>(positive("max_num_iterations", io::yaml_get<int>(file, map, "max_num_iterations")));
  if (map["window_size"]) {
    c.window_size = io::yaml_get<int>(file, map, "window_size");
    if (c.window_size < 4) io::yaml_fail(file, map["window_size"], "window_size", "an integer of at least 4");
  }
  for (auto [key, field] : {std::pair<const char*, double*>{"acc_n", &c.acc_n}, {"gyr_n", &c.gyr_n},
                            {"acc_w", &c.acc_w}, {"gyr_w", &c.gyr_w}, {"g_norm", &c.g_norm},
                            {"frame_rate_hz", &c.frame_rate_hz}, {"function_tolerance", &c.function_tolerance}}) {
    if (map[key]) *field = positive(key, io::yaml_get<double>(file, map, key));
  }
  for (auto [key, field] : {std::pair<const char*, double*>{"flow_back_max_px", &c.flow_back_max_px},
                            {"quality_level", &c.quality_level}}) {
    if (map[key]) *field = positive(key, io::yaml_get<double>(file, map, key));
  }
  if (map["klt_window_px"]) {
    c.klt_window_px = io::yaml_get<int>(file, map, "klt_window_px");
    if (c.klt_window_px < 3) io::yaml_fail(file, map["klt_window_px"], "klt_window_px", "an integer of at least 3");
  }
  if (map["klt_pyramid_levels"]) {
    c.klt_pyramid_levels = io::yaml_get<int>(file, map, "klt_pyramid_levels");
    if (c.klt_pyramid_levels < 0)
      io::yaml_fail(file, map["klt_pyramid_levels"], "klt_pyramid_levels", "a non-negative integer");
  }
  if (map["track_min_observations"]) {
    c.track_min_observations = io::yaml_get<int>(file, map, "track_min_observations");
    if (c.track_min_observations < 2)
      io::yaml_fail(file, map["track_min_observations"], "track_min_observations", "an integer of at least 2");
  }
  if (map["track_start_margin"]) {
    c.track_start_margin = io::yaml_get<int>(file, map, "track_start_margin");
    if (c.track_start_margin < 0)
      io::yaml_fail(file, map["track_start_margin"], "track_start_margin", "a non-negative integer");
  }
  if (map["block_size"])
    c.block_size = static_cast<int>(positive("block_size", io::yaml_get<int>(file, map, "block_size")));
  // 0 turns these off.
  for (auto [key, field] : {std::pair<const char*, double*>{"blur_sigma_px", &c.blur_sigma_px},
                            {"outlier_reprojection_px", &c.outlier_reprojection_px},
                            {"anchor_refine_max_px", &c.anchor_refine_max_px}}) {
    if (!map[key]) continue;
    *field = io::yaml_get<double>(file, map, key);
    if (!(*field >= 0)) io::yaml_fail(file, map[key], key, "a number >= 0");
  }
  c.estimate_td = io::yaml_get_or<bool>(file, map, "estimate_td", c.estimate_td);
  c.sfm_gyro_bias = io::yaml_get_or<bool>(file, map, "sfm_gyro_bias", c.sfm_gyro_bias);
  c.predict_with_depth = io::yaml_get_or<bool>(file, map, "predict_with_depth", c.predict_with_depth);
  c.compensate_rotation = io::yaml_get_or<bool>(file, map, "compensate_rotation", c.compensate_rotation);
  c.equalize = io::yaml_get_or<bool>(file, map, "equalize", c.equalize);
  c.keyframe_parallax_derotated =
      io::yaml_get_or<bool>(file, map, "keyframe_parallax_derotated", c.keyframe_parallax_derotated);
  c.td = io::yaml_get_or<double>(file, map, "td", c.td);
  if (map["reprojection_loss"]) {
    c.reprojection_loss = io::yaml_get<std::string>(file, map, "reprojection_loss");
    if (c.reprojection_loss != "huber" && c.reprojection_loss != "cauchy")
      io::yaml_fail(file, map["reprojection_loss"], "reprojection_loss", "huber or cauchy");
  }
  if (map["body_T_cam"]) {
    const std::vector<double> v = io::yaml_get<std::vector<double>>(file, map, "body_T_cam");
    if (v.size() != 16) io::yaml_fail(file, map["body_T_cam"], "body_T_cam", "16 numbers (row-major 4x4)");
    for (int r = 0; r < 4; ++r)
      for (int col = 0; col < 4; ++col) c.body_T_cam(r, col) = v[4 * r + col];
  }
}

}  // namespace

VioConfig make_vio_config(const io::Catalog& catalog, const std::string& sensor, const YAML::Node& overrides,
                          const std::string& overrides_file, const std::string& frame_kind) {
  const io::SensorInfo& s = catalog.sensor(sensor);
  if (!s.camera) throw InputError(catalog.file().string(), "sensor " + sensor + " has no camera calibration");
  VioConfig c;
  c.camera = *s.camera;
  c.body_T_cam = s.body_T_cam;
  c.acc_n = s.imu.acc_n;
  c.gyr_n = s.imu.gyr_n;
  c.acc_w = s.imu.acc_w;
  c.gyr_w = s.imu.gyr_w;
  c.g_norm = s.imu.g_norm;
  c.td = s.td_s;
  c.estimate_td = s.estimate_td;
  io::yaml_guard(catalog.file().string(), [&] {
    // The block's own keys, then its map for this frame kind: what event frames and images need
    // can differ (their tracks' noise does).
    const YAML::Node block = catalog.estimator();
    if (block && block.IsMap()) {
      YAML::Node common(YAML::NodeType::Map);
      for (const auto& kv : block) {
        const auto key = kv.first.as<std::string>();
        if (key != "events" && key != "images") common[key] = kv.second;
      }
      apply_keys(c, common, catalog.file().string());
      if (block[frame_kind]) apply_keys(c, block[frame_kind], catalog.file().string());
    } else {
      apply_keys(c, block, catalog.file().string());
    }
  });
  io::yaml_guard(overrides_file, [&] { apply_keys(c, overrides, overrides_file); });
  // Checked once every map has had its say: the margin and the window may come from different ones.
  if (c.track_start_margin > c.window_size - 2)
    throw InputError(overrides_file.empty() ? catalog.file().string() : overrides_file,
                     "track_start_margin " + std::to_string(c.track_start_margin) +
                         " leaves no window frame a track may start in: expected at most window_size - 2 = " +
                         std::to_string(c.window_size - 2));
  return c;
}

YAML::Node read_vio_overrides(const std::string& file) {
  if (file.empty()) return YAML::Node();
  const YAML::Node doc = io::load_yaml_file(file);
  return doc.IsMap() && doc["estimator"] ? doc["estimator"] : doc;
}

YAML::Node to_yaml(const VioConfig& c) {
  YAML::Node n;
  const PinholeRadtan& k = c.camera;
  n["camera"] = std::vector<double>{static_cast<double>(k.width), static_cast<double>(k.height), k.fx, k.fy, k.cx, k.cy,
                                    k.k1, k.k2, k.p1, k.p2, k.k3};
  std::vector<double> body_T_cam;
  for (int r = 0; r < 4; ++r)
    for (int col = 0; col < 4; ++col) body_T_cam.push_back(c.body_T_cam(r, col));
  n["body_T_cam"] = body_T_cam;
  n["max_cnt"] = c.max_cnt;
  n["min_dist"] = c.min_dist;
  n["F_threshold"] = c.F_threshold;
  n["flow_back"] = c.flow_back;
  n["keyframe_parallax"] = c.keyframe_parallax;
  n["keyframe_parallax_derotated"] = c.keyframe_parallax_derotated;
  n["pixel_sigma_px"] = c.pixel_sigma_px;
  n["max_num_iterations"] = c.max_num_iterations;
  n["function_tolerance"] = c.function_tolerance;
  n["window_size"] = c.window_size;
  n["acc_n"] = c.acc_n;
  n["gyr_n"] = c.gyr_n;
  n["acc_w"] = c.acc_w;
  n["gyr_w"] = c.gyr_w;
  n["g_norm"] = c.g_norm;
  n["estimate_td"] = c.estimate_td;
  n["td"] = c.td;
  n["frame_rate_hz"] = c.frame_rate_hz;
  n["sfm_gyro_bias"] = c.sfm_gyro_bias;
  n["klt_window_px"] = c.klt_window_px;
  n["klt_pyramid_levels"] = c.klt_pyramid_levels;
  n["flow_back_max_px"] = c.flow_back_max_px;
  n["quality_level"] = c.quality_level;
  n["block_size"] = c.block_size;
  n["blur_sigma_px"] = c.blur_sigma_px;
  n["equalize"] = c.equalize;
  n["anchor_refine_max_px"] = c.anchor_refine_max_px;
  n["outlier_reprojection_px"] = c.outlier_reprojection_px;
  n["predict_with_depth"] = c.predict_with_depth;
  n["track_min_observations"] = c.track_min_observations;
  n["track_start_margin"] = c.track_start_margin;
  n["compensate_rotation"] = c.compensate_rotation;
  n["reprojection_loss"] = c.reprojection_loss;
  return n;
}

}  // namespace es::vio
