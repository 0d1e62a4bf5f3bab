#include "es/vio/vio_config.hpp"

#include <vector>

#include "es/core/error.hpp"
#include "es/io/yaml.hpp"
#include "option_keys.hpp"

namespace es::vio {

namespace {

/// The rig's keys of `c`, written as a component writes its own (the camera is not a key: to_yaml
/// writes it apart).
struct RigKeys {
  const VioConfig& c;
  void write(YAML::Node& map) const {
    std::vector<double> body_T_cam;
    for (int r = 0; r < 4; ++r)
      for (int col = 0; col < 4; ++col) body_T_cam.push_back(c.body_T_cam(r, col));
    map["body_T_cam"] = body_T_cam;
    map["estimate_td"] = c.estimate_td;
    map["td"] = c.td;
    map["frame_rate_hz"] = c.frame_rate_hz;
    map["compensate_rotation"] = c.compensate_rotation;
  }
};

void read_rig(VioConfig& c, const YAML::Node& map, const std::string& file) {
  option_keys::read(file, map, "estimate_td", c.estimate_td);
  option_keys::read(file, map, "td", c.td);
  option_keys::read_positive(file, map, "frame_rate_hz", c.frame_rate_hz);
  option_keys::read(file, map, "compensate_rotation", c.compensate_rotation);
  if (map["body_T_cam"]) {
    const std::vector<double> v = io::yaml_get<std::vector<double>>(file, map, "body_T_cam");
    if (v.size() != 16) io::yaml_fail(file, map["body_T_cam"], "body_T_cam", "16 numbers (row-major 4x4)");
    for (int r = 0; r < 4; ++r)
      for (int col = 0; col < 4; ++col) c.body_T_cam(r, col) = v[4 * r + col];
  }
}

/// Applies the VINS-named keys of `map` (all optional) over `c`, each component its own.
void apply_keys(VioConfig& c, const YAML::Node& map, const std::string& file) {
  if (!map || map.IsNull()) return;
  if (!map.IsMap()) io::yaml_fail(file, map, "estimator", "a map of estimator settings");
  io::yaml_check_keys(file, map, vio_setting_keys(), "estimator");
  read_rig(c, map, file);
  c.tracker.read(map, file);
  c.window.read(map, file);
  c.imu.read(map, file);
  c.initialization.read(map, file);
}

}  // namespace

const std::set<std::string>& vio_setting_keys() {
  static const std::set<std::string> keys = [] {
    const VioConfig defaults;
    std::set<std::string> all = option_keys::key_names(RigKeys{defaults});
    for (const auto* component : {&TrackerOptions::keys(), &WindowOptions::keys(), &ImuOptions::keys(),
                                  &InitializationOptions::keys()})
      all.insert(component->begin(), component->end());
    return all;
  }();
  return keys;
}

VioConfig make_vio_config(const io::Catalog& catalog, const std::string& sensor, const YAML::Node& overrides,
                          const std::string& overrides_file, const std::string& frame_kind) {
  const io::SensorInfo& s = catalog.sensor(sensor);
  if (!s.camera) throw InputError(catalog.file().string(), "sensor " + sensor + " has no camera calibration");
  VioConfig c;
  c.camera = *s.camera;
  c.body_T_cam = s.body_T_cam;
  c.imu.noise = {s.imu.acc_n, s.imu.gyr_n, s.imu.acc_w, s.imu.gyr_w};
  c.imu.g_norm = s.imu.g_norm;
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
  const WindowOptions& w = c.window;
  if (w.track_start_margin > w.window_size - 2)
    throw InputError(overrides_file.empty() ? catalog.file().string() : overrides_file,
                     "track_start_margin " + std::to_string(w.track_start_margin) +
                         " leaves no window frame a track may start in: expected at most window_size - 2 = " +
                         std::to_string(w.window_size - 2));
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
  RigKeys{c}.write(n);
  c.tracker.write(n);
  c.window.write(n);
  c.imu.write(n);
  c.initialization.write(n);
  return n;
}

}  // namespace es::vio
